//! When grasp-enum writes a published shard's file (see the grasp-enum crate docs): once
//! the job's graph is published, not while graph-build and the clients still work on the
//! job; and, with no graph coming, after `persist_after` at the latest. Services run
//! in-process (one thread each, no supervisor).
use std::path::Path;
use std::time::{Duration, Instant, SystemTime};

use iceoryx2::prelude::*;
use pingrip_client::Client;
use pingrip_graph_build::GraphBuildConfig;
use pingrip_runtime::{Shutdown, catalog, create_node};
use pingrip_store::JobStore;
use pingrip_test_fixtures::{gripper, part_bytes};
use pingrip_tests::harness::{DEADLINE, TestDomain, poll_until};
use pingrip_tests::pipeline::{in_process_service, obj_job, run_job, spawn_grasp_enums, stop_all};

/// Runs two grasp-enum instances (waiting at most `persist_after`) and, when `graph`,
/// graph-build, all on `data`; `f` gets a connected client. Stops them afterwards.
fn with_services(
    test: &str,
    persist_after: Duration,
    graph: bool,
    f: impl FnOnce(&mut Client, &JobStore),
) {
    let domain = TestDomain::new(test);
    let data = domain.dir.join("data");
    let shutdown = Shutdown::new();
    let mut threads = spawn_grasp_enums(&domain, &data, &shutdown, |cfg| {
        cfg.persist_after_ms = persist_after.as_millis() as u64;
    });
    if graph {
        let gb_service = in_process_service(&domain, "graph-build", 0, 1);
        let gb = GraphBuildConfig::with_data_dir(&data);
        let s = shutdown.clone();
        threads.push(std::thread::spawn(move || {
            pingrip_graph_build::run(&gb_service, gb, &s)
        }));
    }
    {
        let mut client = Client::connect(&domain.config).expect("connect");
        if graph {
            // graph-build must get the batches: a shard published before it subscribed
            // is only read from its file, which then comes first (by design).
            let node = create_node("persist-test", &domain.config).expect("node");
            let details = catalog::grasps(&node).expect("grasps");
            poll_until(DEADLINE, "graph-build and the client subscribed", || {
                (details.dynamic_config().number_of_subscribers() >= 2).then_some(())
            });
        }
        let store = JobStore::open(&data).expect("the job store");
        f(&mut client, &store);
    }
    stop_all(&shutdown, threads);
}

fn modified(path: &Path) -> SystemTime {
    std::fs::metadata(path)
        .and_then(|m| m.modified())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn shard_files_are_written_after_the_graph_is_published() {
    // A long `persist_after`: only the published graph can make the files due.
    with_services(
        "pipeline_persist_graph",
        Duration::from_secs(20),
        true,
        |client, store| {
            let got = run_job(
                client,
                "tetrahedron.obj",
                &part_bytes("tetrahedron.obj"),
                &gripper(4),
            );
            let job = got.job;
            poll_until(DEADLINE, "both shard files written", || {
                (0..2).all(|s| !store.is_pending(job, s)).then_some(())
            });
            let published = modified(&store.job_dir(job).join("published"));
            for s in 0..2 {
                let shard = modified(&store.shard_path(job, s, 2));
                assert!(
                    shard >= published,
                    "shard {s} written at {shard:?}, before the graph was published at {published:?}"
                );
            }
        },
    );
}

#[test]
fn without_a_graph_shard_files_are_written_after_persist_after() {
    let wait = Duration::from_millis(300);
    with_services("pipeline_persist_deadline", wait, false, |client, store| {
        let gripper = gripper(4);
        let bytes = part_bytes("tetrahedron.obj");
        let spec = obj_job("tetrahedron.obj", &bytes, &gripper);
        // Each shard publishes after it got the job, so after this point: its file is
        // due `wait` after this at the earliest, however slow the machine.
        let submitted = Instant::now();
        let job = client.submit(&spec, DEADLINE).expect("submit the job");
        let written = poll_until(DEADLINE, "both shard files written", || {
            (0..2).all(|s| !store.is_pending(job, s)).then(Instant::now)
        });
        assert!(
            written - submitted >= wait,
            "shard files written {:?} after the job was submitted, before persist-after ({wait:?})",
            written - submitted
        );
        for s in 0..2 {
            let g = store.read_shard(job, s, 2).expect("readable");
            assert!(
                g.is_some_and(|g| !g.is_empty()),
                "shard {s} stored with its grasps"
            );
        }
    });
}
