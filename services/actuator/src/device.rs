//! The gripper the actuator drives: a [`SimulatedGripper`] holding the job's part,
//! built from the job store (the part and its graph artifact), and the checks of a plan
//! against the graph it came from.

use pingrip_gripper::sim::{SimulatedGripper, Timing};
use pingrip_gripper::verify::VerifyError;
use pingrip_gripper::verify::device_at_node;
use pingrip_gripper::{DeviceError, GripperDevice};
use pingrip_planner::Gripper;
use pingrip_planner::ManipulationGraph;
use pingrip_planner::node_pose;
use pingrip_planner::{PlanStep, node_placement, plan_from_path};
use pingrip_store::{JobStore, StoreError};
use pingrip_wire::ErrorCode;

use crate::sim::SimGripper;

/// Largest difference (mm) between a step's jaw separations and the graph's.
const JAW_MATCH_MM: f64 = 1e-6;

/// Why a plan cannot run: the job or its graph is not in the store, a step is not the
/// graph's, or the simulated gripper cannot be set up or read.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// The stored job cannot be read.
    #[error("job {job}: cannot read it from the store: {error}")]
    Job {
        /// The job.
        job: u64,
        /// What the store said.
        error: StoreError,
    },
    /// The job has no readable graph artifact.
    #[error("job {job}: no graph to check the plan against: {error}")]
    Graph {
        /// The job.
        job: u64,
        /// What the store said.
        error: StoreError,
    },
    /// A step does not match the job's graph.
    #[error("step {step}: {what}")]
    Step {
        /// The step (0-based).
        step: usize,
        /// What does not match.
        what: String,
    },
    /// The simulated gripper could not be placed at a node.
    #[error("node {node}: {error}")]
    Place {
        /// The node.
        node: u32,
        /// Why not.
        error: VerifyError,
    },
    /// The device could not be read.
    #[error("reading the gripper: {0}")]
    Device(#[from] DeviceError),
}

impl PlanError {
    /// The code of the error reply a client gets.
    pub fn code(&self) -> ErrorCode {
        match self {
            PlanError::Job { .. } | PlanError::Graph { .. } => ErrorCode::NotFound,
            PlanError::Step { .. } => ErrorCode::BadRequest,
            PlanError::Place { .. } | PlanError::Device(_) => ErrorCode::Internal,
        }
    }
}

fn step_error(step: usize, what: String) -> PlanError {
    PlanError::Step { step, what }
}

/// The job's graph and gripper, loaded from the store.
#[derive(Debug)]
pub struct JobGraph {
    /// The job's part.
    pub part: pingrip_geometry::Part,
    /// The gripper the job was planned for.
    pub gripper: Gripper,
    /// Its manipulation graph.
    pub graph: ManipulationGraph,
}

/// How long a plan's check waits for its graph's artifact: graph-build publishes a graph
/// before it saves the artifact, and a plan may come from the published graph within
/// milliseconds. The check runs on the service loop, so the wait stays well inside the
/// heartbeat deadline.
pub const ARTIFACT_WAIT: std::time::Duration = std::time::Duration::from_secs(1);

/// Loads job `job`'s part and graph from the store (the graph's artifact, once saved).
pub fn load(store: &JobStore, job: u64) -> Result<JobGraph, PlanError> {
    let stored = store
        .read_job(job)
        .map_err(|error| PlanError::Job { job, error })?;
    store.await_artifact(job, ARTIFACT_WAIT);
    let (_, graph) = store
        .load_graph(&stored)
        .map_err(|error| PlanError::Graph { job, error })?;
    Ok(JobGraph {
        part: stored.part,
        gripper: stored.meta.gripper,
        graph,
    })
}

