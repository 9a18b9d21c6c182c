//! A cell that no job can take down (issue 16): a job whose work kills its worker is
//! failed for good after `jobs.max-attempts` deaths and never resumed, not even by a
//! restarted cell; a job over the cell's budget is refused before it starts; a
//! cancelled job frees its worker; a worker over its memory limit fails its job
//! ("memory limit") and nothing else restarts.
//!
//! The deaths come from the test hook (`pingrip_runtime::Hook`): grasp-enum's
//! `enumerate` point, at the start of each attempt, with the action in the trigger
//! file (`abort`, `alloc`) and `.every` to act at every attempt.
use std::time::{Duration, Instant};

use pingrip_client::{ClientError, JobSpec};
use pingrip_store::JobState;
use pingrip_test_fixtures::{gripper, part_bytes};
use pingrip_tests::harness::{DEADLINE, poll_until};
use pingrip_tests::pipeline::{CellSpec, TestCell, obj_job, reference, run_job};
use pingrip_wire::PartFormat;

/// Submits a bundled part and waits for its graph; the error if the job failed.
fn try_job(client: &mut pingrip_client::Client, name: &str, grid: u32) -> Result<u64, ClientError> {
    let (bytes, g) = (part_bytes(name), gripper(grid));
    let spec = obj_job(name, &bytes, &g);
    let job = client.submit(&spec, DEADLINE)?;
    client.wait_graph(job, DEADLINE, |_| {})?;
    Ok(job)
}

/// `pingrip jobs` on the cell's store: the row of `job`.
fn jobs_row(cell: &TestCell, job: u64) -> String {
    let args = pingrip_cli::cli::StoreArgs {
        data_dir: Some(cell.data.clone()),
        deploy: pingrip_cli::cli::DeployArg { deploy: None },
    };
    let mut out = Vec::new();
    pingrip_cli::commands::jobs::list(&args, &mut out).expect("pingrip jobs");
    let text = String::from_utf8(out).expect("utf-8");
    eprintln!("{text}");
    text.lines()
        .find(|l| l.starts_with(&format!("{job} ")))
        .unwrap_or_else(|| panic!("job {job} listed by pingrip jobs:\n{text}"))
        .to_string()
}

fn restarts(cell: &TestCell, service: &str) -> u32 {
    cell.status()
        .iter()
        .filter(|r| r.name == service)
        .map(|r| r.restarts)
        .sum()
}

#[test]
fn a_job_that_kills_its_worker_twice_fails_for_good_and_a_restarted_cell_leaves_it() {
    let mut cell = TestCell::start("faults_jobs_died_twice", &CellSpec::default());
    let mut client = cell.client();
    // Every attempt at a job aborts its grasp-enum instance.
    let trigger = cell.hooks.join("grasp-enum.enumerate.every");
    std::fs::write(&trigger, "abort").expect("arm the hook");
    let err = try_job(&mut client, "tetrahedron.obj", 4).expect_err("the job fails");
    let msg = err.to_string();
    assert!(
        msg.contains("killed or hung grasp-enum/") && msg.contains("2 times"),
        "{msg}"
    );
    std::fs::remove_file(&trigger).expect("disarm the hook");
    let store = cell.store();
    let failed = *store.jobs().first().expect("the job is stored");
    // Both shards' instances died on it; once a shard marked it failed, the other
    // stops too (it is abandoned), so each shard tried at most twice.
    let summary = poll_until(DEADLINE, "the job failed in the store", || {
        store
            .summary(failed)
            .filter(|s| s.state == JobState::Failed)
    });
    assert!(summary.died >= 2, "{summary:?}");
    assert!(
        summary.reason.contains("jobs.max-attempts 2"),
        "{summary:?}"
    );
    let row = jobs_row(&cell, failed);
    assert!(
        row.contains("failed") && row.contains("killed or hung"),
        "{row}"
    );

    // The next job is served, with the result of the in-process planner. Each shard
    // takes its jobs in order, so a shard still to give up the failed job (the other
    // one marked it) has done so by then.
    let (name, bytes, g) = ("poly10.obj", part_bytes("poly10.obj"), gripper(4));
    let want = reference(name, &bytes, &g);
    let got = run_job(&mut client, name, &bytes, &g);
    want.assert_matches(&got);
    let attempts = store.summary(failed).expect("stored").attempts;

    // A restarted cell (same store) does not resume it: it serves the next job, and
    // the failed job's attempts did not change (a resumed job begins an attempt first).
    drop(client);
    cell.restart();
    let grasp_enum_restarts = restarts(&cell, "grasp-enum");
    let mut client = cell.client();
    let got = run_job(&mut client, name, &bytes, &g);
    want.assert_matches(&got);
    let after = store.summary(failed).expect("still stored");
    assert_eq!(after.state, JobState::Failed);
    assert_eq!(after.attempts, attempts, "no new attempt: {after:?}");
    assert_eq!(restarts(&cell, "grasp-enum"), grasp_enum_restarts);
}

