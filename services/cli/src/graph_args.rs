//! The flags of every subcommand that needs the manipulation graph (`#[command(flatten)]`):
//! the part, the cell, `--paper` and `--artifact`.

use std::path::PathBuf;

use clap::Args;

use crate::enumeration_args::EnumerationArgs;

/// `PART`, the gripper flags, `--paper` and `--artifact`.
#[derive(Debug, Clone, Args)]
pub struct GraphSourceArgs {
    /// The part, the cell, the limits and the mode.
    #[command(flatten)]
    pub input: EnumerationArgs,
    /// Graph artifact: read the graph from FILE when it was built for this part, cell
    /// and mode; when FILE is missing, stale or corrupt, say why, rebuild and write it.
    #[arg(long, value_name = "FILE")]
    pub artifact: Option<PathBuf>,
}