/// Names the nodes of wire steps, which carry none: each step's target is the node with
/// its pins, jaw separations and pose; the first step's source a node with an edge to
/// it whose pins stand where the step retracts (the lowest such node when several do),
/// every later step's source the target before it.
pub fn resolve_nodes(g: &JobGraph, steps: &mut [PlanStep]) -> Result<(), PlanError> {
    let n = g.graph.nodes.nodes.len() as u32;
    let pitch = g.gripper.pitch;
    let close = |a: f64, b: f64| (a - b).abs() <= JAW_MATCH_MM;
    let mut prev: Option<u32> = None;
    for (i, s) in steps.iter_mut().enumerate() {
        let to = (0..n)
            .find(|&t| {
                let (pins, c, o) = node_placement(&g.graph, &g.gripper, t);
                let [x, y, th] = node_pose(&g.graph.grasps, &g.graph.nodes.nodes[t as usize]);
                pins == s.set
                    && close(c, s.close_to)
                    && close(o, s.open_to)
                    && close(x * pitch, s.pose_after[0])
                    && close(y * pitch, s.pose_after[1])
                    && close(th, s.pose_after[2])
            })
            .ok_or_else(|| {
                step_error(i, "no node of the graph has its pins, jaw and pose".into())
            })?;
        let mut retract: Vec<[i32; 2]> = s.retract.clone();
        retract.sort_unstable();
        let holds = |f: u32| {
            let (pins, _, _) = node_placement(&g.graph, &g.gripper, f);
            let mut at: Vec<[i32; 2]> = pins.iter().map(|p| [p.q, p.r]).collect();
            at.sort_unstable();
            at == retract && g.graph.edges.has_edge(f, to)
        };
        let from = match prev {
            Some(f) if holds(f) => f,
            Some(f) => {
                return Err(step_error(
                    i,
                    format!(
                        "no edge from node {f}, where step {} ended, with these pins",
                        i - 1
                    ),
                ));
            }
            None => (0..n).find(|&f| holds(f)).ok_or_else(|| {
                step_error(
                    i,
                    format!("no node with the retracted pins has an edge to node {to}"),
                )
            })?,
        };
        s.from = from;
        s.to = to;
        prev = Some(to);
    }
    Ok(())
}

/// Checks that every step is an edge of the graph with the graph's pins and jaw
/// separations, and that the steps chain.
pub fn check_against_graph(g: &JobGraph, steps: &[PlanStep]) -> Result<(), PlanError> {
    let n = g.graph.nodes.nodes.len() as u32;
    for (i, s) in steps.iter().enumerate() {
        if s.from >= n || s.to >= n {
            return Err(step_error(
                i,
                format!(
                    "node {} or {} is not in the graph ({n} nodes)",
                    s.from, s.to
                ),
            ));
        }
        if i > 0 && steps[i - 1].to != s.from {
            return Err(step_error(
                i,
                format!(
                    "starts at node {} but step {} ended at node {}",
                    s.from,
                    i - 1,
                    steps[i - 1].to
                ),
            ));
        }
        if !g.graph.edges.has_edge(s.from, s.to) {
            return Err(step_error(
                i,
                format!("{} -> {} is not an edge of the graph", s.from, s.to),
            ));
        }
        let planned = &plan_from_path(&g.graph, &g.gripper, vec![s.from, s.to]).steps[0];
        let jaws = (s.open_to - planned.open_to)
            .abs()
            .max((s.close_to - planned.close_to).abs());
        if s.set != planned.set || s.retract != planned.retract || jaws > JAW_MATCH_MM {
            return Err(step_error(
                i,
                format!(
                    "its pins or jaw separations differ from the graph's edge {} -> {}",
                    s.from, s.to
                ),
            ));
        }
    }
    Ok(())
}

/// The node that holds the part before step `done` of `steps`: the first step's source,
/// or the target of the last executed step.
pub fn start_node(steps: &[PlanStep], done: usize) -> u32 {
    if done == 0 {
        steps[0].from
    } else {
        steps[done - 1].to
    }
}

/// The simulated gripper for a plan with `done` steps already executed: the part held
/// at the plan's first node, or, resuming, at the last executed step's node with the
/// journaled pose. Its motions take the job's speeds and `settle_s` after each, and
/// `time_scale` real seconds per simulated second (0: no time at all).
pub fn device_for(
    g: &JobGraph,
    steps: &[PlanStep],
    done: usize,
    journaled: &SimGripper,
    settle_s: f64,
    time_scale: f64,
) -> Result<SimulatedGripper, PlanError> {
    let node = start_node(steps, done);
    let timing = Timing {
        time_scale,
        ..Timing::of(&g.gripper, settle_s)
    };
    let mut dev = device_at_node(&g.part, &g.graph, &g.gripper, node, timing)
        .map_err(|error| PlanError::Place { node, error })?;
    if done > 0 {
        dev.set_pose(journaled.pose);
    }
    Ok(dev)
}

