//! The Modbus path end to end on loopback: the emulator serves a simulated gripper,
//! the client drives it through `GripperDevice`; a regrasp executed over TCP ends where
//! the same regrasp ends on the simulator directly, also when the connection drops in
//! the middle of the step, and a jam raised by the device comes back as a fault. The
//! emulator keeps time as a controller does: the moving bit is set while a motion runs,
//! the heartbeat advances with time, not with requests, the emergency stop line halts a
//! motion from a second connection, and a drive fault it raises is latched.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use pingrip_gripper_modbus::registers::{self as reg, Command, status};
use tokio_modbus::client::sync::{self, Reader, Writer};

use pingrip_gripper::sim::{Scene, SimulatedGripper, Timing};
use pingrip_gripper::verify::{device_at_node, run_edge};
use pingrip_gripper::{DeviceError, Fault, GripperDevice, JawLimit, execute_step};
use pingrip_gripper_modbus::{Emulator, LinkSettings, ModbusGripper, emergency_stop_line};
use pingrip_planner::Budget;
use pingrip_planner::enumerate;
use pingrip_planner::{EnumerateOptions, Gripper, build_graph};
use pingrip_planner::{PinCommand, plan_from_path};

struct Edge {
    part: pingrip_geometry::Part,
    gripper: Gripper,
    graph: pingrip_planner::ManipulationGraph,
    s: u32,
    t: u32,
}

fn edge() -> Edge {
    let part = pingrip_test_fixtures::bundled("tetrahedron.obj");
    let (gripper, prep) = pingrip_test_fixtures::prepared("tetrahedron.obj", 4);
    let set = enumerate(&prep, &gripper, &EnumerateOptions::default());
    let graph = build_graph(&prep, set, &gripper, Budget::UNLIMITED).unwrap();
    let (s, t) = graph.edges.edges().nth(40).unwrap();
    Edge {
        part,
        gripper,
        graph,
        s,
        t,
    }
}

fn serve(e: &Edge) -> (Emulator, ModbusGripper) {
    let timing = Timing::of(&e.gripper, 0.05);
    let sim = device_at_node(&e.part, &e.graph, &e.gripper, e.s, timing).unwrap();
    let emu = Emulator::start("127.0.0.1:0", sim, e.gripper.jaw_speed).unwrap();
    let dev = ModbusGripper::connect(emu.addr(), LinkSettings::default()).unwrap();
    (emu, dev)
}

#[test]
fn a_regrasp_over_modbus_ends_where_it_ends_in_the_simulator() {
    let e = edge();
    let direct = run_edge(
        &e.part,
        &e.graph,
        &e.gripper,
        e.s,
        e.t,
        Timing::of(&e.gripper, 0.05),
        0.1,
    )
    .unwrap();
    let (emu, mut dev) = serve(&e);
    let step = plan_from_path(&e.graph, &e.gripper, vec![e.s, e.t])
        .steps
        .remove(0);
    execute_step(&mut dev, &e.gripper, 0, &step).unwrap();
    // The jaw goes over the wire in 0.1 µm steps, and near δ′0 a fraction of a
    // micrometre of jaw moves the part by micrometres: equal to 0.02 mm, not bit for bit.
    let pose = emu.pose().unwrap();
    let scene = Scene::on_bottom(
        &e.part,
        e.graph.grasps[e.graph.nodes.nodes[e.s as usize].grasp as usize].bottom as usize,
    )
    .unwrap();
    assert!(
        scene.pose_distance(pose, direct.simulated) < 0.02,
        "{pose:?} vs {:?}",
        direct.simulated
    );
    assert!(scene.pose_distance(pose, step.pose_after) < 0.1);
    let state = dev.state().unwrap();
    assert!((state.jaw_mm - step.close_to).abs() < 1e-3);
    for p in &step.set {
        let mm = state.pin_mm(p.q, p.r).unwrap();
        assert!(
            (mm - f64::from(p.h) * e.gripper.height_step).abs() < 1e-3,
            "{p:?}: {mm}"
        );
    }
    assert_eq!(dev.reconnects(), 0);
}

