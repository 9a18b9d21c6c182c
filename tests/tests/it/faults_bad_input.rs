//! Bad input never takes a service down: a malformed part, an oversized part, an
//! unknown schema version, a bad gripper, a plan request for an unknown graph or node
//! (or with a bad header), a plan that violates the cell's limits each get a clear
//! error back, and the next good request succeeds; no child restarted.
use pingrip_client::{Client, ClientError, JobSpec, new_job_id};
use pingrip_planner::Gripper;
use pingrip_test_fixtures::{gripper, part_bytes};
use pingrip_tests::harness::DEADLINE;
use pingrip_tests::pipeline::{CellSpec, REQUEST, TestCell, reference, run_job};
use pingrip_wire::{ErrorCode, MessageKind, PartFormat, PlanRequest, SCHEMA_VERSION, WireHeader};

fn refused(r: Result<impl std::fmt::Debug, ClientError>, code: ErrorCode, needle: &str) {
    match r {
        Err(ClientError::Refused {
            code: c, message, ..
        }) => {
            eprintln!("refused as expected: {c:?}: {message}");
            assert_eq!(c, code, "{message}");
            assert!(
                message.contains(needle),
                "`{message}` should mention `{needle}`"
            );
        }
        other => panic!("expected a refusal {code:?} mentioning `{needle}`, got {other:?}"),
    }
}

fn submit(client: &mut Client, bytes: &[u8], gripper: &Gripper) -> Result<u64, ClientError> {
    let spec = JobSpec {
        name: "bad",
        bytes,
        format: PartFormat::Obj,
        gripper,
    };
    client.submit(&spec, DEADLINE)
}

#[test]
fn bad_input_gets_an_error_and_the_next_request_succeeds() {
    let spec = CellSpec {
        max_part_bytes: 64 << 10,
        ..CellSpec::default()
    };
    let cell = TestCell::start("faults_bad_input", &spec);
    let mut client = cell.client();
    let g = gripper(4);

    // Jobs.
    refused(
        submit(&mut client, b"v 0 0 0\nv 1 0 0\nf 1 2 7\n", &g),
        ErrorCode::BadRequest,
        "bad",
    );
    refused(
        submit(&mut client, b"this is not a mesh\n", &g),
        ErrorCode::BadRequest,
        "bad",
    );
    let big = vec![b'#'; 100 << 10];
    refused(
        submit(&mut client, &big, &g),
        ErrorCode::BadRequest,
        "exceeds the limit",
    );
    let bad_gripper = Gripper {
        grid: 1,
        ..g.clone()
    };
    refused(
        submit(&mut client, &part_bytes("tetrahedron.obj"), &bad_gripper),
        ErrorCode::BadRequest,
        "grid",
    );
    let tetra = part_bytes("tetrahedron.obj");
    let job = new_job_id();
    let mut header = Client::job_header(
        job,
        &JobSpec {
            name: "tetrahedron",
            bytes: &tetra,
            format: PartFormat::Obj,
            gripper: &g,
        },
    );
    header.wire.schema_version = 999;
    client.submit_raw(header, &tetra).expect("send");
    refused(
        client.wait_accepted(job, DEADLINE),
        ErrorCode::SchemaMismatch,
        "schema version 999",
    );

    // The next good job goes through.
    let want = reference("tetrahedron.obj", &tetra, &g);
    let got = run_job(&mut client, "tetrahedron.obj", &tetra, &g);
    want.assert_matches(&got);

    // Plans.
    refused(
        client.plan(got.job ^ 0x5a5a, 0, 1, false, REQUEST),
        ErrorCode::NotFound,
        "unknown",
    );
    let nodes = want.graph.num_nodes();
    refused(
        client.plan(got.job, 0, nodes + 7, false, REQUEST),
        ErrorCode::NotFound,
        "not in the graph",
    );
    let mut bad = WireHeader::new(MessageKind::PlanRequest, got.job);
    bad.schema_version = SCHEMA_VERSION + 1;
    let req = PlanRequest {
        graph_id: got.job,
        to_node: 1,
        ..PlanRequest::default()
    };
    refused(
        client.plan_raw(bad, req, REQUEST),
        ErrorCode::SchemaMismatch,
        &format!("schema version {}", SCHEMA_VERSION + 1),
    );
    let (from, to) = want.endpoints();
    let steps = client
        .plan(got.job, from, to, false, REQUEST)
        .expect("a good plan");
    assert_eq!(steps, want.plan(from, to, false));

    // Execution.
    let mut violating = steps.clone();
    violating[0].open_to = 1.0e6;
    refused(
        client.execute(got.job, &violating, REQUEST, |_| {}),
        ErrorCode::BadRequest,
        "cell limits",
    );
    let mut nan = steps.clone();
    nan[1].close_to = f64::NAN;
    refused(
        client.execute(got.job, &nan, REQUEST, |_| {}),
        ErrorCode::BadRequest,
        "step 1: a jaw separation or pose value is not a finite number",
    );
    let mut off_plate = steps.clone();
    off_plate[0].set[0].q = 40;
    refused(
        client.execute(got.job, &off_plate, REQUEST, |_| {}),
        ErrorCode::BadRequest,
        "4x4 plate",
    );
    let mut bad = WireHeader::new(MessageKind::Execute, got.job);
    bad.schema_version = SCHEMA_VERSION + 2;
    refused(
        client.execute_raw(bad, &steps, REQUEST),
        ErrorCode::SchemaMismatch,
        &format!("schema version {}", SCHEMA_VERSION + 2),
    );
    let last = client
        .execute(got.job, &steps, REQUEST, |_| {})
        .expect("the good plan executes");
    assert_eq!(last.step as usize, steps.len() - 1);

    let rows = cell.status();
    assert!(
        rows.iter()
            .all(|r| r.restarts == 0 && r.state == pingrip_wire::ChildState::Running),
        "no child went down: {rows:?}"
    );
}
