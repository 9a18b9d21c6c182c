//! The dominance edge builder gives exactly the edge set of the brute-force
//! point-in-ICS builder, for every small test part at small K (the brute force is
//! O(V²): larger sizes belong in the benches).

mod common;

use pingrip_planner::graph::ManipulationGraph;
use pingrip_planner::graph::build::build_edges_brute;
use pingrip_planner::grasp::enumerate::enumerate;
use pingrip_planner::{EnumerateOptions, Gripper, PreparedPart};

#[test]
fn dominance_equals_brute_force() {
    for name in common::SMALL_PARTS {
        let part = common::load(name);
        for k in [3, 4] {
            let g = Gripper {
                grid: k,
                height_levels: 4,
                ..Gripper::default()
            };
            let prep = PreparedPart::new(&part, &g);
            let set = enumerate(&prep, &g, &EnumerateOptions::default(), true, None);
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

/// A graph assembled from regions computed in pieces (as graph-build does while the
/// shards arrive) is the graph `build` gives; regions that do not fit are refused.
#[test]
fn regions_computed_in_pieces_give_the_built_graph() {
    use pingrip_planner::graph::BuildTimes;
    use pingrip_planner::graph::nodes::{NodeSet, regions, regions_by};
    for name in common::SMALL_PARTS {
        let part = common::load(name);
        let g = Gripper {
            grid: 4,
            ..Gripper::default()
        };
        let prep = PreparedPart::new(&part, &g);
        let set = enumerate(&prep, &g, &EnumerateOptions::default(), false, None);
        let feasible: Vec<_> = set
            .grasps
            .into_iter()
            .filter(|x| x.feasibility.feasible)
            .collect();
        let built = ManipulationGraph::build(&prep, feasible.clone(), &g).expect("graph builds");
        let mut pieced = Vec::new();
        for chunk in feasible.chunks(7) {
            pieced.extend(regions(&prep, chunk, g.step()));
        }
        // Half of them known, half computed, written in place.
        let mixed = regions_by(
            &prep,
            feasible.len(),
            g.step(),
            |i| &feasible[i],
            |i| (i % 2 == 0).then(|| &pieced[i]),
        );
        assert_eq!(mixed, built.regions, "{name}: regions, half known");
        let nodes = NodeSet::new(&feasible, g.grid);
        let mut short = pieced.clone();
        short.pop();
        assert!(
            ManipulationGraph::from_regions(
                feasible.clone(),
                short,
                nodes.clone(),
                BuildTimes::default()
            )
            .is_err(),
            "{name}: one region missing is refused"
        );
        let graph = ManipulationGraph::from_regions(feasible, pieced, nodes, BuildTimes::default())
            .expect("graph from regions");
        assert_eq!(graph.regions, built.regions, "{name}: regions");
        assert_eq!(graph.nodes, built.nodes, "{name}: nodes");
        assert_eq!(graph.edges, built.edges, "{name}: edges");
        assert!(graph.edges.num_edges() > 0, "{name}: a graph with edges");
    }
}
