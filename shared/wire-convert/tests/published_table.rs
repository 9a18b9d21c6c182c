//! path-search plans on the records graph-build publishes (`GraphNode`, `GraphGrasp`)
//! instead of the graph. Its plans must be the graph's, step for step: every node's
//! placement, every edge's actuation time, and the plans of many paths.
use pingrip_planner::search::{bfs_path, reachable_from};
use pingrip_planner::{
    EnumerateOptions, ManipulationGraph, NodeTable, PreparedPart, enumerate, node_placement,
    plan_from_path, step_seconds,
};
use pingrip_test_fixtures::{bundled, gripper};
use pingrip_wire::{GraphGrasp, GraphNode};
use pingrip_wire_convert::{PublishedTable, TableError, graph_grasp, graph_node};

fn graph(name: &str, k: u32) -> (ManipulationGraph, pingrip_planner::Gripper) {
    let part = bundled(name);
    let gripper = gripper(k);
    let prep = PreparedPart::new(&part, &gripper);
    let set = enumerate(&prep, &gripper, &EnumerateOptions::default());
    let feasible = set.grasps.into_iter().filter(|g| g.feasible()).collect();
    let graph = ManipulationGraph::build(&prep, feasible, &gripper).expect("the graph builds");
    (graph, gripper)
}

/// The records as graph-build publishes them.
fn records(g: &ManipulationGraph) -> (Vec<GraphNode>, Vec<GraphGrasp>) {
    let nodes = g.nodes.nodes.iter().map(graph_node).collect();
    let grasps = g
        .grasps
        .iter()
        .zip(&g.regions)
        .map(|(s, r)| graph_grasp(s, r))
        .collect();
    (nodes, grasps)
}

#[test]
fn plans_on_the_published_records_are_the_graphs_plans() {
    for (name, k) in [
        ("tetrahedron.obj", 4),
        ("poly10.obj", 4),
        ("tetrahedron.obj", 3),
    ] {
        let (g, gripper) = graph(name, k);
        let (nodes, grasps) = records(&g);
        let table = PublishedTable::new(&nodes, &grasps).expect("a consistent table");
        assert_eq!(table.num_nodes(), g.num_nodes());
        assert!(g.num_nodes() > 100, "{name}: a graph worth checking");
        for n in 0..g.num_nodes() {
            assert_eq!(
                node_placement(&table, &gripper, n),
                node_placement(&g, &gripper, n),
                "{name}: node {n}"
            );
        }
        let mut checked = 0;
        for (s, t) in g.edges.edges().step_by(7) {
            assert_eq!(
                step_seconds(&table, &gripper, s, t).to_bits(),
                step_seconds(&g, &gripper, s, t).to_bits(),
                "{name}: edge {s} -> {t}"
            );
            checked += 1;
        }
        assert!(checked > 1000, "{name}: {checked} edges");
        // Paths between spread-out node pairs, as path-search answers them.
        let n = g.num_nodes();
        let mut plans = 0;
        for i in 0..40u32 {
            let from = (i * 7919) % n;
            let reach = reachable_from(&g.edges, from);
            for j in 0..10 {
                let to = reach[(j * 104_729 + 13) % reach.len()];
                let path = bfs_path(&g.edges, from, to).expect("reachable");
                let want = plan_from_path(&g, &gripper, path.clone());
                let got = plan_from_path(&table, &gripper, path);
                assert_eq!(got, want, "{name}: plan {from} -> {to}");
                plans += usize::from(want.steps.len() > 1);
            }
        }
        assert!(plans > 20, "{name}: {plans} plans of several steps");
    }
}

#[test]
fn a_node_naming_a_missing_grasp_is_refused() {
    let (g, _) = graph("tetrahedron.obj", 3);
    let (mut nodes, grasps) = records(&g);
    let last = nodes.len() - 1;
    nodes[last].grasp_id = grasps.len() as u32;
    assert_eq!(
        PublishedTable::new(&nodes, &grasps).unwrap_err(),
        TableError::GraspOutOfRange {
            node: last as u32,
            grasp: grasps.len() as u32,
            grasps: grasps.len()
        }
    );
}
