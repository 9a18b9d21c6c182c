//! One and three grasp-enum instances give the identical grasp set, graph and plan
//! (and both equal the in-process planner's unsharded result); the chunks of a stalled
//! instance are taken by the other; the shards' progress adds up to the whole job.
use std::collections::BTreeMap;

use pingrip_grasp_enum::CHUNKS_PER_SHARD;
use pingrip_planner::WorkPlan;
use pingrip_test_fixtures::{gripper, part_bytes};
use pingrip_tests::harness::{DEADLINE, poll_until};
use pingrip_tests::pipeline::{CellSpec, REQUEST, TestCell, obj_job, reference, run_job, sigkill};
use pingrip_wire::pipeline::{JobPhase, PROGRESS_WHOLE};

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

/// With the work handed out on demand, an instance stalled on its first chunk leaves
/// the rest of its share to the other, which takes it from the end; killed and
/// restarted, the stalled instance redoes exactly the chunk it held, and the job's
/// grasps, graph and plan are the unsharded ones.
#[test]
fn a_stalled_instance_s_chunks_are_taken_by_the_other() {
    let spec = CellSpec {
        grasp_enum: 2,
        path_search: 1,
        // No admission sample: every job's share goes through the handout.
        grasp_enum_args: "\"--admission-sample-ms\", \"0\"".into(),
        ..CellSpec::default()
    };
    let cell = TestCell::start("pipeline_shards_handout", &spec);
    let mut client = cell.client();
    let name = "poly10.obj";
    let (g, prep) = pingrip_test_fixtures::prepared(name, 4);
    let bytes = part_bytes(name);
    let want = reference(name, &bytes, &g);
    let chunks = WorkPlan::new(&prep, g.grid).chunks(2, CHUNKS_PER_SHARD);
    assert!(
        chunks.iter().filter(|c| c.shard == 0).count() > 2,
        "chunks to take"
    );
    assert!(
        chunks.iter().filter(|c| c.shard == 1).count() > 2,
        "chunks to take"
    );
    cell.arm("grasp-enum", "chunk");
    let (hooks, store, n) = (cell.hooks.clone(), cell.store(), chunks.len());
    let killer = std::thread::spawn(move || {
        let (instance, pid) = TestCell::wait_stalled(&hooks, "grasp-enum");
        // Wait until the other instance took every chunk left, then kill the stalled one.
        let claims = poll_until(DEADLINE, "every chunk taken", || {
            let job = *store.jobs().first()?;
            let bytes = std::fs::read(store.claims_path(job, 2, n)).ok()?;
            (bytes.len() == n && bytes.iter().all(|&b| b != 0)).then_some(bytes)
        });
        sigkill(pid);
        (instance, claims)
    });
    let got = run_job(&mut client, name, &bytes, &g);
    let (stalled, claims) = killer.join().expect("killer thread");
    want.assert_matches(&got);
    let other = 1 - stalled;
    // The stalled instance held its first own chunk; the other took all the rest.
    let first_own = chunks.iter().position(|c| c.shard == stalled);
    for (c, &b) in claims.iter().enumerate() {
        let taker = u32::from(b) - 1;
        let expected = if Some(c) == first_own { stalled } else { other };
        assert_eq!(taker, expected, "chunk {c} (of shard {})", chunks[c].shard);
    }
    let after = std::fs::read(cell.store().claims_path(got.job, 2, n)).expect("claims");
    assert_eq!(after, claims, "the restarted instance took no other chunk");
}

/// A running share reports its progress, and each shard's last report is its part of
/// the job's estimated work (its own chunks, those it took, those its admission ran):
/// the shards' last reports add up to the whole job, within rounding.
#[test]
fn the_shards_progress_adds_up_to_the_whole_job() {
    let spec = CellSpec {
        grasp_enum: 2,
        path_search: 1,
        grasp_enum_args: "\"--admission-sample-ms\", \"0\", \"--progress-ms\", \"1\"".into(),
        ..CellSpec::default()
    };
    let cell = TestCell::start("pipeline_shards_progress", &spec);
    let mut client = cell.client();
    let name = "poly10.obj";
    let (bytes, g) = (part_bytes(name), gripper(4));
    let want = reference(name, &bytes, &g);
    let job_spec = obj_job(name, &bytes, &g);
    let job = client.submit(&job_spec, DEADLINE).expect("submit the job");
    let mut reports: BTreeMap<u32, Vec<u32>> = BTreeMap::new();
    let got = client
        .wait_graph(job, DEADLINE, |p| {
            if p.phase == JobPhase::Progress {
                assert_eq!(p.total, PROGRESS_WHOLE);
                reports.entry(p.shard).or_default().push(p.count);
            }
        })
        .expect("the graph");
    want.assert_matches(&got);
    assert_eq!(reports.len(), 2, "both shards reported: {reports:?}");
    for (shard, counts) in &reports {
        assert!(counts.is_sorted(), "shard {shard} went back: {counts:?}");
    }
    let whole: u32 = reports.values().filter_map(|c| c.last()).sum();
    assert!(
        (PROGRESS_WHOLE - 2..=PROGRESS_WHOLE).contains(&whole),
        "the last reports add up to {whole} parts per million: {reports:?}"
    );
}