#[test]
fn a_connection_dropped_in_the_middle_of_a_step_neither_loses_nor_repeats_a_command() {
    let e = edge();
    let step = plan_from_path(&e.graph, &e.gripper, vec![e.s, e.t])
        .steps
        .remove(0);
    let reference = {
        let (emu, mut dev) = serve(&e);
        execute_step(&mut dev, &e.gripper, 0, &step).unwrap();
        emu.pose().unwrap()
    };
    for after in [2, 5, 9] {
        let (emu, mut dev) = serve(&e);
        emu.drop_connection_after(after);
        execute_step(&mut dev, &e.gripper, 0, &step).unwrap();
        assert!(
            dev.reconnects() >= 1,
            "dropped after {after} requests: no reconnect"
        );
        assert_eq!(
            emu.pose().unwrap(),
            reference,
            "dropped after {after} requests"
        );
    }
}

#[test]
fn a_jam_raised_by_the_device_is_a_fault_at_the_client() {
    // The chamfered block on its base with a pin over its horizontal top (as in the
    // simulator's own tests): closing in position mode jams at 31 mm.
    let part = pingrip_test_fixtures::bundled("chamfered_block.obj");
    let bottom = part.hull.iter().position(|f| f.normal.z < -0.999).unwrap();
    let g = Gripper {
        grid: 4,
        ..Gripper::default()
    };
    let mut sim = SimulatedGripper::new(
        Scene::on_bottom(&part, bottom).unwrap(),
        &g,
        Timing::of(&g, 0.05),
        35.0,
        [0.0; 3],
    );
    sim.place_pins(&[PinCommand { q: 2, r: 1, h: 4 }]).unwrap();
    let emu = Emulator::start("127.0.0.1:0", sim, g.jaw_speed).unwrap();
    let mut dev = ModbusGripper::connect(emu.addr(), LinkSettings::default()).unwrap();
    let t = Duration::from_secs(5);
    let err = dev.move_jaw(28.0, 20.0, JawLimit::Position, t).unwrap_err();
    let DeviceError::Jammed { jaw_mm, .. } = err else {
        panic!("{err}")
    };
    assert!((jaw_mm - 31.0).abs() < 1e-3, "{jaw_mm}");
    assert_eq!(dev.state().unwrap().fault, Some(Fault::Jam));
    assert!(matches!(
        dev.move_jaw(35.0, 20.0, JawLimit::Position, t),
        Err(DeviceError::Faulted(Fault::Jam))
    ));
    dev.reset().unwrap();
    assert_eq!(dev.state().unwrap().fault, None);
    // Force mode: the device stops early without a fault (the step executor then
    // reports the short jaw as a jam).
    let m = dev.move_jaw(28.0, 20.0, JawLimit::Force(50.0), t).unwrap();
    assert!(!m.reached && (m.position_mm - 31.0).abs() < 1e-3, "{m:?}");
    // The emergency stop over the link refuses motion until a reset.
    dev.emergency_stop().unwrap();
    assert_eq!(
        dev.move_jaw(40.0, 20.0, JawLimit::Position, t),
        Err(DeviceError::EmergencyStop)
    );
    dev.reset().unwrap();
    assert!(
        dev.move_jaw(40.0, 20.0, JawLimit::Position, t)
            .unwrap()
            .reached
    );
}

/// The chamfered block with no pin out and the jaw at 100 mm, far above it, on a
/// device in real time (`time_scale` 1): jaw motions take their travel at the speed.
fn real_time_block() -> (Emulator, Gripper) {
    let part = pingrip_test_fixtures::bundled("chamfered_block.obj");
    let bottom = part.hull.iter().position(|f| f.normal.z < -0.999).unwrap();
    let g = Gripper {
        grid: 4,
        ..Gripper::default()
    };
    let timing = Timing {
        time_scale: 1.0,
        ..Timing::of(&g, 0.05)
    };
    let sim = SimulatedGripper::new(
        Scene::on_bottom(&part, bottom).unwrap(),
        &g,
        timing,
        100.0,
        [0.0; 3],
    );
    (Emulator::start("127.0.0.1:0", sim, g.jaw_speed).unwrap(), g)
}

fn raw(emu: &Emulator) -> sync::Context {
    let mut c = sync::tcp::connect_with_timeout(emu.addr(), Some(Duration::from_secs(2))).unwrap();
    c.set_timeout(Duration::from_secs(2));
    c
}

fn read(c: &mut sync::Context, addr: u16) -> u16 {
    c.read_holding_registers(addr, 1).unwrap().unwrap()[0]
}