#[test]
fn a_job_over_the_budget_is_refused_with_its_estimate_and_the_next_is_served() {
    // The tetrahedron on a 4x4 plate has 6 600 grasps, about 3 300 per shard; the
    // dented octahedron on 3x3 far fewer.
    // Faces raised over the shaft's 3 937, so that its estimate is what refuses it.
    let spec = CellSpec {
        jobs: "max-grasps = 1500\nmax-faces = 10000".into(),
        ..CellSpec::default()
    };
    let cell = TestCell::start("faults_jobs_budget", &spec);
    let mut client = cell.client();
    let t = Instant::now();
    let err = try_job(&mut client, "tetrahedron.obj", 4).expect_err("refused");
    let refused_in = t.elapsed();
    let msg = err.to_string();
    assert!(msg.contains("over the job budget"), "{msg}");
    assert!(msg.contains("grasps, over 1500"), "{msg}");
    assert!(msg.contains("estimate"), "{msg}");
    eprintln!("refusal: {msg}");
    // A part whose mere estimate takes seconds (7 872 triangles, a work unit can take a
    // second): refused too, estimated off the loop, so no instance misses a heartbeat.
    let (bytes, g) = (part_bytes("cad/turned_shaft.stl"), gripper(8));
    let spec = JobSpec {
        name: "turned_shaft.stl",
        bytes: &bytes,
        format: PartFormat::Stl,
        gripper: &g,
    };
    let e = client.submit(&spec, DEADLINE).expect_err("refused");
    eprintln!("refusal: {e}");
    // By its estimate: jobs.max-faces reached the instances (2000 would refuse at once).
    let e = e.to_string();
    assert!(
        e.contains("over the job budget") && e.contains("estimate"),
        "{e}"
    );
    let t = Instant::now();
    let job = try_job(&mut client, "dented_octahedron.obj", 3).expect("the next job is served");
    let served_in = t.elapsed();
    eprintln!("refused in {refused_in:?}, the next job served in {served_in:?}");
    // The refused job is listed failed with its reason; the served one published.
    let store = cell.store();
    let refused: Vec<_> = store
        .summaries()
        .into_iter()
        .filter(|s| s.state == JobState::Failed)
        .collect();
    assert_eq!(refused.len(), 2, "the refused jobs are listed: {refused:?}");
    assert!(
        refused
            .iter()
            .all(|r| r.reason.contains("over the job budget") && r.part_bytes > 0),
        "{refused:?}"
    );
    let mut names: Vec<&str> = refused.iter().map(|r| r.name.as_str()).collect();
    names.sort_unstable();
    assert_eq!(names, ["tetrahedron.obj", "turned_shaft.stl"]);
    poll_until(DEADLINE, "the served job published in the store", || {
        store
            .summary(job)
            .is_some_and(|s| s.state == JobState::Published)
            .then_some(())
    });
    assert_eq!(restarts(&cell, "grasp-enum"), 0);
}

