//! Batches that never reach graph-build (discarded while it was slow, or the last one
//! lost) do not stall a job: once the shard is finished (shard file written, no
//! `pending-<i>` mark) graph-build completes it from the job store and the graph is the
//! in-process planner's.
use iceoryx2::prelude::*;
use pingrip_client::{Client, new_job_id};
use pingrip_geometry::mesh::{LoadOptions, MeshFormat, parse_part};
use pingrip_graph_build::GraphBuildConfig;
use pingrip_planner::enumerate;
use pingrip_planner::{EnumerateOptions, PreparedPart, Pruning};
use pingrip_runtime::{Shutdown, catalog, create_node};
use pingrip_store::{JobMeta, JobStore};
use pingrip_test_fixtures::{gripper, part_bytes};
use pingrip_tests::harness::{DEADLINE, TestDomain, poll_until};
use pingrip_tests::pipeline::{in_process_service, reference};
use pingrip_wire::{MessageKind, WireHeader};

#[test]
fn missing_batches_are_completed_from_the_store() {
    let domain = TestDomain::new("faults_lost_batches");
    let data = domain.dir.join("data");
    let (name, bytes, g) = ("tetrahedron.obj", part_bytes("tetrahedron.obj"), gripper(4));
    let want = reference(name, &bytes, &g);

    let shutdown = Shutdown::new();
    let service = in_process_service(&domain, "graph-build", 0, 1);
    let cfg = GraphBuildConfig::with_data_dir(&data);
    let s = shutdown.clone();
    let builder = std::thread::spawn(move || pingrip_graph_build::run(&service, cfg, &s));

    let mut client = Client::connect(&domain.config).expect("client");
    let node = create_node("lossy-shards", &domain.config).expect("node");
    let details = catalog::grasps(&node).expect("grasps");
    let publisher = details
        .publisher_builder()
        .initial_max_slice_len(8192)
        .allocation_strategy(AllocationStrategy::PowerOfTwo)
        .create()
        .expect("publisher");
    poll_until(DEADLINE, "graph-build subscribed", || {
        (details.dynamic_config().number_of_subscribers() >= 2).then_some(())
    });
    // What two grasp-enum shards leave in the store once they finished publishing
    // (written after graph-build started, so its start-up recovery does not see it).
    let store = JobStore::open(&data).expect("store");
    let job = new_job_id();
    let meta = JobMeta {
        name: name.into(),
        format: "obj".into(),
        gripper: g.clone(),
        shard_count: 2,
    };
    store.write_job(job, &meta, &bytes).expect("write the job");
    let p = parse_part(name, &bytes, MeshFormat::Obj, &LoadOptions::default()).expect("part");
    let prep = PreparedPart::new(&p, &g);
    let shards: Vec<_> = (0..2)
        .map(|s| {
            let opts = EnumerateOptions {
                pruning: Pruning::ProjectionShell,
                shard: Some((s, 2)),
                ..EnumerateOptions::default()
            };
            let set = enumerate(&prep, &g, &opts);
            store
                .write_shard(job, s, 2, &set.grasps)
                .expect("write a shard");
            set.grasps
        })
        .collect();

    // Shard 0: only the first of its two batches arrives. Shard 1: complete.
    let half = shards[0].len() / 2;
    let sends = [(0u32, 0u32, &shards[0][..half]), (1, 0, &shards[1][..])];
    for (shard, seq, grasps) in sends {
        let total = if shard == 0 { 2 } else { 1 };
        let mut sample = publisher.loan_slice_uninit(grasps.len()).expect("loan");
        *sample.user_header_mut() = WireHeader::new(MessageKind::GraspBatch, job)
            .with_shard(shard, 2)
            .with_seq(seq, total);
        sample.write_from_slice(grasps).send().expect("send");
    }

    let got = client.wait_graph(job, DEADLINE, |_| {}).expect("the graph");
    let (o, t) = want.graph.edges.as_parts();
    assert_eq!(got.offsets, o);
    assert_eq!(got.targets, t);
    assert_eq!(got.nodes, want.nodes());

    shutdown.request();
    builder
        .join()
        .expect("graph-build thread")
        .expect("graph-build stopped cleanly");
}
