//! SIGKILL of each service kind in the middle of a job, and a hung child: the
//! supervisor restarts it, the job completes with the identical result (nothing lost,
//! nothing duplicated), and the restart shows in the status table.
//!
//! The services stall at a named point through their documented **test hook**
//! (`pingrip_runtime::Hook`: a trigger file in `--test-hook-dir`); the test then
//! SIGKILLs the stalled process, or leaves it to the supervisor's heartbeat deadline.
use std::path::PathBuf;

use pingrip_test_fixtures::{gripper, part_bytes};
use pingrip_tests::pipeline::{CellSpec, REQUEST, TestCell, reference, run_job, sigkill};
use pingrip_wire::ExitKind;

use crate::restarts::{count_executed_steps, others_untouched, restarted};

/// Kills the instance of `service` that stalls at the hook, from another thread.
fn kill_when_stalled(hooks: PathBuf, service: &'static str) -> std::thread::JoinHandle<(u32, u32)> {
    std::thread::spawn(move || {
        let (instance, pid) = TestCell::wait_stalled(&hooks, service);
        sigkill(pid);
        (instance, pid)
    })
}

#[test]
fn grasp_enum_killed_mid_job() {
    let cell = TestCell::start("faults_kill_grasp_enum", &CellSpec::default());
    let mut client = cell.client();
    let (name, bytes, g) = ("tetrahedron.obj", part_bytes("tetrahedron.obj"), gripper(4));
    let want = reference(name, &bytes, &g);
    cell.arm("grasp-enum", "batch");
    let killer = kill_when_stalled(cell.hooks.clone(), "grasp-enum");
    let got = run_job(&mut client, name, &bytes, &g);
    let (instance, _) = killer.join().expect("killer thread");
    want.assert_matches(&got);
    let row = restarted(&cell, "grasp-enum", instance);
    assert_eq!(
        (row.last_exit, row.last_exit_value),
        (ExitKind::Signal, libc::SIGKILL)
    );
    others_untouched(&cell, "grasp-enum", instance);
}

#[test]
fn grasp_enum_down_while_the_job_is_submitted() {
    let cell = TestCell::start("faults_kill_grasp_enum_down", &CellSpec::default());
    let mut client = cell.client();
    let (name, bytes, g) = ("poly10.obj", part_bytes("poly10.obj"), gripper(4));
    let want = reference(name, &bytes, &g);
    let pid = cell
        .status()
        .into_iter()
        .find(|r| r.name == "grasp-enum" && r.instance == 1)
        .map(|r| r.pid)
        .expect("grasp-enum/1 runs");
    sigkill(pid);
    // Submitted while the shard is dead or restarting: the client repeats the job until
    // every shard accepted it.
    let got = run_job(&mut client, name, &bytes, &g);
    want.assert_matches(&got);
    let row = restarted(&cell, "grasp-enum", 1);
    assert_eq!(row.last_exit, ExitKind::Signal);
    others_untouched(&cell, "grasp-enum", 1);
}

#[test]
fn graph_build_killed_mid_job() {
    let cell = TestCell::start("faults_kill_graph_build", &CellSpec::default());
    let mut client = cell.client();
    let (name, bytes, g) = ("poly10.obj", part_bytes("poly10.obj"), gripper(4));
    let want = reference(name, &bytes, &g);
    cell.arm("graph-build", "build");
    let killer = kill_when_stalled(cell.hooks.clone(), "graph-build");
    let got = run_job(&mut client, name, &bytes, &g);
    killer.join().expect("killer thread");
    want.assert_matches(&got);
    let row = restarted(&cell, "graph-build", 0);
    assert_eq!(row.last_exit, ExitKind::Signal);
    others_untouched(&cell, "graph-build", 0);
}

#[test]
fn path_search_killed_mid_request() {
    let spec = CellSpec {
        path_search: 1,
        ..CellSpec::default()
    };
    let cell = TestCell::start("faults_kill_path_search", &spec);
    let mut client = cell.client();
    let (name, bytes, g) = ("tetrahedron.obj", part_bytes("tetrahedron.obj"), gripper(4));
    let want = reference(name, &bytes, &g);
    let got = run_job(&mut client, name, &bytes, &g);
    let (from, goal) = want.endpoints();
    cell.arm("path-search", "request");
    let killer = kill_when_stalled(cell.hooks.clone(), "path-search");
    let steps = client
        .plan(got.job, from, goal, false, REQUEST)
        .expect("the plan after the restart");
    killer.join().expect("killer thread");
    assert_eq!(steps, want.plan(from, goal, false));
    let row = restarted(&cell, "path-search", 0);
    assert_eq!(row.last_exit, ExitKind::Signal);
    others_untouched(&cell, "path-search", 0);
}

#[test]
fn actuator_killed_mid_plan() {
    let cell = TestCell::start("faults_kill_actuator", &CellSpec::default());
    let mut client = cell.client();
    let (name, bytes, g) = ("tetrahedron.obj", part_bytes("tetrahedron.obj"), gripper(4));
    let want = reference(name, &bytes, &g);
    let got = run_job(&mut client, name, &bytes, &g);
    let (from, goal) = want.endpoints();
    let steps = client
        .plan(got.job, from, goal, false, REQUEST)
        .expect("a plan");
    assert!(
        steps.len() >= 2,
        "a plan with several steps ({} from node {from} to node {goal})",
        steps.len()
    );
    let watcher = count_executed_steps(cell.domain.config.clone(), got.job, steps.len());
    cell.arm("actuator", "step");
    let killer = kill_when_stalled(cell.hooks.clone(), "actuator");
    let mut seen = Vec::new();
    let last = client
        .execute(got.job, &steps, REQUEST, |s| seen.push(s.step))
        .expect("the plan completes after the restart");
    killer.join().expect("killer thread");
    let n = steps.len() as u32;
    assert_eq!(
        seen,
        (0..n).collect::<Vec<_>>(),
        "every step reported once, in order"
    );
    assert_eq!(last.step, n - 1);
    assert_eq!(last.jaw_opening, steps[n as usize - 1].close_to);
    // Every step was executed exactly once: the restarted actuator resumed after the
    // step it had done instead of starting over (one gripper-state update per step).
    let executed = watcher.join().expect("watcher thread");
    assert_eq!(
        executed,
        (0..n).collect::<Vec<_>>(),
        "steps executed on the gripper"
    );
    let journal =
        std::fs::read_to_string(cell.data.join("actuator/progress-0.json")).expect("journal");
    assert!(journal.contains(&format!("\"done\":{n},")), "{journal}");
    let row = restarted(&cell, "actuator", 0);
    assert_eq!(row.last_exit, ExitKind::Signal);
    others_untouched(&cell, "actuator", 0);
}

#[test]
fn hung_graph_build_is_killed_and_restarted() {
    let cell = TestCell::start("faults_hang_graph_build", &CellSpec::default());
    let mut client = cell.client();
    let (name, bytes, g) = ("tetrahedron.obj", part_bytes("tetrahedron.obj"), gripper(4));
    let want = reference(name, &bytes, &g);
    cell.arm("graph-build", "build");
    let got = run_job(&mut client, name, &bytes, &g);
    want.assert_matches(&got);
    let row = restarted(&cell, "graph-build", 0);
    assert_eq!(row.last_exit, ExitKind::Hung, "{row:?}");
    others_untouched(&cell, "graph-build", 0);
}
