//! graph-build merges a job's shards, each cut into the pieces its batches arrived in,
//! and builds the graph from the merged list. That list must be the in-process
//! planner's feasible grasps in their order, and so the graph its graph, bit for bit.
use pingrip_planner::ManipulationGraph;
use pingrip_planner::enumerate;
use pingrip_planner::{EnumerateOptions, Grasp, PreparedPart};
use pingrip_test_fixtures::{bundled, gripper};
use pingrip_wire_convert::merge_feasible;

#[test]
fn merged_shards_build_the_planners_graph() {
    for name in ["tetrahedron.obj", "poly10.obj"] {
        let part = bundled(name);
        for (k, shards) in [(4, 2), (5, 3)] {
            let gripper = gripper(k);
            let prep = PreparedPart::new(&part, &gripper);
            let all = enumerate(&prep, &gripper, &EnumerateOptions::default());
            let feasible: Vec<Grasp> = all
                .grasps
                .iter()
                .filter(|g| g.feasible())
                .copied()
                .collect();
            let want = ManipulationGraph::build(&prep, feasible.clone(), &gripper)
                .expect("the planner builds");
            // Shard s holds the units q with q % shards == s, cut in batches of 3.
            let shard = |s: u32| -> Vec<Grasp> {
                all.grasps
                    .iter()
                    .filter(|g| g.quadruple % shards == s)
                    .copied()
                    .collect()
            };
            let held: Vec<Vec<Grasp>> = (0..shards).map(shard).collect();
            let pieces: Vec<Vec<&[Grasp]>> = held.iter().map(|s| s.chunks(3).collect()).collect();
            let merged = merge_feasible(&pieces);
            assert_eq!(merged, feasible, "{name}, K = {k}: merged order");
            let got = ManipulationGraph::build(&prep, merged, &gripper).expect("builds");
            assert_eq!(got.regions, want.regions, "{name}: regions");
            assert_eq!(got.nodes.nodes, want.nodes.nodes, "{name}: nodes");
            assert_eq!(got.edges, want.edges, "{name}: edges");
            assert!(want.num_nodes() > 0, "{name}, K = {k}: a graph to compare");
        }
    }
}