/// The journal's record of the device's state, the part at `pose` (the device's, where
/// it reports one).
pub fn record(
    dev: &mut dyn GripperDevice,
    step_mm: f64,
    pose: [f64; 3],
) -> Result<SimGripper, PlanError> {
    let state = dev.state()?;
    let k = state.grid as usize;
    let pins = state
        .pins_mm
        .iter()
        .enumerate()
        .filter(|&(_, &mm)| mm > 0.0)
        .map(|(i, &mm)| {
            (
                ((i % k) as i32, (i / k) as i32),
                (mm / step_mm).round() as i32,
            )
        })
        .collect();
    Ok(SimGripper {
        pins,
        jaw: state.jaw_mm,
        pose,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    use pingrip_planner::Budget;
    use pingrip_planner::enumerate;
    use pingrip_planner::{EnumerateOptions, build_graph};

    fn tetra() -> JobGraph {
        let part = pingrip_test_fixtures::bundled("tetrahedron.obj");
        let (gripper, prep) = pingrip_test_fixtures::prepared("tetrahedron.obj", 4);
        let set = enumerate(&prep, &gripper, &EnumerateOptions::default());
        let graph = build_graph(&prep, set, &gripper, Budget::UNLIMITED).unwrap();
        JobGraph {
            part,
            gripper,
            graph,
        }
    }

    /// A path of three edges from the first node that has one.
    fn path(g: &JobGraph) -> Vec<u32> {
        let e = &g.graph.edges;
        (0..e.num_nodes())
            .find_map(|a| {
                e.neighbors(a).iter().find_map(|&b| {
                    e.neighbors(b)
                        .iter()
                        .find(|&&c| c != a && c != b)
                        .map(|&c| vec![a, b, c])
                })
            })
            .expect("the tetrahedron's graph has a path of two edges")
    }

    #[test]
    fn wire_steps_get_their_nodes_back_and_match_the_graph() {
        let g = tetra();
        let nodes = path(&g);
        let planned = plan_from_path(&g.graph, &g.gripper, nodes.clone()).steps;
        let mut wire: Vec<PlanStep> = planned
            .iter()
            .map(|s| PlanStep {
                from: 0,
                to: 0,
                ..s.clone()
            })
            .collect();
        resolve_nodes(&g, &mut wire).unwrap();
        // The targets are the plan's; the first source is a node holding the part with
        // the same pins and an edge to the first target.
        assert_eq!(wire[0].to, nodes[1]);
        assert_eq!(wire[1].from, nodes[1]);
        assert_eq!(wire[1].to, nodes[2]);
        assert!(g.graph.edges.has_edge(wire[0].from, nodes[1]));
        check_against_graph(&g, &wire).unwrap();
        // The device starts holding the part at the first source.
        let dev = device_for(&g, &wire, 0, &SimGripper::default(), 0.05, 0.0).unwrap();
        let [x, y, th] = node_pose(&g.graph.grasps, &g.graph.nodes.nodes[wire[0].from as usize]);
        let p = g.gripper.pitch;
        assert_eq!(dev.pose(), [x * p, y * p, th]);
    }

    #[test]
    fn the_simulated_gripper_waits_the_cells_settle_time_after_every_motion() {
        // A step is four motions (open, retract, set, close); the settle time is added
        // to each, the motions themselves do not change with it.
        let g = tetra();
        let steps = plan_from_path(&g.graph, &g.gripper, path(&g)).steps;
        let clock = |settle_s: f64| {
            let mut dev = device_for(&g, &steps, 0, &SimGripper::default(), settle_s, 0.0).unwrap();
            pingrip_gripper::execute_step(&mut dev, &g.gripper, 0, &steps[0]).unwrap();
            (dev.clock(), dev.pose())
        };
        let (none, pose_none) = clock(0.0);
        let (some, pose_some) = clock(0.25);
        assert!(none > 0.0);
        assert!((some - none - 4.0 * 0.25).abs() < 1e-9, "{some} vs {none}");
        assert_eq!(pose_none, pose_some);
    }

    #[test]
    fn a_step_off_the_graph_is_refused() {
        let g = tetra();
        let nodes = path(&g);
        let mut steps = plan_from_path(&g.graph, &g.gripper, nodes).steps;
        steps[1].close_to -= 0.5;
        let e = resolve_nodes(&g, &mut steps.clone()).unwrap_err();
        assert!(matches!(e, PlanError::Step { step: 1, .. }), "{e}");
        assert!(e.to_string().starts_with("step 1: no node"), "{e}");
        assert_eq!(e.code(), ErrorCode::BadRequest);
        steps[1].close_to += 0.5;
        steps[1].set[0].h = (steps[1].set[0].h + 1) % g.gripper.height_levels as i32;
        let e = check_against_graph(&g, &steps).unwrap_err();
        assert!(matches!(e, PlanError::Step { step: 1, .. }), "{e}");
    }
}