#[test]
fn a_cancelled_job_ends_cancelled_and_its_worker_serves_the_next_job() {
    let cell = TestCell::start("faults_jobs_cancel", &CellSpec::default());
    let mut client = cell.client();
    // A long job: the hex nut on the full 8x8 plate (about 6 s in all).
    let (bytes, g) = (part_bytes("cad/hex_nut.stl"), gripper(8));
    let spec = JobSpec {
        name: "hex_nut.stl",
        bytes: &bytes,
        format: PartFormat::Stl,
        gripper: &g,
    };
    let job = client.submit(&spec, DEADLINE).expect("accepted");
    let store = cell.store();
    poll_until(DEADLINE, "an attempt at the long job runs", || {
        (0..2)
            .any(|i| store.attempts(job, i).is_ok_and(|a| a.running))
            .then_some(())
    });
    let running = client
        .cancel(job, Duration::from_secs(10))
        .expect("cancelled");
    assert!(running >= 1, "it was running on a shard");
    let err = client
        .wait_graph(job, DEADLINE, |_| {})
        .expect_err("no graph for a cancelled job");
    assert!(err.to_string().contains("cancel"), "{err}");
    let s = store.summary(job).expect("stored");
    assert_eq!(s.state, JobState::Cancelled, "{s:?}");
    for i in 0..2 {
        assert!(!store.attempts(job, i).expect("attempts").running);
    }
    // The workers are free: the next job is served and is the planner's.
    let (name, bytes, g) = ("tetrahedron.obj", part_bytes("tetrahedron.obj"), gripper(4));
    let want = reference(name, &bytes, &g);
    let got = run_job(&mut client, name, &bytes, &g);
    want.assert_matches(&got);
    // Cancelling again names why not.
    let e = client
        .cancel(got.job, Duration::from_secs(10))
        .expect_err("a published job is not cancelled");
    assert!(e.to_string().contains("finished"), "{e}");
    for r in cell.status() {
        assert_eq!(r.restarts, 0, "nothing was killed: {r:?}");
    }
}

#[test]
fn a_worker_over_its_memory_limit_fails_its_job_and_nothing_else_restarts() {
    let spec = CellSpec {
        grasp_enum_keys: "memory-max-mib = 1024".into(),
        ..CellSpec::default()
    };
    let cell = TestCell::start("faults_jobs_memory", &spec);
    poll_until(DEADLINE, "memory and limit in the status", || {
        cell.status()
            .iter()
            .filter(|r| r.name == "grasp-enum")
            .all(|r| r.memory_limit_kib == 1024 << 10 && r.rss_kib > 0)
            .then_some(())
    });
    let mut client = cell.client();
    // The next attempt on one instance reserves memory until an allocation fails.
    std::fs::write(cell.hooks.join("grasp-enum.enumerate"), "alloc").expect("arm");
    let err = try_job(&mut client, "tetrahedron.obj", 4).expect_err("the job fails");
    assert!(err.to_string().contains("memory limit"), "{err}");
    let rows = cell.status();
    let died = rows
        .iter()
        .find(|r| r.name == "grasp-enum" && r.restarts == 1)
        .unwrap_or_else(|| panic!("one grasp-enum restarted: {rows:?}"));
    assert_eq!(died.last_exit_value, libc::SIGABRT, "{died:?}");
    assert_eq!(
        died.last_exit_job,
        cell.store().jobs()[0],
        "the status names the job"
    );
    for r in &rows {
        if r.name != "grasp-enum" {
            assert_eq!(r.restarts, 0, "only the worker over its limit: {r:?}");
        }
    }
    // And the cell goes on serving.
    let (name, bytes, g) = ("poly10.obj", part_bytes("poly10.obj"), gripper(4));
    let want = reference(name, &bytes, &g);
    let got = run_job(&mut client, name, &bytes, &g);
    want.assert_matches(&got);
}

