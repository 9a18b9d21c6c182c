//! The command line: `pingrip <SUBCOMMAND>`, clap derive types only.

use std::path::PathBuf;

use clap::{ArgAction, Args, Parser, Subcommand};

use crate::gripper_args::GripperArgs;
use crate::part_args::PartArgs;

/// The whole command line.
#[derive(Debug, Parser)]
#[command(
    name = "pingrip",
    version,
    about = "Grasp planning for a reconfigurable pin-array gripper",
    long_about = "Grasp planning for a reconfigurable pin-array gripper: every immobilizing \
                  grasp of a polyhedral part on a K×K array of pins with discrete \
                  extensions (Sudsang–Ponce, section 2), with the physical checks a real \
                  cell needs.\n\n\
                  The cell (gripper) comes from --cell FILE, else the file named by \
                  $PINGRIP_CELL, else the built-in deploy/cell.toml; flags override \
                  single values.",
    after_help = "Exit status: 0 on success, 1 when the work failed (unreadable or invalid \
                  part or cell, invalid value), 2 on a usage error.\n\
                  Log level: RUST_LOG (e.g. RUST_LOG=debug), or -v / -vv."
)]
pub struct Cli {
    /// More log output on stderr (-v: info, -vv: debug); RUST_LOG overrides.
    #[arg(short, long, global = true, action = ArgAction::Count)]
    pub verbose: u8,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Enumerate every immobilizing grasp of a part, print a Table-1 style summary.
    Grasps(GraspsArgs),
    /// Print the cell in force (file or built-in, with flag overrides) as TOML.
    Cell(CellArgs),
}

/// The columns of the `grasps` summary, for its `--help` (lines kept under 80 columns
/// so clap does not re-wrap them).
const GRASPS_COLUMNS: &str = "\
Summary table: one row per bottom support, then the totals.
  bottom    index of the bottom support (a facet of the part's convex hull)
  kind      face: the facet is a face of the part; edge_vertex: it holds an
            edge but is no face; three_vertex: it touches isolated vertices
  grasps    immobilizing grasps (Lemma 1): bottom + prototype + normalised
            heights (the paper's \"number of solutions\")
  feasible  grasps that also pass the physical checks (all of them, --paper)
  G         prototypes: distinct pin-position triples with their faces,
            shifted to min q = min r = 0, with at least one grasp; the total
            counts distinct prototypes over all bottoms
  N         candidate pin-position triples with no pruning
  S         candidates with circular-shell pruning
  P+S       candidates with projection + shell pruning (the ones examined)
A bottom with no grasp gets a line saying why, with counts: no positively
spanning face triple, no equilibrium, grid too small for the part, or every
candidate failing the face, centre-of-pressure or height-range test.
All lengths are mm, angles radians; the JSON schema is pingrip/grasps@1.";

/// `pingrip grasps`.
#[derive(Debug, Args)]
#[command(
    long_about = "Enumerate every immobilizing grasp of a part (Lemma 1 of Sudsang–Ponce) \
                  on every bottom support (facet of the part's convex hull), then check \
                  each one against the physical cell: jaw range, top plate and retracted \
                  pins clear of the part, pin shafts clear of a non-convex part.\n\n\
                  Every Lemma-1 grasp is counted and listed in --json, each with its \
                  feasible flag and reason; --paper skips the physical checks.",
    after_help = GRASPS_COLUMNS
)]
pub struct GraspsArgs {
    /// The part.
    #[command(flatten)]
    pub part: PartArgs,
    /// The cell and gripper overrides.
    #[command(flatten)]
    pub gripper: GripperArgs,
    /// Paper mode: Lemma 1 only, skip the physical checks (jaw range, plate and shaft
    /// clearance); every grasp is then feasible.
    #[arg(long)]
    pub paper: bool,
    /// Also write every grasp as JSON (schema pingrip/grasps@1) to FILE, or to stdout
    /// with `-` (the summary then goes to stderr).
    #[arg(long, value_name = "FILE|-")]
    pub json: Option<PathBuf>,
}

/// `pingrip cell`.
#[derive(Debug, Args)]
pub struct CellArgs {
    /// The cell and gripper overrides.
    #[command(flatten)]
    pub gripper: GripperArgs,
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn clap_definition_is_consistent() {
        Cli::command().debug_assert();
    }
}
