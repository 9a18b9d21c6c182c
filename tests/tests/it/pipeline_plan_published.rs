//! path-search plans, and the actuator checks and executes plans, on the graph as
//! graph-build published it, not on the artifact: with graph-build's save thread stalled
//! before the artifact is written, plan queries right after the graph is published are
//! answered, they are the in-process planner's plans (fewest regrasps and fastest), and
//! the actuator runs one to its end (it used to need the artifact). No child
//! restarts.
use pingrip_test_fixtures::{gripper, part_bytes};
use pingrip_tests::pipeline::{CellSpec, REQUEST, TestCell, reference, run_job};

#[test]
fn plans_come_from_the_published_graph_before_any_artifact() {
    let cell = TestCell::start("pipeline_plan_published", &CellSpec::default());
    cell.arm("graph-build", "save");
    let mut client = cell.client();
    let g = gripper(4);
    let name = "tetrahedron.obj";
    let bytes = part_bytes(name);
    let want = reference(name, &bytes, &g);
    let got = run_job(&mut client, name, &bytes, &g);
    want.assert_matches(&got);
    // The save thread reached the hook: the artifact will not be written.
    TestCell::wait_stalled(&cell.hooks, "graph-build");
    let artifact = cell.store().artifact_path(got.job);
    let (from, goal) = want.endpoints();
    for fastest in [false, true] {
        let steps = client
            .plan(got.job, from, goal, fastest, REQUEST)
            .expect("a plan without the artifact");
        assert_eq!(
            steps,
            want.plan(from, goal, fastest),
            "plan {from} -> {goal} (fastest {fastest})"
        );
    }
    let plan = client
        .plan(got.job, from, goal, false, REQUEST)
        .expect("a plan");
    // Without the published graph the actuator would wait for the artifact, which is
    // never written here, and refuse the plan ("no graph to check the plan against").
    let mut steps = Vec::new();
    client
        .execute(got.job, &plan, REQUEST, |s| steps.push(s.step))
        .expect("the actuator runs the plan without the artifact");
    assert_eq!(steps, (0..plan.len() as u32).collect::<Vec<_>>());
    assert!(
        !artifact.exists(),
        "the artifact {} was not saved: the plans came from the samples",
        artifact.display()
    );
    let rows = cell.status();
    assert!(
        rows.iter()
            .all(|r| r.restarts == 0 && r.state == pingrip_wire::ChildState::Running),
        "no child went down: {rows:?}"
    );
}
