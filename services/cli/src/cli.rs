//! The command line: `pingrip <SUBCOMMAND>`, clap derive types only.

use std::path::PathBuf;

use clap::{ArgAction, Args, Parser, Subcommand, ValueEnum};
use pingrip_planner::rank::Metric;

use crate::enumeration_args::EnumerationArgs;
use crate::graph_args::GraphSourceArgs;
use crate::gripper_args::GripperArgs;
use crate::node_spec::NodeSpec;
use crate::part_args::PartArgs;
use crate::robust_args::RobustArgs;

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

/// The long `--help` text of `grasps`.
const GRASPS_ABOUT: &str = "\
    Enumerate every immobilizing grasp of a part (Lemma 1 of Sudsang–Ponce) \
    on every bottom support (facet of the part's convex hull), then check \
    each one against the physical cell: jaw range, top plate and retracted \
    pins clear of the part, pin shafts clear of a non-convex part.\n\n\
    Every Lemma-1 grasp is counted and listed in --json, each with its \
    feasible flag and reason; --paper skips the physical checks.";

/// The long `--help` text of `graph`.
const GRAPH_ABOUT: &str = "\
    Build the manipulation graph of a part (section 3 of Sudsang–Ponce): \
    every grasp shifted over the plate is a node; an edge s → s′ means \
    that opening to δ*′, swapping the pins and closing to δ′0 moves the \
    part from s to s′. Prints prototypes (layers), nodes, edges, weakly \
    connected components and the time of each phase.\n\n\
    With --artifact FILE the graph is read from FILE when it is valid for \
    this part, cell and mode; otherwise the reason is printed, the graph \
    rebuilt and FILE written.";

/// The long `--help` text of `plan`.
const PLAN_ABOUT: &str = "\
    Plan an in-hand manipulation: the regrasps that move the part from one \
    node of the manipulation graph to another, each step with the pins to \
    retract, the pins to set (absolute q, r, h), the jaw separations to \
    open to (δ*′) and close to (δ′0), the part's pose after the step and \
    the step's actuation time; the plan is checked against the cell.\n\n\
    Fewest regrasps (breadth-first search) by default; --fastest minimises \
    the actuation time (Dijkstra). --reach NODE reports what NODE can \
    reach instead.";

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Enumerate every immobilizing grasp of a part, print a Table-1 style summary.
    #[command(long_about = GRASPS_ABOUT)]
    Grasps(GraspsArgs),
    /// Build (or load) the manipulation graph of a part and print its summary.
    #[command(long_about = GRAPH_ABOUT)]
    Graph(GraphArgs),
    /// Plan an in-hand manipulation between two nodes of the graph, or report what a
    /// node can reach.
    #[command(long_about = PLAN_ABOUT)]
    Plan(PlanArgs),
    /// Print the cell in force (file or built-in, with flag overrides) as TOML.
    Cell(CellArgs),
    /// Run the supervisor of a cell in the foreground (Ctrl-C stops every service).
    Up(DeployArg),
    /// Show every service of the running cell: state, pid, restarts, last exit.
    Status(DeployArg),
    /// Submit a part to the running cell and wait for its grasps and graph.
    Submit(SubmitArgs),
    /// List the jobs in the cell's job store: state, attempts, sizes, age, reason.
    Jobs(StoreArgs),
    /// Stop a job on the running cell (its worker is freed within a heartbeat); it
    /// ends cancelled and is never resumed.
    Cancel(CancelArgs),
    /// Remove a job from the cell's job store.
    Forget(ForgetArgs),
    /// Plan between two nodes of a submitted job through path-search, then execute the
    /// plan on the actuator (--plan-only to stop after planning).
    Execute(ExecuteArgs),
    /// Emergency stop of the cell's gripper: the running plan ends at once and no plan
    /// runs until `pingrip resume`.
    Estop(ActuatorArgs),
    /// Lift an emergency stop (and reset a controller's latched fault): plans run
    /// again; a stopped plan sent again continues after its last completed step.
    Resume(ActuatorArgs),
    /// Start a whole cell, take the bundled tetrahedron from job to executed plan,
    /// print each phase's time, shut down cleanly.
    Demo(DemoArgs),
    /// Draw pictures to check a grasp by (SVG, PNG).
    #[command(subcommand)]
    Render(crate::render_args::RenderWhat),
    /// Write one self-contained HTML page about a part: counts per bottom, a gallery of
    /// grasps, an inescapable region, the graph's statistics, a plan with its frames and
    /// the timings.
    Report(crate::render_args::ReportArgs),
    /// Run a plan in the simulated gripper: per step the planned pose, the simulated
    /// pose and the error.
    #[command(long_about = crate::sim_args::SIMULATE_ABOUT)]
    Simulate(crate::sim_args::SimulateArgs),
    /// Simulate random edges of the manipulation graph (or all): how many reach their
    /// planned pose, end elsewhere or jam.
    #[command(long_about = crate::sim_args::VERIFY_ABOUT, after_help = NODE_HELP)]
    VerifyGraph(crate::sim_args::VerifyGraphArgs),
}