/// Polls `f` every 2 ms until it holds, at most 10 s (a guard against a hang).
fn wait_for(what: &str, mut f: impl FnMut() -> bool) {
    let start = Instant::now();
    while !f() {
        assert!(start.elapsed() < Duration::from_secs(10), "never: {what}");
        std::thread::sleep(Duration::from_millis(2));
    }
}

#[test]
fn the_moving_bit_is_set_while_a_motion_runs_and_clears_with_its_ack() {
    let (emu, _) = real_time_block();
    let mut c = raw(&emu);
    // Jaw 100 → 110 mm at 20 mm/s: half a second of motion.
    let [hi, lo] = reg::mm_to_words(110.0);
    c.write_multiple_registers(reg::JAW_TARGET, &[hi, lo, 2000, 0, 5000])
        .unwrap()
        .unwrap();
    assert_eq!(read(&mut c, reg::STATUS) & status::MOVING, 0, "idle");
    let seq = (read(&mut c, reg::ACK) + 1) & 0xFF;
    c.write_multiple_registers(reg::COMMAND, &[(seq << 8) | Command::MoveJaw as u16])
        .unwrap()
        .unwrap();
    // The write is answered before the motion ends: it is under way, not acknowledged.
    let s = read(&mut c, reg::STATUS);
    assert_ne!(
        s & status::MOVING,
        0,
        "moving right after the command: {s:#x}"
    );
    assert_ne!(read(&mut c, reg::ACK), seq);
    // A second connection sees it too (each connection is served on its own).
    let mut other = raw(&emu);
    assert_ne!(read(&mut other, reg::STATUS) & status::MOVING, 0);
    wait_for("the command acknowledged", || read(&mut c, reg::ACK) == seq);
    let s = read(&mut c, reg::STATUS);
    assert_eq!(s & status::MOVING, 0, "still moving after the ack: {s:#x}");
    assert_ne!(s & status::REACHED, 0);
    assert_eq!(read(&mut c, reg::RESULT), 0);
    let w = c
        .read_holding_registers(reg::JAW_POSITION, 2)
        .unwrap()
        .unwrap();
    assert!((reg::words_to_mm([w[0], w[1]]) - 110.0).abs() < 1e-3);
    // The same command word again is not run again.
    c.write_multiple_registers(reg::COMMAND, &[(seq << 8) | Command::MoveJaw as u16])
        .unwrap()
        .unwrap();
    assert_eq!(read(&mut c, reg::STATUS) & status::MOVING, 0, "re-run");
}

#[test]
fn the_heartbeat_advances_with_time_not_with_requests() {
    let (emu, _) = real_time_block();
    let mut c = raw(&emu);
    let before = read(&mut c, reg::HEARTBEAT);
    std::thread::sleep(Duration::from_millis(300));
    let after = read(&mut c, reg::HEARTBEAT);
    // One request in between: counting requests would give exactly one more.
    assert!(
        after.wrapping_sub(before) >= 2,
        "the heartbeat went {before} → {after} in 300 ms"
    );
    let start = read(&mut c, reg::HEARTBEAT);
    for _ in 0..50 {
        read(&mut c, reg::STATUS);
    }
    let end = read(&mut c, reg::HEARTBEAT);
    assert!(
        end.wrapping_sub(start) < 51,
        "51 requests advanced the heartbeat by {}",
        end.wrapping_sub(start)
    );
}

