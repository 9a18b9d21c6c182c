//! The actuator's emergency stop and resume as commands on `pingrip/execute`, and one
//! client at a time, through the real service binaries (the simulated gripper at a
//! time scale where a plan takes a few seconds):
//! - while a plan runs, a second client's plan is refused, naming the running one;
//! - an emergency stop from that second client halts the step under way (the simulated
//!   gripper's stop flag, within a control period) and ends the plan with an error
//!   naming the step and the stop, and no plan runs until the explicit resume;
//! - after the resume the same plan, sent again (here by the other client), continues
//!   after its last completed step: no completed step runs again;
//! - `pingrip execute` reports each step and ends with the final pose error.
use std::sync::{Arc, Mutex};
use std::time::Duration;

use pingrip_test_fixtures::{gripper, part_bytes};
use pingrip_tests::harness::{DEADLINE, poll_until};
use pingrip_tests::pipeline::{CellSpec, REQUEST, TestCell, reference, run_job, service_bin_dir};

#[test]
fn an_emergency_stop_ends_a_plan_and_only_a_resume_lets_it_continue() {
    let spec = CellSpec {
        grasp_enum: 1,
        path_search: 1,
        // A step takes a few simulated seconds: a tenth of that in real time.
        actuator_time_scale: 0.1,
        ..CellSpec::default()
    };
    let cell = TestCell::start("actuator_estop", &spec);
    let mut operator = cell.client();
    let (name, bytes, g) = ("tetrahedron.obj", part_bytes("tetrahedron.obj"), gripper(4));
    let want = reference(name, &bytes, &g);
    let got = run_job(&mut operator, name, &bytes, &g);
    let (from, goal) = want.endpoints();
    let plan = operator
        .plan(got.job, from, goal, false, REQUEST)
        .expect("a plan");
    let n = plan.len() as u32;
    assert!(n >= 4, "a plan of several steps, not {n}");

    let seen = Arc::new(Mutex::new(Vec::new()));
    let runner = {
        let (config, plan, seen) = (cell.domain.config.clone(), plan.clone(), seen.clone());
        std::thread::spawn(move || {
            let mut client = pingrip_client::Client::connect(&config).expect("connect");
            client
                .execute(got.job, &plan, REQUEST, |s| {
                    seen.lock().unwrap().push(s.step);
                })
                .map_err(|e| e.to_string())
        })
    };
    poll_until(DEADLINE, "the plan's first step done", || {
        (!seen.lock().unwrap().is_empty()).then_some(())
    });

    // One client at a time: a second plan while one runs is refused.
    let other = operator
        .execute(got.job, &plan[..1], Duration::from_secs(10), |_| {})
        .expect_err("a second plan while one runs");
    assert!(
        other.to_string().contains("executing another plan"),
        "{other}"
    );

    operator
        .emergency_stop(Duration::from_secs(10))
        .expect("the emergency stop is taken");
    let first = runner.join().expect("the plan's thread");
    let e = first.expect_err("the emergency stop ends the plan");
    assert!(e.contains("emergency stop"), "{e}");
    let done = seen.lock().unwrap().clone();
    let k = done.len() as u32;
    assert!(k >= 1 && k < n, "stopped after {k} of {n} steps");
    assert_eq!(done, (0..k).collect::<Vec<_>>());
    // The device halted the step under way, in one of its motions.
    assert!(
        e.contains(&format!("plan stopped at step {k}: step {k} (")),
        "{e}"
    );

    // Stopped: nothing runs, also the same plan, until the resume.
    let refused = operator
        .execute(got.job, &plan, Duration::from_secs(10), |_| {})
        .expect_err("no plan during the emergency stop");
    assert!(
        refused.to_string().contains("emergency stop in force"),
        "{refused}"
    );
    // The operator's command lifts it.
    let out = std::process::Command::new(service_bin_dir().join("pingrip"))
        .arg("resume")
        .arg("--deploy")
        .arg(&cell.config)
        .output()
        .expect("run pingrip resume");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("resumed"));
    let mut rest = Vec::new();
    // The same plan from another client: the journal, not the client, knows it.
    let last = operator
        .execute(got.job, &plan, REQUEST, |s| rest.push(s.step))
        .expect("the plan continues after the resume");
    // The actuator reports where the plan stood, then the remaining steps.
    let resumed: Vec<u32> = rest.iter().copied().filter(|&s| s >= k).collect();
    assert_eq!(
        resumed,
        (k..n).collect::<Vec<_>>(),
        "the steps after the stop, once"
    );
    assert!(
        rest.iter().all(|&s| s + 1 >= k),
        "no completed step ran again: {rest:?}"
    );
    assert_eq!(last.step, n - 1);
    let end = plan.last().expect("a step");
    assert!((last.pose.x - end.pose_after.x).abs() < 0.01, "{last:?}");
    assert!((last.pose.y - end.pose_after.y).abs() < 0.01, "{last:?}");

    // The operator's command: a plan of one edge, each step reported on stderr (not a
    // terminal: lines), the final pose error on stdout.
    let next = want.graph.edges.neighbors(from)[0];
    let out = std::process::Command::new(service_bin_dir().join("pingrip"))
        .arg("execute")
        .arg("--deploy")
        .arg(&cell.config)
        .args(["--job", &got.job.to_string()])
        .args(["--from", &from.to_string(), "--to", &next.to_string()])
        .output()
        .expect("run pingrip execute");
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(out.status.success(), "{stdout}\n{stderr}");
    assert!(
        stdout.contains("plan ") && stdout.contains(": 1 steps"),
        "{stdout}"
    );
    assert!(stderr.contains("step 1/1 done: jaw "), "{stderr}");
    let error_mm: f64 = stdout
        .lines()
        .find_map(|l| l.strip_prefix("final pose error: "))
        .and_then(|rest| rest.split(" mm").next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no final pose error in {stdout}"));
    assert!(error_mm < 0.01, "{stdout}");
}
