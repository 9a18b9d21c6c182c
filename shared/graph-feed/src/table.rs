//! The nodes of a held graph: the published records, or the graph of the artifact.
use pingrip_planner::{Csr, ManipulationGraph, NodeGrasp, NodeTable};
use pingrip_runtime::Received;
use pingrip_wire::{GraphGrasp, GraphGraspsHeader, GraphNode};
use pingrip_wire_convert::PublishedTable;

/// Where a held graph's nodes come from.
#[derive(Debug)]
pub enum Table {
    /// The records as published on `pingrip/graph-nodes` and `pingrip/graph-grasps`,
    /// checked against each other ([`Table::published`]).
    Published {
        /// The nodes.
        nodes: Received<GraphNode>,
        /// The grasps the nodes name.
        grasps: Received<GraphGrasp, GraphGraspsHeader>,
    },
    /// The graph of the job's artifact, its edges moved out ([`split_edges`]).
    Artifact(Box<ManipulationGraph>),
}

impl Table {
    /// The table of a published graph whose edges are `edges`, checked: one CSR row per
    /// node, and every node's grasp among the grasp records. The error says which
    /// failed.
    pub fn published(
        edges: &Csr,
        nodes: Received<GraphNode>,
        grasps: Received<GraphGrasp, GraphGraspsHeader>,
    ) -> Result<Self, String> {
        if edges.num_nodes() as usize != nodes.len() {
            return Err(format!(
                "{} CSR rows for {} nodes",
                edges.num_nodes(),
                nodes.len()
            ));
        }
        PublishedTable::new(&nodes, &grasps).map_err(|e| e.to_string())?;
        Ok(Table::Published { nodes, grasps })
    }

    /// Where the table came from, for the log.
    pub fn source(&self) -> &'static str {
        match self {
            Table::Published { .. } => "published samples",
            Table::Artifact(_) => "artifact",
        }
    }
}

impl NodeTable for Table {
    fn num_nodes(&self) -> u32 {
        match self {
            Table::Published { nodes, .. } => nodes.len() as u32,
            Table::Artifact(g) => g.num_nodes(),
        }
    }

    fn node_grasp(&self, n: u32) -> NodeGrasp {
        match self {
            // Checked consistent when it was made (`Table::published`).
            Table::Published { nodes, grasps } => PublishedTable { nodes, grasps }.node_grasp(n),
            Table::Artifact(g) => g.node_grasp(n),
        }
    }
}

/// A graph read back from its artifact, its edges moved out (to a search index, say):
/// the graph without edges keeps the nodes and grasps a [`Table::Artifact`] reads.
pub fn split_edges(mut graph: ManipulationGraph) -> (ManipulationGraph, Csr) {
    let n = graph.nodes.nodes.len();
    let no_edges = Csr::from_parts(vec![0; n + 1], Vec::new())
        .unwrap_or_else(|_| unreachable!("{n} + 1 zero offsets are a valid CSR"));
    let edges = std::mem::replace(&mut graph.edges, no_edges);
    (graph, edges)
}

#[cfg(test)]
mod tests {
    use super::*;
    use pingrip_planner::{Budget, EnumerateOptions, build_graph, enumerate};

    #[test]
    fn published_records_are_checked_against_the_edges_and_each_other() {
        let edges = Csr::from_parts(vec![0, 0, 0], Vec::new()).expect("two nodes, no edge");
        let node = |grasp_id| GraphNode {
            grasp_id,
            ..GraphNode::default()
        };
        let grasps = || Received::from(vec![GraphGrasp::default()]);
        let ok = Table::published(&edges, vec![node(0), node(0)].into(), grasps());
        assert_eq!(ok.map(|t| t.num_nodes()), Ok(2));
        let rows = Table::published(&edges, vec![node(0)].into(), grasps()).unwrap_err();
        assert_eq!(rows, "2 CSR rows for 1 nodes");
        let named = Table::published(&edges, vec![node(0), node(1)].into(), grasps());
        assert!(named.unwrap_err().contains("refers to grasp 1"));
    }

    #[test]
    fn the_artifact_table_keeps_the_nodes_and_gives_up_the_edges() {
        let (gripper, prep) = pingrip_test_fixtures::prepared("tetrahedron.obj", 4);
        let set = enumerate(&prep, &gripper, &EnumerateOptions::default());
        let graph = build_graph(&prep, set, &gripper, Budget::UNLIMITED).expect("it builds");
        let (nodes, edges) = (graph.num_nodes(), graph.edges.clone());
        let first = graph.node_grasp(0);
        let (rest, moved) = split_edges(graph);
        let table = Table::Artifact(Box::new(rest));
        assert_eq!(table.num_nodes(), nodes);
        assert_eq!(table.node_grasp(0), first);
        assert_eq!(moved, edges);
        let Table::Artifact(g) = &table else {
            panic!("an artifact table");
        };
        assert_eq!(g.edges.num_edges(), 0);
        assert_eq!(table.source(), "artifact");
    }
}
