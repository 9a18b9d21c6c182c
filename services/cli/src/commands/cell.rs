//! `pingrip cell`: the cell in force as TOML, a starting point for a cell file.

use std::io::Write;

use anyhow::Context;

use crate::cli::CellArgs;
use pingrip_deployment::{CellFile, PlannerSection};

/// Resolves the cell (file, environment or built-in, with overrides) and prints it.
pub fn run(args: &CellArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let cell = args.gripper.resolve()?;
    let file = CellFile {
        gripper: cell.gripper,
        planner: PlannerSection {
            coplanar_tolerance: cell.coplanar_tolerance,
        },
        actuation: cell.actuation,
    };
    let text = file.to_toml().context("formatting the cell as TOML")?;
    writeln!(out, "# pingrip cell, from {}", cell.source)?;
    if !cell.overrides.is_empty() {
        writeln!(out, "# overridden by {}", cell.overrides.join(" "))?;
    }
    write!(out, "{text}").context("writing the cell")?;
    out.flush().context("writing the cell")
}
