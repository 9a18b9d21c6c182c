//! The actuator over Modbus TCP: a cell whose actuator drives
//! `pingrip-gripper-emulator` (a separate process on a loopback port, the simulated
//! gripper behind the register map) instead of its in-process simulator. Three
//! emulators in turn on the same port, each with the bundled tetrahedron loose on the
//! plate at the plan's first grasp:
//! - a plan executes, the actuator first acquiring the grasp, and the part ends within
//!   tolerance of the goal (the pose the emulator's simulator reports);
//! - the emulator drops the connection once in the middle of the plan: the client
//!   reconnects and the plan completes, every step reported once, in order;
//! - the emulator raises a drive fault on a motion: the plan ends with an error that
//!   names the fault and the step;
//! - an emergency stop command halts the controller through its stop line; after the
//!   resume the plan, sent again, continues without repeating a completed step.
use std::io::{BufRead, BufReader};
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};

use pingrip_actuator::device::{HeldGraph, JobGraph, resolve_nodes};
use pingrip_client::Client;
use pingrip_gripper::sim::Scene;
use pingrip_gripper::verify::{DEFAULT_TOLERANCE_MM, on_branch};
use pingrip_gripper::{DeviceState, GripperDevice};
use pingrip_gripper_modbus::{LinkSettings, ModbusGripper};
use pingrip_planner::{NodeTable, PlanStep as Step};
use pingrip_test_fixtures::{bundled, gripper, part_bytes, part_path};
use pingrip_tests::harness::{DEADLINE, poll_until};
use pingrip_tests::pipeline::{
    CellSpec, REQUEST, TestCell, reference, run_job, service_bin_dir, sigkill,
};
use pingrip_wire::ExitKind;
use pingrip_wire::PlanStep;
use pingrip_wire_convert::steps::from_wire;

use crate::restarts::{count_executed_steps, others_untouched, restarted};

/// A `pingrip-gripper-emulator` process in its own process group, its stderr lines
/// collected; dropping it kills the group.
struct EmulatorProcess {
    child: Child,
    lines: Arc<Mutex<Vec<String>>>,
}

impl EmulatorProcess {
    /// Starts the emulator on `port` with the part on `bottom` at `pose`, motions at
    /// `time_scale` real seconds per second, and waits until it serves.
    fn start(
        cell: &Path,
        port: u16,
        (bottom, pose): (usize, [f64; 3]),
        time_scale: f64,
        extra: &[&str],
    ) -> Self {
        let mut child = Command::new(service_bin_dir().join("pingrip-gripper-emulator"))
            .arg(part_path("tetrahedron.obj"))
            .args(["--bottom", &bottom.to_string()])
            .arg(format!("--pose={},{},{}", pose[0], pose[1], pose[2]))
            .arg("--cell")
            .arg(cell)
            .args(["--listen", &format!("127.0.0.1:{port}")])
            .args(["--time-scale", &time_scale.to_string()])
            .args(extra)
            .env("RUST_LOG", "debug")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .process_group(0)
            .spawn()
            .expect("spawn pingrip-gripper-emulator");
        let lines = Arc::new(Mutex::new(Vec::new()));
        let stderr = child.stderr.take().expect("the emulator's stderr");
        let sink = Arc::clone(&lines);
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                eprintln!("  emulator: {line}");
                if let Ok(mut l) = sink.lock() {
                    l.push(line);
                }
            }
        });
        let me = EmulatorProcess { child, lines };
        poll_until(DEADLINE, "the emulator serving", || {
            me.saw("serving on").then_some(())
        });
        me
    }

    /// Whether a stderr line so far contains `text`.
    fn saw(&self, text: &str) -> bool {
        self.lines
            .lock()
            .map(|l| l.iter().any(|s| s.contains(text)))
            .unwrap_or(false)
    }
}

impl Drop for EmulatorProcess {
    fn drop(&mut self) {
        pingrip_runtime::signal_group(self.child.id(), libc::SIGKILL);
        let _ = self.child.wait();
    }
}

/// A free loopback port (bound and released; the emulators bind it again).
fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free loopback port")
}

/// The wire steps as the actuator takes them: with their nodes.
fn planned(job: &JobGraph, steps: &[PlanStep]) -> Vec<Step> {
    let mut planned: Vec<_> = steps
        .iter()
        .map(|s| from_wire(s).expect("a valid wire step"))
        .collect();
    resolve_nodes(job, &mut planned).expect("the plan's nodes");
    planned
}

/// The pins a device state shows standing, as (q, r, height level), in plate order.
fn standing(state: &DeviceState, height_step: f64) -> Vec<(i32, i32, i32)> {
    let k = state.grid as usize;
    state
        .pins_mm
        .iter()
        .enumerate()
        .filter(|&(_, &mm)| mm > 0.0)
        .map(|(i, &mm)| {
            (
                (i % k) as i32,
                (i / k) as i32,
                (mm / height_step).round() as i32,
            )
        })
        .collect()
}

