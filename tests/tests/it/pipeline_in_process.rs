//! The four services driven in-process through their library `run(service, config)` (one thread
//! each, no supervisor): the job still gives the in-process planner's result, and every
//! service stops on `Shutdown::request`.
use std::time::Duration;

use pingrip_actuator::ActuatorConfig;
use pingrip_client::Client;
use pingrip_graph_build::GraphBuildConfig;
use pingrip_path_search::PathSearchConfig;
use pingrip_runtime::CommonArgs;
use pingrip_runtime::Shutdown;
use pingrip_store::JobStore;
use pingrip_test_fixtures::{gripper, part_bytes};
use pingrip_tests::harness::{DEADLINE, TestDomain, poll_until};
use pingrip_tests::pipeline::{
    REQUEST, in_process_service, reference, run_job, spawn_grasp_enums, stop_all,
};

#[test]
fn services_run_in_process_threads() {
    let domain = TestDomain::new("pipeline_in_process");
    let data = domain.dir.join("data");
    let shutdown = Shutdown::new();
    let service =
        |name: &str, instance: u32, count: u32| in_process_service(&domain, name, instance, count);
    let mut threads = spawn_grasp_enums(&domain, &data, &shutdown, |cfg| cfg.batch_size = 64);
    // One finished job kept: the second job's graph removes the first job.
    let gb_service = service("graph-build", 0, 1);
    let mut gb = GraphBuildConfig::with_data_dir(&data);
    gb.keep_jobs = 1;
    let s = shutdown.clone();
    threads.push(std::thread::spawn(move || {
        pingrip_graph_build::run(&gb_service, gb, &s)
    }));
    let mut ps_service = service("path-search", 0, 1);
    ps_service.spin_budget = Duration::from_micros(200);
    let ps = PathSearchConfig {
        common: CommonArgs::new(&data),
        max_graphs: 4,
        // Replies of at most 4 steps: the plans below stream in several slices.
        steps_per_reply: 4,
    };
    let s = shutdown.clone();
    threads.push(std::thread::spawn(move || {
        pingrip_path_search::run(&ps_service, ps, &s)
    }));
    let act_service = service("actuator", 0, 1);
    let act = ActuatorConfig {
        common: CommonArgs::new(&data),
        cell: Some(pingrip_deployment::CellFile::of(gripper(4))),
        device: pingrip_actuator::DeviceSpec::Simulated,
        time_scale: 0.001,
    };
    let s = shutdown.clone();
    threads.push(std::thread::spawn(move || {
        pingrip_actuator::run(&act_service, act, &s)
    }));

    {
        let mut client = Client::connect(&domain.config).expect("connect");
        let (name, bytes, g) = ("tetrahedron.obj", part_bytes("tetrahedron.obj"), gripper(4));
        let want = reference(name, &bytes, &g);
        let got = run_job(&mut client, name, &bytes, &g);
        want.assert_matches(&got);
        let (from, to) = want.endpoints();
        let steps = client
            .plan(got.job, from, to, false, REQUEST)
            .expect("a plan");
        assert!(steps.len() > 4, "a plan of several reply slices");
        assert_eq!(steps, want.plan(from, to, false));
        let last = client
            .execute(got.job, &steps, REQUEST, |_| {})
            .expect("execute");
        assert_eq!(last.step as usize, steps.len() - 1);

        let store = JobStore::open(&data).expect("the job store");
        let second = run_job(&mut client, name, &bytes, &g);
        assert_ne!(second.job, got.job);
        poll_until(DEADLINE, "the first job pruned from the store", || {
            (store.jobs() == [second.job]).then_some(())
        });
        let steps = client
            .plan(second.job, from, to, false, REQUEST)
            .expect("a plan of the job kept");
        assert_eq!(steps, want.plan(from, to, false));
    }

    stop_all(&shutdown, threads);
}
