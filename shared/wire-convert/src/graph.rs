//! A graph's nodes and grasps as they travel ([`GraphNode`], [`GraphGrasp`]), and the
//! planner's [`NodeTable`] over them ([`PublishedTable`]): a plan made from the published
//! records is the plan made from the graph.
use pingrip_planner::ics::Ics;
use pingrip_planner::{Grasp, Node, NodeGrasp, NodeTable};
use pingrip_wire::{GraphGrasp, GraphNode};

/// The wire record of a graph node.
pub fn graph_node(n: &Node) -> GraphNode {
    GraphNode {
        grasp_id: n.grasp,
        shift_q: i32::from(n.sq),
        shift_r: i32::from(n.sr),
        reserved: 0,
    }
}

/// What plans need of a graph's grasp `g` with its region `region`.
pub fn graph_grasp(g: &Grasp, region: &Ics) -> GraphGrasp {
    GraphGrasp {
        pins: g.pins.map(|p| [p.q, p.r, p.h]),
        bottom: g.bottom,
        delta: g.delta,
        delta_star: region.delta_star,
        pose: [g.x, g.y, g.theta],
    }
}

/// The published node and grasp records of one graph, as plans read them.
#[derive(Debug, Clone, Copy)]
pub struct PublishedTable<'a> {
    /// The nodes (`pingrip/graph-nodes`).
    pub nodes: &'a [GraphNode],
    /// The grasps the nodes refer to (`pingrip/graph-grasps`).
    pub grasps: &'a [GraphGrasp],
}

/// Why published records do not make a node table.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TableError {
    /// A node names a grasp that is not in the grasp records.
    #[error("node {node} refers to grasp {grasp}, but the graph has {grasps} grasps")]
    GraspOutOfRange {
        /// The node.
        node: u32,
        /// The grasp it names.
        grasp: u32,
        /// Grasp records received.
        grasps: usize,
    },
}

impl<'a> PublishedTable<'a> {
    /// The table of `nodes` and `grasps`, checked: every node's grasp is in `grasps`.
    pub fn new(nodes: &'a [GraphNode], grasps: &'a [GraphGrasp]) -> Result<Self, TableError> {
        if let Some((i, n)) = nodes
            .iter()
            .enumerate()
            .find(|(_, n)| n.grasp_id as usize >= grasps.len())
        {
            return Err(TableError::GraspOutOfRange {
                node: i as u32,
                grasp: n.grasp_id,
                grasps: grasps.len(),
            });
        }
        Ok(Self { nodes, grasps })
    }
}

impl NodeTable for PublishedTable<'_> {
    fn num_nodes(&self) -> u32 {
        self.nodes.len() as u32
    }

    fn node_grasp(&self, n: u32) -> NodeGrasp {
        let node = &self.nodes[n as usize];
        let g = &self.grasps[node.grasp_id as usize];
        NodeGrasp {
            bottom: g.bottom,
            pins: g.pins,
            shift: [node.shift_q, node.shift_r],
            delta: g.delta,
            delta_star: g.delta_star,
            pose: g.pose,
        }
    }
}