/// The pins a step sets, as [`standing`] shows them once set.
fn set_by(step: &Step) -> Vec<(i32, i32, i32)> {
    let mut pins: Vec<_> = step
        .set
        .iter()
        .filter(|p| p.h > 0)
        .map(|p| (p.q, p.r, p.h))
        .collect();
    pins.sort_by_key(|&(q, r, _)| (r, q));
    pins
}

/// Where the part must lie for `steps`: the bottom and pose of the node the actuator
/// starts the plan at (it resolves the wire steps' nodes itself).
fn start_of(job: &JobGraph, steps: &[PlanStep]) -> (usize, [f64; 3]) {
    let planned = planned(job, steps);
    let node = job.graph.table.node_grasp(planned[0].from);
    let [x, y, th] = node.node_pose();
    let pitch = job.gripper.pitch;
    (node.bottom as usize, [x * pitch, y * pitch, th])
}

/// A cell whose actuator drives the controller at `127.0.0.1:port`, with a job of the
/// tetrahedron done and a plan of it (several steps).
struct ModbusCell {
    port: u16,
    cell: TestCell,
    client: Client,
    job: u64,
    plan: Vec<PlanStep>,
    graph: JobGraph,
}

impl ModbusCell {
    fn start(tag: &str) -> Self {
        let port = free_port();
        let spec = CellSpec {
            grasp_enum: 1,
            path_search: 1,
            actuator_args: format!("\"--device\", \"modbus://127.0.0.1:{port}\""),
            ..CellSpec::default()
        };
        let cell = TestCell::start(tag, &spec);
        let mut client = cell.client();
        let (name, bytes, g) = ("tetrahedron.obj", part_bytes("tetrahedron.obj"), gripper(4));
        let want = reference(name, &bytes, &g);
        let got = run_job(&mut client, name, &bytes, &g);
        let (from, goal) = want.endpoints();
        let plan = client
            .plan(got.job, from, goal, false, REQUEST)
            .expect("a plan");
        let n = plan.len();
        assert!(n >= 3, "a plan of several steps, not {n}");
        let graph = JobGraph {
            part: bundled(name),
            gripper: g,
            graph: std::rc::Rc::new(HeldGraph::of(want.graph)),
        };
        ModbusCell {
            port,
            cell,
            client,
            job: got.job,
            plan,
            graph,
        }
    }
}

/// The controller at `127.0.0.1:port`, over a connection of the test's own.
fn device_at(port: u16) -> ModbusGripper {
    let addr = format!("127.0.0.1:{port}").parse().expect("an address");
    ModbusGripper::connect(addr, LinkSettings::default()).expect("connect to the emulator")
}

