//! The flags of every subcommand that enumerates a part's grasps
//! (`#[command(flatten)]`): the part, the cell, the limits and `--paper`.

use clap::Args;

use crate::budget_args::BudgetArgs;
use crate::gripper_args::GripperArgs;
use crate::part_args::PartArgs;

/// `PART`, the gripper flags, the limits and `--paper`.
#[derive(Debug, Clone, Args)]
pub struct EnumerationArgs {
    /// The part.
    #[command(flatten)]
    pub part: PartArgs,
    /// The cell and gripper overrides.
    #[command(flatten)]
    pub gripper: GripperArgs,
    /// The limits of the enumeration (and of the graph, where one is built).
    #[command(flatten)]
    pub limits: BudgetArgs,
    /// Paper mode: Lemma 1 only, skip the physical checks (jaw range, plate and shaft
    /// clearance); every grasp is then feasible. Grasp and node ids are those of the
    /// mode they were listed in.
    #[arg(long)]
    pub paper: bool,
}
