//! The planner from a caller's side: the manipulation graph of an enumeration
//! ([`build_graph`]) and a plan on it ([`plan`]), the two steps every user of the planner
//! (the CLI, graph-build, the tests and the benches) takes after enumerating.

use crate::graph::ManipulationGraph;
use crate::graph::budget::GraphBuildError;
use crate::grasp::budget::Budget;
use crate::grasp::{Grasp, GraspSet};
use crate::gripper::Gripper;
use crate::plan::{Plan, plan_from_path, step_seconds};
use crate::prepared::PreparedPart;
use crate::search::{bfs_path, dijkstra_path};

/// What a plan minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Objective {
    /// The fewest regrasps (breadth-first search).
    #[default]
    FewestRegrasps,
    /// The shortest actuation time (Dijkstra on [`step_seconds`]).
    Fastest,
}

/// The manipulation graph of `set`: its feasible grasps (all of them when `set` was
/// enumerated in the paper's model), built within `budget`. A partial enumeration is refused: a graph over part
/// of the grasps would miss edges.
///
/// ```
/// use pingrip_geometry::mesh::{LoadOptions, load_part};
/// use pingrip_planner::{Budget, enumerate};
/// use pingrip_planner::{EnumerateOptions, Gripper, Objective, PreparedPart, build_graph, plan};
///
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../deploy/parts/tetrahedron.obj");
/// let part = load_part(path.as_ref(), &LoadOptions::default()).unwrap();
/// let gripper = Gripper { grid: 4, ..Gripper::default() };
/// let prep = PreparedPart::new(&part, &gripper);
/// let set = enumerate(&prep, &gripper, &EnumerateOptions::default());
/// let graph = build_graph(&prep, set, &gripper, Budget::UNLIMITED).unwrap();
/// let (from, to) = graph.edges.edges().next().unwrap(); // an edge: a one-step plan
/// let p = plan(&graph, &gripper, from, to, Objective::FewestRegrasps).unwrap();
/// assert_eq!(p.nodes, vec![from, to]);
/// assert_eq!(p.steps.len(), 1);
/// ```
pub fn build_graph(
    prep: &PreparedPart,
    set: GraspSet,
    gripper: &Gripper,
    budget: Budget,
) -> Result<ManipulationGraph, GraphBuildError> {
    if let Some(p) = set.partial {
        return Err(GraphBuildError::Partial(p));
    }
    let grasps = set.grasps.into_iter().filter(Grasp::feasible).collect();
    ManipulationGraph::build_within(prep, grasps, gripper, budget)
}

/// The plan from node `from` to node `to` that minimises `objective`, or `None` when
/// `to` cannot be reached (see [`build_graph`] for an example).
pub fn plan(
    graph: &ManipulationGraph,
    gripper: &Gripper,
    from: u32,
    to: u32,
    objective: Objective,
) -> Option<Plan> {
    let path = match objective {
        Objective::FewestRegrasps => bfs_path(&graph.edges, from, to),
        Objective::Fastest => dijkstra_path(&graph.edges, from, to, |s, t| {
            step_seconds(graph, gripper, s, t)
        })
        .map(|(_, p)| p),
    }?;
    Some(plan_from_path(graph, gripper, path))
}
