//! The graph artifact round-trips, a corrupt or stale file is refused, and plans over
//! the graph are valid walks whose steps respect the cell.

use pingrip_test_fixtures as fixtures;

use pingrip_planner::ManipulationGraph;
use pingrip_planner::enumerate;
use pingrip_planner::persist::{artifact_key, load, save};
use pingrip_planner::search::{bfs_path, dijkstra_path, reachable_from};
use pingrip_planner::{EnumerateOptions, Gripper, PreparedPart};
use pingrip_planner::{check_limits, plan_from_path, step_seconds};

fn tetra_graph(
    k: u32,
) -> (
    pingrip_geometry::Part,
    PreparedPart,
    Gripper,
    ManipulationGraph,
) {
    let part = fixtures::bundled("tetrahedron.obj");
    let g = fixtures::gripper(k);
    let prep = PreparedPart::new(&part, &g);
    let set = enumerate(&prep, &g, &EnumerateOptions::default());
    let feasible = set.grasps.into_iter().filter(|x| x.feasible()).collect();
    let graph = ManipulationGraph::build(&prep, feasible, &g).expect("graph builds");
    (part, prep, g, graph)
}

fn temp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("pingrip-test-{}-{name}", std::process::id()))
}

#[test]
fn artifact_round_trips_and_refuses_damage() {
    let (part, prep, g, graph) = tetra_graph(4);
    let key = artifact_key(&part, &g, false);
    let path = temp("graph.pingrip");
    save(&graph, &path, &key).expect("saves");
    let back = load(&path, &key, &prep, &g).expect("loads");
    assert_eq!(back.grasps, graph.grasps);
    assert_eq!(back.edges, graph.edges);
    assert_eq!(back.nodes, graph.nodes);
    assert_eq!(back.regions, graph.regions);
    // Stale: another gripper.
    let other = artifact_key(
        &part,
        &Gripper {
            grid: 5,
            ..g.clone()
        },
        false,
    );
    assert!(load(&path, &other, &prep, &g).is_err());
    // Intact and with the right key, but read against another part: its grasps name
    // faces that part does not have (or not as pin faces of that bottom). The regions are
    // computed from those faces on load, so this must be an error, not a panic.
    let block = fixtures::bundled("chamfered_block.obj");
    let block_prep = PreparedPart::new(&block, &g);
    let refused = load(&path, &key, &block_prep, &g);
    assert!(
        matches!(&refused, Err(e) if e.to_string().contains("do not match the part")),
        "{:?}",
        refused.map(|m| m.num_nodes())
    );
    // Corrupt: one flipped byte in the middle.
    let mut bytes = std::fs::read(&path).expect("reads");
    let mid = bytes.len() / 2;
    bytes[mid] ^= 0x5a;
    std::fs::write(&path, &bytes).expect("writes");
    assert!(load(&path, &key, &prep, &g).is_err());
    let _ = std::fs::remove_file(&path);
}

#[test]
fn plans_are_valid_walks_within_limits() {
    let (_, _, g, graph) = tetra_graph(5);
    assert!(graph.num_nodes() > 10);
    let start = 0;
    let reach = reachable_from(&graph.edges, start);
    let goal = *reach.last().expect("start reaches itself");
    let path = bfs_path(&graph.edges, start, goal).expect("goal is reachable");
    for w in path.windows(2) {
        assert!(graph.edges.has_edge(w[0], w[1]));
    }
    let plan = plan_from_path(&graph, &g, path.clone());
    assert_eq!(plan.steps.len(), path.len() - 1);
    check_limits(&plan, &g).expect("the default cell can execute it");
    for s in &plan.steps {
        assert!(s.open_to >= s.close_to - 1e-9, "open to δ* below δ0");
    }
    let (cost, fast) = dijkstra_path(&graph.edges, start, goal, |a, b| {
        step_seconds(&graph, &g, a, b)
    })
    .expect("reachable");
    assert!(
        cost <= plan.seconds + 1e-9,
        "fastest plan is not slower than the shortest"
    );
    assert!(
        fast.len() >= path.len(),
        "the shortest plan has the fewest steps"
    );
    let tight = Gripper {
        jaw_max: 1.0,
        ..g.clone()
    };
    if !plan.steps.is_empty() {
        assert!(check_limits(&plan, &tight).is_err());
    }
}