#[test]
fn the_emergency_stop_line_halts_a_motion_from_a_second_connection() {
    let (emu, _) = real_time_block();
    let addr = emu.addr();
    let mut watcher = raw(&emu);
    let done = Arc::new(AtomicBool::new(false));
    let mover = {
        let done = Arc::clone(&done);
        std::thread::spawn(move || {
            let mut dev = ModbusGripper::connect(addr, LinkSettings::default()).unwrap();
            // 100 → 110 mm at 5 mm/s: two seconds, if nothing stops it.
            let r = dev.move_jaw(110.0, 5.0, JawLimit::Position, Duration::from_secs(10));
            done.store(true, Ordering::SeqCst);
            (r, dev)
        })
    };
    wait_for("the motion under way", || {
        read(&mut watcher, reg::STATUS) & status::MOVING != 0
    });
    // A second party's stop: the line, over a connection of its own, while the
    // motion runs (a client would wait for the motion before taking a sequence number).
    emergency_stop_line(addr, Duration::from_millis(500)).unwrap();
    let (r, mut dev) = mover.join().unwrap();
    assert!(done.load(Ordering::SeqCst));
    assert_eq!(r, Err(DeviceError::EmergencyStop));
    let state = dev.state().unwrap();
    assert!(!state.moving);
    assert_eq!(state.fault, Some(Fault::EmergencyStop));
    assert!(
        state.jaw_mm > 100.0 && state.jaw_mm < 109.0,
        "halted on the way, at {} mm",
        state.jaw_mm
    );
    // Refused until the explicit reset.
    let t = Duration::from_secs(10);
    assert_eq!(
        dev.move_jaw(100.0, 20.0, JawLimit::Position, t),
        Err(DeviceError::EmergencyStop)
    );
    dev.reset().unwrap();
    assert!(
        dev.move_jaw(100.0, 20.0, JawLimit::Position, t)
            .unwrap()
            .reached
    );
}

#[test]
fn a_drive_fault_raised_by_the_device_is_latched_until_a_reset() {
    let (emu, _) = real_time_block();
    let mut dev = ModbusGripper::connect(emu.addr(), LinkSettings::default()).unwrap();
    let t = Duration::from_secs(10);
    emu.inject_fault(2, Fault::Drive);
    assert!(
        dev.move_jaw(101.0, 20.0, JawLimit::Position, t)
            .unwrap()
            .reached
    );
    let e = dev
        .move_jaw(102.0, 20.0, JawLimit::Position, t)
        .unwrap_err();
    assert_eq!(
        e,
        DeviceError::Raised {
            what: "jaw to 102.000 mm".into(),
            fault: Fault::Drive
        }
    );
    assert!(e.to_string().contains("drive fault"), "{e}");
    let state = dev.state().unwrap();
    assert_eq!(state.fault, Some(Fault::Drive));
    assert!((state.jaw_mm - 101.0).abs() < 1e-3, "it did not move");
    assert_eq!(
        dev.move_jaw(102.0, 20.0, JawLimit::Position, t),
        Err(DeviceError::Faulted(Fault::Drive))
    );
    dev.reset().unwrap();
    assert_eq!(dev.state().unwrap().fault, None);
    assert!(
        dev.move_jaw(102.0, 20.0, JawLimit::Position, t)
            .unwrap()
            .reached
    );
}

#[test]
fn the_device_reports_the_parts_pose() {
    let e = edge();
    let (emu, mut dev) = serve(&e);
    let pose = dev
        .part_pose()
        .unwrap()
        .expect("the emulator knows the pose");
    let sim = emu.pose().unwrap();
    for k in 0..2 {
        assert!((pose[k] - sim[k]).abs() <= 1e-4, "{pose:?} vs {sim:?}");
    }
    assert!((pose[2] - sim[2]).abs() <= 1e-6, "{pose:?} vs {sim:?}");
}

#[test]
fn a_client_connecting_during_a_motion_waits_for_it_and_its_commands_run() {
    // The command under way holds the number after ACK; a client that took ACK as its
    // base while it ran would send that number again and have its command dropped.
    let (emu, _) = real_time_block();
    let addr = emu.addr();
    let mover = std::thread::spawn(move || {
        let mut dev = ModbusGripper::connect(addr, LinkSettings::default()).unwrap();
        dev.move_jaw(110.0, 10.0, JawLimit::Position, Duration::from_secs(10))
    });
    let mut watcher = raw(&emu);
    wait_for("the motion under way", || {
        read(&mut watcher, reg::STATUS) & status::MOVING != 0
    });
    let mut late = ModbusGripper::connect(addr, LinkSettings::default()).unwrap();
    assert_eq!(
        read(&mut watcher, reg::STATUS) & status::MOVING,
        0,
        "waited"
    );
    assert!(mover.join().unwrap().unwrap().reached);
    let m = late
        .move_jaw(104.0, 20.0, JawLimit::Position, Duration::from_secs(10))
        .unwrap();
    assert!(m.reached && (m.position_mm - 104.0).abs() < 1e-3, "{m:?}");
    assert!((late.state().unwrap().jaw_mm - 104.0).abs() < 1e-3);
}
