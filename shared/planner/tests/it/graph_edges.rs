//! The dominance edge builder gives exactly the edge set of the brute-force
//! point-in-ICS builder, for every small test part at small K (the brute force is
//! O(V²): larger sizes belong in the benches).

use pingrip_test_fixtures as fixtures;

use pingrip_planner::ManipulationGraph;
use pingrip_planner::enumerate;
use pingrip_planner::twins::build_edges_brute;
use pingrip_planner::{EnumerateOptions, Gripper, PreparedPart};

#[test]
fn dominance_equals_brute_force() {
    for name in fixtures::SMALL_PARTS {
        let part = fixtures::bundled(name);
        for k in [3, 4] {
            let g = Gripper {
                grid: k,
                height_levels: 4,
                ..Gripper::default()
            };
            let prep = PreparedPart::new(&part, &g);
            let set = enumerate(&prep, &g, &EnumerateOptions::paper());
            let graph = ManipulationGraph::build(&prep, set.grasps, &g).expect("graph builds");
            let brute = build_edges_brute(&graph.grasps, &graph.regions, &graph.nodes)
                .expect("brute builds");
            assert!(
                graph.edges.num_edges() > 0 || graph.num_nodes() < 2,
                "{name} K={k}: no edge at all"
            );
            if graph.edges != brute {
                let a: Vec<_> = graph.edges.edges().collect();
                let b: Vec<_> = brute.edges().collect();
                let missing: Vec<_> = b
                    .iter()
                    .filter(|e| !graph.edges.has_edge(e.0, e.1))
                    .take(5)
                    .collect();
                let extra: Vec<_> = a
                    .iter()
                    .filter(|e| !brute.has_edge(e.0, e.1))
                    .take(5)
                    .collect();
                panic!(
                    "{name} K={k}: {} vs {} edges; missing {missing:?} extra {extra:?}",
                    a.len(),
                    b.len()
                );
            }
        }
    }
}