/// Which running cell: its deployment file (`deploy/pingrip.toml` format).
#[derive(Debug, Args)]
#[command(next_help_heading = "Deployment")]
pub struct DeployArg {
    /// The cell's deployment file (services, iceoryx2 domain, cell file); default
    /// $PINGRIP_DEPLOY, else deploy/pingrip.toml in the working directory.
    #[arg(long, value_name = "FILE")]
    pub deploy: Option<PathBuf>,
}

/// Which job store: the cell's.
#[derive(Debug, Args)]
pub struct StoreArgs {
    /// The job store's directory; default the deployment's `data-dir`, else
    /// $PINGRIP_DATA_DIR, else /var/tmp/pingrip.
    #[arg(long, value_name = "DIR")]
    pub data_dir: Option<PathBuf>,
    /// Which cell.
    #[command(flatten)]
    pub deploy: DeployArg,
}

/// `pingrip estop`, `pingrip resume`.
#[derive(Debug, Args)]
pub struct ActuatorArgs {
    /// Give up after this many seconds.
    #[arg(long, default_value_t = 10)]
    pub timeout_s: u64,
    /// Which running cell.
    #[command(flatten)]
    pub deploy: DeployArg,
}

/// `pingrip cancel`.
#[derive(Debug, Args)]
pub struct CancelArgs {
    /// The job (as `submit` and `jobs` print it).
    pub job: u64,
    /// Give up after this many seconds.
    #[arg(long, default_value_t = 10)]
    pub timeout_s: u64,
    /// Which running cell.
    #[command(flatten)]
    pub deploy: DeployArg,
}

/// `pingrip forget`.
#[derive(Debug, Args)]
pub struct ForgetArgs {
    /// The job (as `submit` and `jobs` print it).
    pub job: u64,
    /// Also a job that is still pending (a running cell would resume or finish it).
    #[arg(long)]
    pub force: bool,
    /// Which store.
    #[command(flatten)]
    pub store: StoreArgs,
}

/// `pingrip submit`.
#[derive(Debug, Args)]
pub struct SubmitArgs {
    /// Give up after this many seconds.
    #[arg(long, default_value_t = 120)]
    pub timeout_s: u64,
    /// The part, read and repaired here as by the offline commands (any format, --unit,
    /// --strict, --weld-*); the cell receives it as an OBJ in mm.
    #[command(flatten)]
    pub part: PartArgs,
    /// The cell and gripper overrides.
    #[command(flatten)]
    pub gripper: GripperArgs,
    /// Which running cell.
    #[command(flatten)]
    pub deploy: DeployArg,
}

/// `pingrip execute`.
#[derive(Debug, Args)]
pub struct ExecuteArgs {
    /// The job (= graph) id printed by `submit`.
    #[arg(long)]
    pub job: u64,
    /// Start node.
    #[arg(long)]
    pub from: u32,
    /// Goal node.
    #[arg(long)]
    pub to: u32,
    /// Least actuation time instead of fewest regrasps.
    #[arg(long)]
    pub fastest: bool,
    /// Print the plan, do not execute it.
    #[arg(long)]
    pub plan_only: bool,
    /// Give up after this many seconds.
    #[arg(long, default_value_t = 60)]
    pub timeout_s: u64,
    /// Which running cell.
    #[command(flatten)]
    pub deploy: DeployArg,
}

/// `pingrip demo`.
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// The cell and gripper overrides (the demo uses a 4×4 grid unless --grid says
    /// otherwise, to stay quick).
    #[command(flatten)]
    pub gripper: GripperArgs,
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
With --best N a second table lists the N best grasps (rank, id, bottom, the
four margins in mm, the combined score, δ0 and δ* in mm).
All lengths are mm, angles radians; the JSON schema is pingrip/grasps@1.";