#[test]
fn a_worker_killed_as_hung_names_the_job_it_was_on() {
    let cell = TestCell::start("faults_jobs_hung_job", &CellSpec::default());
    let mut client = cell.client();
    // The next attempt on one instance stalls: no work, no heartbeat.
    std::fs::write(cell.hooks.join("grasp-enum.enumerate"), "stall").expect("arm the hook");
    let (name, bytes, g) = ("tetrahedron.obj", part_bytes("tetrahedron.obj"), gripper(4));
    let want = reference(name, &bytes, &g);
    let spec = obj_job(name, &bytes, &g);
    let job = client.submit(&spec, DEADLINE).expect("accepted");
    let (instance, _) = TestCell::wait_stalled(&cell.hooks, "grasp-enum");
    // While it hangs, the status shows the job it is on.
    let row = cell
        .status()
        .into_iter()
        .find(|r| r.name == "grasp-enum" && r.instance == instance)
        .expect("the stalled instance's row");
    assert_eq!(row.job, job, "{row:?}");
    // The supervisor kills it as hung; the restarted instance finishes the job (one
    // death is below max-attempts).
    let got = client
        .wait_graph(job, DEADLINE, |_| {})
        .expect("the job completes after the restart");
    want.assert_matches(&got);
    let row = poll_until(DEADLINE, "the hung instance restarted", || {
        cell.status()
            .into_iter()
            .find(|r| r.name == "grasp-enum" && r.instance == instance && r.restarts == 1)
    });
    assert_eq!(row.last_exit, pingrip_wire::ExitKind::Hung, "{row:?}");
    assert_eq!(row.last_exit_job, job, "the kill names the job: {row:?}");
    let mut table = Vec::new();
    pingrip_runtime::write_status_table(&mut table, &cell.status()).expect("table");
    let table = String::from_utf8(table).expect("utf-8");
    assert!(table.contains(&format!("Hung 9 (on job {job})")), "{table}");
}

#[test]
fn plan_queries_answer_during_a_heavy_job() {
    let spec = CellSpec {
        path_search: 1,
        batch_size: pingrip_grasp_enum::BATCH_SIZE,
        grasp_enum_keys: "nice = 5".into(),
        ..CellSpec::default()
    };
    let cell = TestCell::start("faults_jobs_heavy_plan", &spec);
    // Neither client takes the grasp batches (a client that does not drain them would
    // hold back the shards' publishing).
    let mut client = cell.client_without_grasps();
    let (name, bytes, g) = ("tetrahedron.obj", part_bytes("tetrahedron.obj"), gripper(4));
    let want = reference(name, &bytes, &g);
    let spec_small = obj_job(name, &bytes, &g);
    let small = client.submit(&spec_small, DEADLINE).expect("accepted");
    client
        .wait_graph(small, DEADLINE, |_| {})
        .expect("the small job's graph");
    let (from, goal) = want.endpoints();
    let plan = want.plan(from, goal, false);
    // The heavy job (the filleted block on the full plate, seconds of enumeration at
    // background priority) from a second client in another thread; `busy` while it is
    // accepted and unfinished.
    let busy = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let (cfg, flag) = (cell.domain.config.clone(), busy.clone());
    let heavy = std::thread::spawn(move || {
        let opts = pingrip_client::ConnectOptions { grasps: false };
        let mut c = pingrip_client::Client::connect_with(&cfg, opts).expect("second client");
        let (bytes, g) = (part_bytes("cad/filleted_block.stl"), gripper(8));
        let spec = JobSpec {
            name: "filleted_block.stl",
            bytes: &bytes,
            format: PartFormat::Stl,
            gripper: &g,
        };
        let job = c.submit(&spec, DEADLINE).expect("the heavy job accepted");
        flag.store(true, std::sync::atomic::Ordering::SeqCst);
        let r = c.wait_graph(job, 4 * DEADLINE, |_| {});
        flag.store(false, std::sync::atomic::Ordering::SeqCst);
        r.map(|r| r.nodes.len())
    });
    let mut answered = 0;
    while !heavy.is_finished() {
        if !busy.load(std::sync::atomic::Ordering::SeqCst) {
            std::thread::sleep(Duration::from_millis(5));
            continue;
        }
        let steps = client
            .plan(small, from, goal, false, Duration::from_secs(5))
            .expect("a plan query answers during the heavy job");
        assert_eq!(steps, plan);
        answered += 1;
    }
    let nodes = heavy
        .join()
        .expect("heavy thread")
        .expect("the heavy job's graph");
    eprintln!("{answered} plan queries answered during the heavy job ({nodes} nodes)");
    assert!(answered > 0, "queries were made while the heavy job ran");
    for r in cell.status() {
        assert_eq!(r.restarts, 0, "every service kept its heartbeat: {r:?}");
    }
}
