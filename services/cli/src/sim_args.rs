//! The flags of `simulate` and `verify-graph`: the graph source (part, cell, mode,
//! artifact) flattened, and what to simulate.

use std::path::PathBuf;

use clap::Args;

use crate::graph_args::GraphSourceArgs;
use crate::robust_args::RobustArgs;

/// The long `--help` text of `simulate`.
pub const SIMULATE_ABOUT: &str = "\
    Run a plan in the simulated gripper: the real part on the bottom plate \
    (with the cell's actuation.plate-friction, 0 by default), the pins as \
    capsules, the part moved quasi-statically by \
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
    failures worst first.\n\n\
    Each reached edge is also analysed for robustness: its friction \
    tolerance (the largest plate friction at which the part still slides \
    into the grasp), how far it ends with the jaw or one new pin off by \
    --jaw-error / --pin-error, and its sensitivity (mm of pose per mm of \
    actuator error). Reports how many edges survive the cell's demands and \
    plate frictions 0.05, 0.1 and 0.2. JSON schema pingrip/verify@1, with \
    an `edges` array of the analyses.";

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
    /// The plate friction and actuator errors each edge's robustness is judged against,
    /// and the pose tolerance.
    #[command(flatten)]
    pub demands: RobustArgs,
    /// Also write the result as JSON (schema pingrip/verify@1) to FILE, or to stdout
    /// with `-` (the text then goes to stderr).
    #[arg(long, value_name = "FILE|-")]
    pub json: Option<PathBuf>,
}
