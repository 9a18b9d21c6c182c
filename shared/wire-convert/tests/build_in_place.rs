//! graph-build builds a small job's graph from its grasps in place: the batch that
//! completed the job as wire records in its sample, the earlier batches as planner
//! grasps. That graph must be the in-process planner's, bit for bit: the same regions,
//! nodes and edges, and the same grasp list once copied for the artifact.
use pingrip_planner::graph::ManipulationGraph;
use pingrip_planner::graph::input::GraphGrasp;
use pingrip_planner::grasp::enumerate::enumerate;
use pingrip_planner::{EnumerateOptions, Grasp, PreparedPart};
use pingrip_test_fixtures::{bundled, gripper};
use pingrip_wire_convert::{Piece, merged_items, to_detail, to_grasps, to_grasps_here};

#[test]
fn in_place_build_from_mixed_pieces_is_the_planners_graph() {
    for name in ["tetrahedron.obj", "poly10.obj"] {
        let part = bundled(name);
        for (k, shards) in [(4, 2), (5, 3)] {
            let gripper = gripper(k);
            let prep = PreparedPart::new(&part, &gripper);
            let all = enumerate(&prep, &gripper, &EnumerateOptions::default(), false, None);
            let feasible: Vec<Grasp> = all
                .grasps
                .iter()
                .filter(|g| g.feasibility.feasible)
                .cloned()
                .collect();
            let want = ManipulationGraph::build(&prep, feasible.clone(), &gripper)
                .expect("the planner builds");
            // Shard s holds the quadruples q with q % shards == s; the last shard arrives
            // as wire records, the others as planner grasps (cut in two pieces each).
            let shard = |s: u32| -> Vec<Grasp> {
                all.grasps
                    .iter()
                    .filter(|g| g.quadruple % shards == s)
                    .cloned()
                    .collect()
            };
            let planner: Vec<Vec<Grasp>> = (0..shards - 1).map(shard).collect();
            let wire: Vec<_> = shard(shards - 1).iter().map(to_detail).collect();
            let mut pieces: Vec<Vec<Piece<'_>>> = planner
                .iter()
                .map(|s| {
                    let (a, b) = s.split_at(s.len() / 2);
                    vec![Piece::Grasps(a), Piece::Grasps(b)]
                })
                .collect();
            pieces.push(vec![Piece::Wire(&wire)]);
            let items = merged_items(&pieces);
            assert_eq!(items.len(), feasible.len(), "{name} K={k}");
            for (i, g) in items.iter().zip(&feasible) {
                assert_eq!(
                    (
                        i.bottom(),
                        i.cells(),
                        i.mu(),
                        i.theta(),
                        i.x(),
                        i.y(),
                        i.delta()
                    ),
                    (g.bottom, g.cells(), g.mu, g.theta, g.x, g.y, g.delta),
                    "{name} K={k}: a grasp read in place differs"
                );
            }
            let built = ManipulationGraph::build_from(&prep, &items, &gripper)
                .expect("the in-place build builds");
            assert!(want.edges.num_edges() > 0, "{name} K={k}: no edge at all");
            assert_eq!(built.regions, want.regions, "{name} K={k}: regions");
            assert_eq!(built.nodes, want.nodes, "{name} K={k}: nodes");
            assert_eq!(
                (built.edges.offsets(), built.edges.num_edges()),
                (want.edges.as_parts().0, want.edges.num_edges()),
                "{name} K={k}: edge offsets"
            );
            assert_eq!(
                to_grasps(&items),
                want.grasps,
                "{name} K={k}: merged grasps"
            );
            let graph = ManipulationGraph::from_built(to_grasps_here(&items), built);
            assert_eq!(graph.edges, want.edges, "{name} K={k}: edges");
            assert_eq!(
                graph.grasps, want.grasps,
                "{name} K={k}: the artifact's grasps"
            );
        }
    }
}
