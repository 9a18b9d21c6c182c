//! The whole pipeline through the supervisor (real service binaries: 2 grasp-enum
//! shards, graph-build, 2 path-search replicas, actuator) gives exactly the grasp set,
//! graph and plans of the in-process planner, for the tetrahedron and poly10 at K = 4,
//! and executes the plan; a client without grasp batches gets the same graph.
//!
//! The job's gripper has speeds other than the defaults: before they travelled with the
//! job (wire schema 3), the online plans were timed with grasp-enum's default speeds
//! and their step times differed from the in-process ones.
use pingrip_planner::Gripper;
use pingrip_test_fixtures::{gripper, part_bytes};
use pingrip_tests::pipeline::{CellSpec, REQUEST, TestCell, reference, run_job};

#[test]
fn pipeline_matches_the_in_process_planner() {
    let cell = TestCell::start("pipeline_reference", &CellSpec::default());
    let mut client = cell.client();
    let g = Gripper {
        jaw_speed: 7.5,
        pin_speed: 3.25,
        ..gripper(4)
    };
    for name in ["tetrahedron.obj", "poly10.obj"] {
        let bytes = part_bytes(name);
        let want = reference(name, &bytes, &g);
        eprintln!(
            "{name}: {} grasps ({} feasible, infeasible by reason {:?}), {} nodes in-process",
            want.found,
            want.grasps.len(),
            want.infeasible,
            want.graph.num_nodes()
        );
        let got = run_job(&mut client, name, &bytes, &g);
        want.assert_matches(&got);
        if name == "tetrahedron.obj" {
            // A client that leaves the grasp batches to graph-build (the demo, the CLI)
            // gets the same graph and the shards' grasp count, and no grasp records.
            let mut lean = cell.client_without_grasps();
            let r = run_job(&mut lean, name, &bytes, &g);
            assert!(r.grasps.is_empty() && !r.grasps_complete);
            assert_eq!(
                r.grasp_count,
                want.grasps.len() as u64,
                "reported grasp count"
            );
            let (o, t) = want.graph.edges.as_parts();
            assert_eq!((&r.offsets[..], &r.targets[..]), (o, t), "graph");
            assert_eq!(r.nodes, want.nodes(), "graph nodes");
        }
        let (from, goal) = want.endpoints();
        for fastest in [false, true] {
            let steps = client
                .plan(got.job, from, goal, fastest, REQUEST)
                .expect("a plan");
            assert_eq!(
                steps,
                want.plan(from, goal, fastest),
                "{name}: plan {from} -> {goal} (fastest {fastest})"
            );
        }
        // A repeated goal is answered too (warm goal-tree cache).
        let again = client
            .plan(got.job, from, goal, false, REQUEST)
            .expect("a repeated plan");
        assert_eq!(again, want.plan(from, goal, false));
        let steps = want.plan(from, goal, false);
        let mut seen = Vec::new();
        let last = client
            .execute(got.job, &steps, REQUEST, |s| seen.push(s.step))
            .expect("the plan executes");
        let n = steps.len() as u32;
        assert!(n > 0, "{name}: a plan with steps");
        assert_eq!(
            seen,
            (0..n).collect::<Vec<_>>(),
            "{name}: every step reported once, in order"
        );
        let end = steps.last().expect("a step");
        assert_eq!(last.jaw_opening, end.close_to);
        // The actuator's gripper simulates the part (issue 17): it ends within the
        // simulator's tolerance of the planned pose, not bit for bit on it.
        let (p, q) = (last.pose, end.pose_after);
        assert!(
            (p.x - q.x).abs() < 0.01
                && (p.y - q.y).abs() < 0.01
                && (p.theta - q.theta).abs() < 1e-3,
            "{name}: the part ends at {p:?}, planned {q:?}"
        );
    }
    let rows = cell.status();
    assert!(
        rows.iter().all(|r| r.restarts == 0),
        "no child restarted: {rows:?}"
    );
}
