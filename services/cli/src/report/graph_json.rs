//! `pingrip graph --json`: the schema `pingrip/graph@1`.
//!
//! `nodes`, `edges`, `prototypes` (layers), `components` (weak) and the graph's grasps,
//! each the `pingrip/grasps@1` record plus `delta0` and `delta_star` (mm, `null` when
//! δ* is not finite). A grasp's `id` is its index in the graph (what `gID@SQ,SR` names),
//! which differs from its `pingrip grasps` id when infeasible grasps were left out.
//! Fields may be added, never renamed.

use pingrip_planner::ManipulationGraph;
use serde::Serialize;
use serde::ser::Serializer;

use super::grasps_json::{GraspJson, GripperJson, RegionJson};

/// The schema name and version.
pub const SCHEMA: &str = "pingrip/graph@1";

/// The whole document.
#[derive(Debug, Serialize)]
pub struct GraphDoc<'a> {
    /// Always [`SCHEMA`].
    pub schema: &'static str,
    /// Always `"mm"`.
    pub units: &'static str,
    /// The part's name.
    pub part: &'a str,
    /// True when the graph is over every Lemma-1 grasp (`--paper`).
    pub paper: bool,
    /// The gripper.
    pub gripper: GripperJson,
    /// Node count.
    pub nodes: u32,
    /// Edge count.
    pub edges: usize,
    /// Distinct prototypes (layers).
    pub prototypes: usize,
    /// Weakly connected components.
    pub components: u32,
    /// The graph's grasps, `id` = index in the graph.
    #[serde(serialize_with = "graph_grasps")]
    pub grasps: GraphGrasps<'a>,
}

/// The graph's grasps, serialised lazily.
#[derive(Debug, Clone, Copy)]
pub struct GraphGrasps<'a> {
    graph: &'a ManipulationGraph,
    pitch: f64,
}

fn graph_grasps<S: Serializer>(g: &GraphGrasps<'_>, s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(g.graph.grasps.iter().zip(&g.graph.regions).enumerate().map(
        |(id, (grasp, r))| {
            let mut j = GraspJson::new(id, grasp, g.pitch);
            j.region = Some(RegionJson::new(r.delta0, r.delta_star, g.pitch));
            j
        },
    ))
}

impl<'a> GraphDoc<'a> {
    /// The document of `graph` (`components` from [`pingrip_planner::search::components`]).
    pub fn new(
        part: &'a str,
        gripper: &pingrip_planner::Gripper,
        graph: &'a ManipulationGraph,
        paper: bool,
        components: u32,
    ) -> Self {
        GraphDoc {
            schema: SCHEMA,
            units: "mm",
            part,
            paper,
            gripper: GripperJson::new(gripper),
            nodes: graph.num_nodes(),
            edges: graph.edges.num_edges(),
            prototypes: graph.num_layers(),
            components,
            grasps: GraphGrasps {
                graph,
                pitch: gripper.pitch,
            },
        }
    }
}
