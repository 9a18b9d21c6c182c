//! The gripper the actuator drives: a [`SimulatedGripper`] holding the job's part (read
//! from the job store), placed from the job's graph (as published, or read back from its
//! artifact after a restart), and the checks of a plan against the graph it came from.
use std::rc::Rc;

use pingrip_graph_feed::{Published, Table, split_edges};
use pingrip_gripper::sim::{SimulatedGripper, Timing};
use pingrip_gripper::verify::VerifyError;
use pingrip_gripper::verify::device_at_node;
use pingrip_gripper::{DeviceError, GripperDevice};
use pingrip_planner::{Csr, Gripper, NodeTable, PlanStep, node_placement, plan_from_path};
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

/// A job's graph as the actuator holds it: the node table and the edges.
#[derive(Debug)]
pub struct HeldGraph {
    /// The nodes and their grasps.
    pub table: Table,
    /// Edges s → s′.
    pub edges: Csr,
}

impl HeldGraph {
    /// A graph read back from its artifact (or built in this process).
    pub fn of(graph: pingrip_planner::ManipulationGraph) -> Self {
        let (rest, edges) = split_edges(graph);
        Self {
            table: Table::Artifact(Box::new(rest)),
            edges,
        }
    }

    /// The graph of a job's published samples, checked: the CSR valid, one row per
    /// node, every node's grasp among the grasp records.
    pub fn published(job: u64, p: Published) -> Result<(Self, Gripper), String> {
        let edges =
            Csr::from_parts(p.offsets, p.targets).map_err(|e| format!("graph {job}: {e}"))?;
        let table =
            Table::published(&edges, p.nodes, p.grasps).map_err(|e| format!("graph {job}: {e}"))?;
        Ok((Self { table, edges }, p.gripper))
    }
}

/// The job's part, gripper and graph.
#[derive(Debug)]
pub struct JobGraph {
    /// The job's part.
    pub part: pingrip_geometry::Part,
    /// The gripper the job was planned for.
    pub gripper: Gripper,
    /// Its manipulation graph.
    pub graph: Rc<HeldGraph>,
}

/// How long a plan's check waits for its graph's artifact when the actuator holds no
/// published copy of the graph: only after a restart of its own (it missed the samples),
/// and only when graph-build has not saved the artifact yet (it saves right after
/// publishing). The check runs on the service loop, so the wait stays well inside the
/// heartbeat deadline.
pub const ARTIFACT_WAIT: std::time::Duration = std::time::Duration::from_secs(1);

/// Job `job`'s part from the store, with its graph: `held` (the published graph, with
/// its gripper) when the actuator has it, else the graph's artifact.
pub fn load(
    store: &JobStore,
    job: u64,
    held: Option<(Rc<HeldGraph>, Gripper)>,
) -> Result<JobGraph, PlanError> {
    let stored = store
        .read_job(job)
        .map_err(|error| PlanError::Job { job, error })?;
    let (graph, gripper) = match held {
        Some(h) => h,
        None => {
            store.await_artifact(job, ARTIFACT_WAIT);
            let (_, graph) = store
                .load_graph(&stored)
                .map_err(|error| PlanError::Graph { job, error })?;
            (Rc::new(HeldGraph::of(graph)), stored.meta.gripper)
        }
    };
    Ok(JobGraph {
        part: stored.part,
        gripper,
        graph,
    })
}

