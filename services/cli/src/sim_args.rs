//! The flags of `simulate` and `verify-graph`: the graph source (part, cell, mode,
//! artifact) flattened, and what to simulate.

use std::path::PathBuf;

use clap::Args;

use crate::graph_args::GraphSourceArgs;

/// The long `--help` text of `simulate`.
pub const SIMULATE_ABOUT: &str = "\
    Run a plan in the simulated gripper: the real part on a frictionless \
    bottom plate, the pins as capsules, the part moved quasi-statically by \
    the smallest pose change that clears every pin as the actuators move. \
    The part starts held at the plan's first node (its pose, pins and δ0 \
    from the graph); every step then opens to open_to, retracts, sets the \
    new pins and closes to close_to as the plan file says.\n\n\
    Prints per step the planned pose, the simulated pose and the error \
    (largest vertex displacement between the two, mm). Exit status 1 when \
    a step jams or ends off its planned pose.";

/// The long `--help` text of `verify-graph`.
pub const VERIFY_ABOUT: &str = "\
    Check the manipulation graph in the simulated gripper: for N random \
    edges (every edge with --all) start with the part held at the edge's \
    first node, execute the regrasp and compare where the part ends with \
    the second node's pose. Counts the edges that reach it within \
    --tolerance-mm, that end in another pose and that jam, and lists the \
    failures worst first. JSON schema pingrip/verify@1.";

/// `pingrip simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The part, the cell, the mode and the artifact (the graph names the plan's nodes).
    #[command(flatten)]
    pub source: GraphSourceArgs,
    /// The plan, as `pingrip plan --json` writes it (schema pingrip/plan@1).
    #[arg(long, value_name = "FILE")]
    pub plan: PathBuf,
    /// A pose within this distance of the planned one counts as reached (mm, largest
    /// vertex displacement).
    #[arg(long, value_name = "MM", default_value_t = pingrip_gripper::verify::DEFAULT_TOLERANCE_MM)]
    pub tolerance_mm: f64,
}

/// `pingrip verify-graph`.
#[derive(Debug, Args)]
pub struct VerifyGraphArgs {
    /// The part, the cell, the mode and the artifact.
    #[command(flatten)]
    pub source: GraphSourceArgs,
    /// How many edges to sample at random (without repetition).
    #[arg(long, value_name = "N", default_value_t = 100, conflicts_with = "all")]
    pub sample: usize,
    /// Simulate every edge.
    #[arg(long)]
    pub all: bool,
    /// Seed of the sample.
    #[arg(long, default_value_t = 17)]
    pub seed: u64,
    /// A pose within this distance of the planned one counts as reached (mm, largest
    /// vertex displacement).
    #[arg(long, value_name = "MM", default_value_t = pingrip_gripper::verify::DEFAULT_TOLERANCE_MM)]
    pub tolerance_mm: f64,
    /// Also write the result as JSON (schema pingrip/verify@1) to FILE, or to stdout
    /// with `-` (the text then goes to stderr).
    #[arg(long, value_name = "FILE|-")]
    pub json: Option<PathBuf>,
}