#[test]
fn the_actuator_drives_a_plan_through_the_modbus_emulator() {
    let ModbusCell {
        port,
        cell,
        mut client,
        job: job_id,
        plan,
        graph: job,
    } = ModbusCell::start("actuator_modbus");
    let n = plan.len();
    let gripper_file = cell.gripper_file();

    // 1. The whole plan: the part ends at the goal, as the emulator's simulator says.
    let (bottom, pose) = start_of(&job, &plan);
    let scene = Scene::on_bottom(&job.part, bottom).expect("the start bottom");
    {
        let _emu = EmulatorProcess::start(&gripper_file, port, (bottom, pose), 0.01, &[]);
        let mut seen = Vec::new();
        let last = client
            .execute(job_id, &plan, REQUEST, |s| seen.push(s.step))
            .expect("the plan executes over Modbus");
        assert_eq!(seen, (0..n as u32).collect::<Vec<_>>(), "every step once");
        let end = plan.last().expect("a step");
        assert!((last.jaw_opening - end.close_to).abs() < 1e-3, "{last:?}");
        // The pose reported is the device's: read it from the emulator independently.
        let mut dev = device_at(port);
        let [x, y, th] = dev
            .part_pose()
            .expect("read the pose")
            .expect("the emulator reports the pose");
        let th = on_branch([x, y, th], last.pose.theta)[2];
        let p = last.pose;
        assert!(
            (p.x - x).abs() < 1e-4 && (p.y - y).abs() < 1e-4 && (p.theta - th).abs() < 1e-6,
            "reported {p:?}, the device has {:?}",
            [x, y, th]
        );
        let q = end.pose_after;
        let err = scene.pose_distance([x, y, th], [q.x, q.y, q.theta]);
        assert!(
            err < DEFAULT_TOLERANCE_MM,
            "the part ends {err} mm from the goal: {p:?}, planned {q:?}"
        );
    }

    // 2. A connection dropped once in the middle: the client reconnects, the plan
    //    completes without a step repeated or lost. (A plan of its own: the journal
    //    counts the first one as done.)
    let shorter = &plan[..n - 1];
    {
        let emu = EmulatorProcess::start(
            &gripper_file,
            port,
            (bottom, pose),
            0.01,
            &["--drop-connection-after", "60"],
        );
        let mut seen = Vec::new();
        let last = client
            .execute(job_id, shorter, REQUEST, |s| seen.push(s.step))
            .expect("the plan completes over a dropped connection");
        assert!(
            emu.saw("dropped the connection"),
            "the emulator dropped the link during the plan"
        );
        assert_eq!(
            seen,
            (0..n as u32 - 1).collect::<Vec<_>>(),
            "every step once"
        );
        let end = shorter.last().expect("a step");
        let (p, q) = (last.pose, end.pose_after);
        let err = scene.pose_distance([p.x, p.y, p.theta], [q.x, q.y, q.theta]);
        assert!(err < DEFAULT_TOLERANCE_MM, "ends {err} mm from its goal");
    }

    // 3. A drive fault raised by the device on the ninth motion: acquiring the grasp
    //    takes three (open, set, close), each step four (open, retract, set, close),
    //    so the second step's retract. The plan stops with an error naming the fault.
    let shortest = &plan[..n - 2];
    {
        let _emu = EmulatorProcess::start(
            &gripper_file,
            port,
            (bottom, pose),
            0.01,
            &["--inject-fault", "drive@9"],
        );
        let mut seen = Vec::new();
        let e = client
            .execute(job_id, shortest, REQUEST, |s| seen.push(s.step))
            .expect_err("a drive fault stops the plan");
        let msg = e.to_string();
        assert!(msg.contains("drive fault"), "{msg}");
        assert!(
            msg.contains("plan stopped at step 1: step 1 (retract)"),
            "{msg}"
        );
        assert_eq!(seen, [0], "the step before the fault completed");
    }
    // 4. The emergency stop as a command: the actuator writes the controller's stop
    //    line, the motion under way halts, the plan ends naming the stop and the
    //    device holds the stop until the resume; then the plan, sent again, continues
    //    after its last completed step (the device reset, the grasp acquired again).
    let quarter = &plan[..n - 3];
    {
        let _emu = EmulatorProcess::start(&gripper_file, port, (bottom, pose), 0.2, &[]);
        let seen = Arc::new(Mutex::new(Vec::new()));
        let runner = {
            let (config, steps, seen) = (
                cell.domain.config.clone(),
                quarter.to_vec(),
                Arc::clone(&seen),
            );
            std::thread::spawn(move || {
                let mut c = pingrip_client::Client::connect(&config).expect("connect");
                c.execute(job_id, &steps, REQUEST, |s| {
                    seen.lock().unwrap().push(s.step)
                })
                .map_err(|e| e.to_string())
            })
        };
        poll_until(DEADLINE, "the first step done", || {
            (!seen.lock().unwrap().is_empty()).then_some(())
        });
        client
            .emergency_stop(REQUEST)
            .expect("the emergency stop is taken");
        let e = runner
            .join()
            .expect("the plan's thread")
            .expect_err("the emergency stop ends the plan");
        assert!(e.contains("emergency stop"), "{e}");
        let k = seen.lock().unwrap().len() as u32;
        assert!(k < quarter.len() as u32, "stopped after {k} steps");
        let mut dev = device_at(port);
        let state = dev.state().expect("the device's state");
        assert_eq!(state.fault, Some(pingrip_gripper::Fault::EmergencyStop));
        assert!(!state.moving, "halted");
        client.resume(REQUEST).expect("the resume is taken");
        let mut rest = Vec::new();
        let last = client
            .execute(job_id, quarter, REQUEST, |s| rest.push(s.step))
            .expect("the plan continues after the resume");
        assert!(
            rest.iter().all(|&s| s + 1 >= k),
            "a step ran again: {rest:?}"
        );
        assert_eq!(last.step as usize, quarter.len() - 1);
        assert_eq!(dev.state().expect("the device's state").fault, None);
    }

    let rows = cell.status();
    assert!(
        rows.iter().all(|r| r.restarts == 0),
        "no child restarted: {rows:?}"
    );
}

