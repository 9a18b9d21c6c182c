//! One and three grasp-enum instances give the identical grasp set, graph and plan
//! (and both equal the in-process planner's unsharded result).
use pingrip_test_fixtures::{gripper, part_bytes};
use pingrip_tests::pipeline::{CellSpec, REQUEST, TestCell, reference, run_job};

fn check_with_shards(grasp_enum: u32) {
    let spec = CellSpec {
        grasp_enum,
        path_search: 1,
        ..CellSpec::default()
    };
    let cell = TestCell::start(&format!("pipeline_shards_{grasp_enum}"), &spec);
    let mut client = cell.client();
    let g = gripper(4);
    for name in ["tetrahedron.obj", "poly10.obj"] {
        let bytes = part_bytes(name);
        let want = reference(name, &bytes, &g);
        let got = run_job(&mut client, name, &bytes, &g);
        want.assert_matches(&got);
        let (from, goal) = want.endpoints();
        let steps = client
            .plan(got.job, from, goal, false, REQUEST)
            .expect("a plan");
        assert_eq!(
            steps,
            want.plan(from, goal, false),
            "{name} with {grasp_enum} shards"
        );
    }
}

#[test]
fn one_grasp_enum_instance_gives_the_unsharded_result() {
    check_with_shards(1);
}

#[test]
fn three_grasp_enum_instances_give_the_unsharded_result() {
    check_with_shards(3);
}