/// `pingrip grasps`.
#[derive(Debug, Args)]
#[command(
    after_help = GRASPS_COLUMNS
)]
pub struct GraspsArgs {
    /// The part, the cell, the limits and the mode.
    #[command(flatten)]
    pub input: EnumerationArgs,
    /// Also write every grasp as JSON (schema pingrip/grasps@1) to FILE, or to stdout
    /// with `-` (the summary then goes to stderr). With --best, only the N best, best
    /// first, each with its "scores", "delta0" and "delta_star" (mm).
    #[arg(long, value_name = "FILE|-")]
    pub json: Option<PathBuf>,
    /// List only the N best grasps by --by (the physically feasible ones; every grasp
    /// with --paper). Ranking computes the inescapable region of each grasp.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub best: Option<u64>,
    /// What --best ranks by (all margins in mm, larger is better).
    #[arg(long, value_enum, value_name = "METRIC", default_value_t = MetricArg::Combined, requires = "best")]
    pub by: MetricArg,
}

/// The ranking metrics of `grasps --best` (see `pingrip_planner::rank`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MetricArg {
    /// Capture margin δ* − δ0: how far the part may sit off the grasp pose and still
    /// be caught by closing the jaw.
    Capture,
    /// Smallest distance of a contact point to the boundary of its face.
    Contact,
    /// Distance of the centre of pressure to the boundary of the bottom support.
    Cop,
    /// Clearance between the part's top and the retracted pin tips at the executed
    /// jaw separation.
    Clearance,
    /// Mean of the four margins, each divided by its best value over the ranked grasps
    /// (0..1).
    Combined,
}

impl From<MetricArg> for Metric {
    fn from(m: MetricArg) -> Metric {
        match m {
            MetricArg::Capture => Metric::Capture,
            MetricArg::Contact => Metric::Contact,
            MetricArg::Cop => Metric::Cop,
            MetricArg::Clearance => Metric::Clearance,
            MetricArg::Combined => Metric::Combined,
        }
    }
}

impl MetricArg {
    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            MetricArg::Capture => "capture",
            MetricArg::Contact => "contact",
            MetricArg::Cop => "cop",
            MetricArg::Clearance => "clearance",
            MetricArg::Combined => "combined",
        }
    }
}

/// How the nodes of the graph are named, for the `--help` of `graph` and `plan`.
const NODE_HELP: &str = "\
Nodes: a node is a grasp placed on the plate, its prototype shifted by (SQ, SR).
Name one by its index (0..nodes-1), or as gGRASP@SQ,SR (also GRASP:SQ,SR), GRASP
being the grasp's id in `pingrip graph --json` (the graph's grasps: the feasible
ones, or all of them with --paper).";

/// `pingrip graph`.
#[derive(Debug, Args)]
#[command(
    after_help = NODE_HELP
)]
pub struct GraphArgs {
    /// The part, the cell, the mode and the artifact.
    #[command(flatten)]
    pub source: GraphSourceArgs,
    /// Also write the graph's summary and grasps as JSON (schema pingrip/graph@1) to
    /// FILE, or to stdout with `-` (the summary then goes to stderr).
    #[arg(long, value_name = "FILE|-")]
    pub json: Option<PathBuf>,
}

/// `pingrip plan`.
#[derive(Debug, Args)]
#[command(
    after_help = NODE_HELP
)]
pub struct PlanArgs {
    /// The part, the cell, the mode and the artifact.
    #[command(flatten)]
    pub source: GraphSourceArgs,
    /// The start node.
    #[arg(
        long,
        value_name = "NODE",
        required_unless_present = "reach",
        requires = "to"
    )]
    pub from: Option<NodeSpec>,
    /// The goal node.
    #[arg(long, value_name = "NODE", requires = "from")]
    pub to: Option<NodeSpec>,
    /// Minimise the actuation time (Dijkstra) instead of the number of regrasps.
    #[arg(long, conflicts_with = "reach")]
    pub fastest: bool,
    /// Instead of a plan: how many nodes and distinct poses NODE can reach, and the
    /// weakly connected components of each bottom support.
    #[arg(long, value_name = "NODE", conflicts_with_all = ["from", "to"])]
    pub reach: Option<NodeSpec>,
    /// Keep to edges that survive the plate's friction and the actuators' errors: each
    /// candidate plan's unchecked edges are simulated (in parallel), the ones whose
    /// part sticks, or ends beyond --tolerance-mm with the jaw or a pin off by its
    /// error, are dropped and the search plans again. The plan is the shortest through
    /// surviving edges; each step's friction tolerance and sensitivity are reported.
    #[arg(long, conflicts_with = "reach")]
    pub robust: bool,
    /// The demands of --robust.
    #[command(flatten)]
    pub demands: RobustArgs,
    /// Also write the plan (schema pingrip/plan@1) or the reachability report (schema
    /// pingrip/reach@1) as JSON to FILE, or to stdout with `-` (the text then goes to
    /// stderr).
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
