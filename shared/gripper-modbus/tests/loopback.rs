//! The Modbus path end to end on loopback: the emulator serves a simulated gripper,
//! the client drives it through `GripperDevice`; a regrasp executed over TCP ends where
//! the same regrasp ends on the simulator directly, also when the connection drops in
//! the middle of the step, and a jam raised by the device comes back as a fault.

use std::time::Duration;

use pingrip_gripper::sim::{Scene, SimulatedGripper, Timing};
use pingrip_gripper::verify::{device_at_node, run_edge};
use pingrip_gripper::{DeviceError, Fault, GripperDevice, JawLimit, execute_step};
use pingrip_gripper_modbus::{Emulator, LinkSettings, ModbusGripper};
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