/// Names the nodes of wire steps, which carry none: each step's target is the node with
/// its pins, jaw separations and pose; the first step's source a node with an edge to
/// it whose pins stand where the step retracts (the lowest such node when several do),
/// every later step's source the target before it.
pub fn resolve_nodes(g: &JobGraph, steps: &mut [PlanStep]) -> Result<(), PlanError> {
    let (table, edges) = (&g.graph.table, &g.graph.edges);
    let n = table.num_nodes();
    let pitch = g.gripper.pitch;
    let close = |a: f64, b: f64| (a - b).abs() <= JAW_MATCH_MM;
    let mut prev: Option<u32> = None;
    for (i, s) in steps.iter_mut().enumerate() {
        let to = (0..n)
            .find(|&t| {
                let node = table.node_grasp(t);
                let (pins, c, o) = node.placement(&g.gripper);
                let [x, y, th] = node.node_pose();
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
            let (pins, _, _) = node_placement(table, &g.gripper, f);
            let mut at: Vec<[i32; 2]> = pins.iter().map(|p| [p.q, p.r]).collect();
            at.sort_unstable();
            at == retract && edges.has_edge(f, to)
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
    let table = &g.graph.table;
    let n = table.num_nodes();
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
        let planned = &plan_from_path(table, &g.gripper, vec![s.from, s.to]).steps[0];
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
    let mut dev = device_at_node(&g.part, &g.graph.table, &g.gripper, node, timing)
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
    use pingrip_wire_convert::{graph_grasp, graph_node};

    /// The tetrahedron's graph on a 4×4 plate, held as its artifact is read back
    /// (`published` false) or as its records are published.
    fn tetra(published: bool) -> JobGraph {
        let part = pingrip_test_fixtures::bundled("tetrahedron.obj");
        let (gripper, prep) = pingrip_test_fixtures::prepared("tetrahedron.obj", 4);
        let set = enumerate(&prep, &gripper, &EnumerateOptions::default());
        let graph = build_graph(&prep, set, &gripper, Budget::UNLIMITED).unwrap();
        let held = if published {
            let nodes: Vec<_> = graph.nodes.nodes.iter().map(graph_node).collect();
            let grasps: Vec<_> = (graph.grasps.iter().zip(&graph.regions))
                .map(|(g, r)| graph_grasp(g, r))
                .collect();
            let (offsets, targets) = graph.edges.as_parts();
            let p = Published {
                offsets: offsets.to_vec(),
                targets: targets.to_vec(),
                nodes: nodes.into(),
                grasps: grasps.into(),
                gripper: gripper.clone(),
            };
            HeldGraph::published(1, p).unwrap().0
        } else {
            HeldGraph::of(graph)
        };
        JobGraph {
            part,
            gripper,
            graph: Rc::new(held),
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
        for published in [false, true] {
            let g = tetra(published);
            let nodes = path(&g);
            let planned = plan_from_path(&g.graph.table, &g.gripper, nodes.clone()).steps;
            let mut wire: Vec<PlanStep> = planned
                .iter()
                .map(|s| PlanStep {
                    from: 0,
                    to: 0,
                    ..s.clone()
                })
                .collect();
            resolve_nodes(&g, &mut wire).unwrap();
            // The targets are the plan's; the first source is a node holding the part
            // with the same pins and an edge to the first target.
            assert_eq!(wire[0].to, nodes[1]);
            assert_eq!(wire[1].from, nodes[1]);
            assert_eq!(wire[1].to, nodes[2]);
            assert!(g.graph.edges.has_edge(wire[0].from, nodes[1]));
            check_against_graph(&g, &wire).unwrap();
            // The device starts holding the part at the first source.
            let dev = device_for(&g, &wire, 0, &SimGripper::default(), 0.05, 0.0).unwrap();
            let [x, y, th] = g.graph.table.node_grasp(wire[0].from).node_pose();
            let p = g.gripper.pitch;
            assert_eq!(dev.pose(), [x * p, y * p, th], "published: {published}");
        }
    }

    #[test]
    fn the_published_records_hold_what_the_artifact_holds() {
        let (a, p) = (tetra(false), tetra(true));
        assert_eq!(a.graph.edges, p.graph.edges);
        let n = a.graph.table.num_nodes();
        assert_eq!(p.graph.table.num_nodes(), n);
        for v in 0..n {
            assert_eq!(
                a.graph.table.node_grasp(v),
                p.graph.table.node_grasp(v),
                "node {v}"
            );
        }
        assert_eq!(p.graph.table.source(), "published samples");
    }

    #[test]
    fn published_records_that_disagree_are_refused() {
        let g = tetra(false);
        let (offsets, targets) = g.graph.edges.as_parts();
        let records = |nodes: usize| Published {
            offsets: offsets.to_vec(),
            targets: targets.to_vec(),
            nodes: vec![pingrip_wire::GraphNode::default(); nodes].into(),
            grasps: vec![pingrip_wire::GraphGrasp::default()].into(),
            gripper: g.gripper.clone(),
        };
        let n = g.graph.table.num_nodes() as usize;
        let e = HeldGraph::published(3, records(n + 1)).unwrap_err();
        assert!(e.contains("CSR rows"), "{e}");
        let mut bad = records(n);
        bad.nodes = vec![
            pingrip_wire::GraphNode {
                grasp_id: 1,
                ..Default::default()
            };
            n
        ]
        .into();
        let e = HeldGraph::published(3, bad).unwrap_err();
        assert!(e.contains("refers to grasp 1"), "{e}");
    }

    #[test]
    fn the_simulated_gripper_waits_the_cells_settle_time_after_every_motion() {
        // A step is four motions (open, retract, set, close); the settle time is added
        // to each, the motions themselves do not change with it.
        let g = tetra(true);
        let steps = plan_from_path(&g.graph.table, &g.gripper, path(&g)).steps;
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
        for published in [false, true] {
            let g = tetra(published);
            let nodes = path(&g);
            let mut steps = plan_from_path(&g.graph.table, &g.gripper, nodes).steps;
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
}
