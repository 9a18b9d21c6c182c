//! The flags of every subcommand that needs the manipulation graph (`#[command(flatten)]`):
//! the part, the cell, `--paper` and `--artifact`.

use std::path::PathBuf;

use clap::Args;

use crate::budget_args::BudgetArgs;
use crate::gripper_args::GripperArgs;
use crate::part_args::PartArgs;

/// `PART`, the gripper flags, `--paper` and `--artifact`.
#[derive(Debug, Clone, Args)]
pub struct GraphSourceArgs {
    /// The part.
    #[command(flatten)]
    pub part: PartArgs,
    /// The cell and gripper overrides.
    #[command(flatten)]
    pub gripper: GripperArgs,
    /// The enumeration's limits.
    #[command(flatten)]
    pub limits: BudgetArgs,
    /// Paper mode: the graph over every Lemma-1 grasp (physical checks skipped);
    /// without it, over the physically feasible grasps only.
    #[arg(long)]
    pub paper: bool,
    /// Graph artifact: read the graph from FILE when it was built for this part, cell
    /// and mode; when FILE is missing, stale or corrupt, say why, rebuild and write it.
    #[arg(long, value_name = "FILE")]
    pub artifact: Option<PathBuf>,
}