/// The actuator SIGKILLed while the controller runs a step: the emulator finishes the
/// motion under way on its own, the supervisor restarts the actuator, the client sends
/// the plan again, and the new actuator connects to the same controller, takes the
/// journal and completes the plan. The kill lands in step 1's close (its last motion,
/// after step 0 was journaled): on the device that step then ends, but the journal
/// does not know it. No step may be run twice on the device, nor lost, nor reported
/// twice, and the part ends at the plan's goal.
#[test]
fn the_actuator_killed_in_the_middle_of_a_step_resumes_on_the_controller() {
    let ModbusCell {
        port,
        cell,
        client: _,
        job,
        plan,
        graph,
    } = ModbusCell::start("actuator_modbus_kill");
    // Three steps: enough for a step before the kill, the one killed and one after.
    let plan = plan[..3].to_vec();
    let n = plan.len();
    let steps = planned(&graph, &plan);
    let height_step = graph.gripper.height_step;
    let grasps: Vec<_> = steps.iter().map(set_by).collect();
    assert_ne!(grasps[0], grasps[1], "steps 0 and 1 set different pins");
    let (bottom, pose) = start_of(&graph, &plan);
    let scene = Scene::on_bottom(&graph.part, bottom).expect("the start bottom");
    // A fifth of real time: a close lasts some 10 ms, long enough to kill the actuator
    // in it, and the plan some seconds.
    let _emu = EmulatorProcess::start(&cell.gripper_file(), port, (bottom, pose), 0.2, &[]);
    let actuator = cell
        .status()
        .into_iter()
        .find(|r| r.name == "actuator" && r.instance == 0)
        .expect("actuator/0 runs");
    let watcher = count_executed_steps(cell.domain.config.clone(), job, n);
    let seen = Arc::new(Mutex::new(Vec::new()));
    let runner = {
        let (config, wire, seen) = (cell.domain.config.clone(), plan.clone(), Arc::clone(&seen));
        std::thread::spawn(move || {
            let mut c = Client::connect(&config).expect("connect");
            c.execute(job, &wire, REQUEST, |s| seen.lock().unwrap().push(s.step))
                .map_err(|e| e.to_string())
        })
    };

    // Watch the controller over a connection of its own: its registers show the pins
    // of a motion once it ended, and `moving` while the next one runs. A state is two
    // reads, the status first: a read that shows step 1's pins after one that already
    // did, and moving, sees a motion that started after step 1's pins were set, its
    // close.
    let mut dev = device_at(port);
    let start = std::time::Instant::now();
    let mut set_seen = false;
    loop {
        assert!(start.elapsed() < DEADLINE, "step 1's close never seen");
        assert!(!runner.is_finished(), "the plan ended before the kill");
        let s = dev.state().expect("the device's state");
        let pins_of_1 = !seen.lock().unwrap().is_empty() && standing(&s, height_step) == grasps[1];
        if set_seen && pins_of_1 && s.moving {
            break;
        }
        set_seen = pins_of_1;
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    sigkill(actuator.pid);
    let journal_path = cell.data.join("actuator/progress-0.json");
    let journal = std::fs::read_to_string(&journal_path).expect("the journal");
    assert!(
        journal.contains("\"done\":1,"),
        "killed after step 0 was journaled and before step 1 was: {journal}"
    );

    // Every grasp the device takes from now on, in order (a grasp stands for a
    // motion's time at least, the poll sees each).
    let mut after = vec![grasps[1].clone()];
    while !runner.is_finished() {
        if let Ok(s) = dev.state() {
            let pins = standing(&s, height_step);
            if !pins.is_empty() && after.last() != Some(&pins) {
                after.push(pins);
            }
        }
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    let last = runner
        .join()
        .expect("the plan's thread")
        .expect("the plan completes after the restart");
    let mut want = grasps[1..].to_vec();
    want.dedup();
    assert_eq!(
        after, want,
        "after the kill the device took the grasps of steps 1.. once each, in order \
         (step 1's was taken before the kill)"
    );
    let all: Vec<u32> = (0..n as u32).collect();
    assert_eq!(
        *seen.lock().unwrap(),
        all,
        "every step reported once, in order"
    );
    assert_eq!(last.step as usize, n - 1);
    assert_eq!(
        watcher.join().expect("the watcher thread"),
        all,
        "one gripper-state update per step"
    );
    let journal = std::fs::read_to_string(&journal_path).expect("the journal");
    assert!(journal.contains(&format!("\"done\":{n},")), "{journal}");

    // The part is at the plan's goal, as the emulator's simulator says.
    let [x, y, th] = dev
        .part_pose()
        .expect("read the pose")
        .expect("the emulator reports the pose");
    let q = plan[n - 1].pose_after;
    let err = scene.pose_distance(on_branch([x, y, th], q.theta), [q.x, q.y, q.theta]);
    assert!(
        err < DEFAULT_TOLERANCE_MM,
        "the part ends {err} mm from the goal: {:?}, planned {q:?}",
        [x, y, th]
    );

    let row = restarted(&cell, "actuator", 0);
    assert_eq!(
        (row.last_exit, row.last_exit_value),
        (ExitKind::Signal, libc::SIGKILL)
    );
    others_untouched(&cell, "actuator", 0);
}
