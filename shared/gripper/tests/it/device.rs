//! The simulated device as a device: a jaw closing a pin onto a horizontal face jams
//! (a fault in position mode, an early stop in force mode), timeouts stop the motion
//! and latch, the emergency stop refuses motion until a reset, motions take the cell's
//! time, and an invalid plan is refused before anything moves.

use std::sync::atomic::Ordering;
use std::time::Duration;

use pingrip_gripper::sim::{Scene, SimulatedGripper, Timing};
use pingrip_gripper::{DeviceError, ExecuteError, Fault, GripperDevice, JawLimit, execute_plan};
use pingrip_planner::Gripper;
use pingrip_planner::{PinCommand, Plan, PlanStep};

const T: Duration = Duration::from_secs(30);

/// The chamfered block on its base (scene frame = mesh frame), its horizontal top face
/// at 20 mm spanning x 6..34, y 4..26, with pin (2, 1) at (20, 10) above it, extended
/// 10 mm, and the jaw at 35 mm.
fn block() -> (SimulatedGripper, Gripper) {
    let part = pingrip_test_fixtures::bundled("chamfered_block.obj");
    let bottom = part
        .hull
        .iter()
        .position(|f| f.normal.z < -0.999)
        .expect("the block has a flat base");
    let scene = Scene::on_bottom(&part, bottom).unwrap();
    assert!((scene.top - 20.0).abs() < 1e-9, "top {}", scene.top);
    let g = Gripper {
        grid: 4,
        ..Gripper::default()
    };
    let mut dev = SimulatedGripper::new(scene, &g, Timing::of(&g, 0.05), 35.0, [0.0, 0.0, 0.0]);
    dev.place_pins(&[PinCommand { q: 2, r: 1, h: 4 }]).unwrap();
    (dev, g)
}

#[test]
fn a_pin_closing_on_a_horizontal_face_jams() {
    let (mut dev, _) = block();
    // The tip reaches the face (20 mm + 1 mm radius) when the jaw is at 31 mm.
    let e = dev.move_jaw(28.0, 20.0, JawLimit::Position, T).unwrap_err();
    let DeviceError::Jammed { jaw_mm, .. } = e else {
        panic!("{e}")
    };
    assert!((jaw_mm - 31.0).abs() < 1e-3, "stopped at {jaw_mm}");
    assert_eq!(dev.state().unwrap().fault, Some(Fault::Jam));
    assert_eq!(dev.pose(), [0.0, 0.0, 0.0], "a jammed part does not slide");
    // Latched: nothing moves until a reset.
    assert!(matches!(
        dev.move_jaw(35.0, 20.0, JawLimit::Position, T),
        Err(DeviceError::Faulted(Fault::Jam))
    ));
    dev.reset().unwrap();
    // Force mode: the same closing stops early without a fault.
    let m = dev.move_jaw(28.0, 20.0, JawLimit::Force(50.0), T).unwrap();
    assert!(!m.reached && (m.position_mm - 31.0).abs() < 1e-3, "{m:?}");
    assert_eq!(dev.state().unwrap().fault, None);
}

#[test]
fn a_pin_on_a_chamfer_pushes_the_part_aside() {
    let (mut dev, _) = block();
    // Pin (1, 1) at (10, 10) is over the chamfer rising from x = 0 to x = 6: pushing
    // down on it slides the block towards +x, never jams.
    dev.place_pins(&[
        PinCommand { q: 2, r: 1, h: 0 },
        PinCommand { q: 1, r: 1, h: 4 },
    ])
    .unwrap();
    dev.set_pose([5.0, 0.0, 0.0]);
    let m = dev.move_jaw(25.0, 20.0, JawLimit::Position, T).unwrap();
    assert!(m.reached);
    assert!(
        dev.pose()[0] > 5.0 + 1.0,
        "the block moved to {:?}",
        dev.pose()
    );
    assert!(!dev.contacts().is_empty());
}

#[test]
fn a_motion_past_its_timeout_stops_and_latches() {
    let (mut dev, _) = block();
    // 20 mm at 20 mm/s plus 0.05 s settle needs 1.05 s; 0.5 s allows 45% of the travel.
    let e = dev
        .move_jaw(55.0, 20.0, JawLimit::Position, Duration::from_millis(500))
        .unwrap_err();
    assert!(matches!(e, DeviceError::Timeout { .. }), "{e}");
    let s = dev.state().unwrap();
    assert!((s.jaw_mm - 44.0).abs() < 1e-9, "jaw at {}", s.jaw_mm);
    assert_eq!(s.fault, Some(Fault::Timeout));
}

#[test]
fn emergency_stop_refuses_motion_until_reset() {
    let (mut dev, _) = block();
    dev.estop_handle().store(true, Ordering::SeqCst);
    assert_eq!(
        dev.move_jaw(40.0, 20.0, JawLimit::Position, T),
        Err(DeviceError::EmergencyStop)
    );
    assert_eq!(dev.state().unwrap().jaw_mm, 35.0, "nothing moved");
    dev.reset().unwrap();
    dev.emergency_stop().unwrap();
    assert!(dev.set_pins(&[PinCommand { q: 0, r: 0, h: 1 }], T).is_err());
    dev.reset().unwrap();
    assert!(
        dev.move_jaw(40.0, 20.0, JawLimit::Position, T)
            .unwrap()
            .reached
    );
}

#[test]
fn motions_take_the_cells_time() {
    let (mut dev, g) = block();
    dev.move_jaw(45.0, 20.0, JawLimit::Position, T).unwrap();
    let jaw = 10.0 / 20.0 + 0.05;
    assert!((dev.clock() - jaw).abs() < 1e-12, "{}", dev.clock());
    // Pins move together: the longest travel (4 levels = 10 mm at 10 mm/s) counts.
    dev.set_pins(
        &[
            PinCommand { q: 0, r: 0, h: 4 },
            PinCommand { q: 3, r: 3, h: 1 },
        ],
        T,
    )
    .unwrap();
    let pins = 4.0 * g.height_step / g.pin_speed + 0.05;
    assert!((dev.clock() - jaw - pins).abs() < 1e-12, "{}", dev.clock());
    assert!(matches!(
        dev.set_pins(&[PinCommand { q: 4, r: 0, h: 1 }], T),
        Err(DeviceError::InvalidCommand(_))
    ));
}

#[test]
fn a_plan_out_of_the_cells_limits_is_refused_before_anything_moves() {
    let (mut dev, g) = block();
    let before = dev.state().unwrap();
    let step = |close_to: f64| PlanStep {
        from: 0,
        to: 1,
        retract: vec![[2, 1]],
        set: [
            PinCommand { q: 0, r: 0, h: 0 },
            PinCommand { q: 3, r: 0, h: 0 },
            PinCommand { q: 0, r: 3, h: 0 },
        ],
        open_to: 60.0,
        close_to,
        pose_after: [0.0; 3],
        seconds: 1.0,
    };
    // The second step's jaw is beyond the actuator's range: even the first must not run.
    let plan = Plan {
        nodes: vec![0, 1, 0],
        steps: vec![step(50.0), step(g.jaw_max + 1.0)],
        seconds: 2.0,
    };
    let e = execute_plan(&mut dev, &g, &plan, 0, &mut |_| {}).unwrap_err();
    assert!(matches!(e, ExecuteError::Limits(_)), "{e}");
    assert_eq!(dev.state().unwrap(), before);
    assert_eq!(dev.clock(), 0.0);
}

#[test]
fn an_emergency_stop_halts_a_running_motion_within_a_control_period() {
    let part = pingrip_test_fixtures::bundled("chamfered_block.obj");
    let bottom = part.hull.iter().position(|f| f.normal.z < -0.999).unwrap();
    let scene = Scene::on_bottom(&part, bottom).unwrap();
    let g = Gripper {
        grid: 4,
        ..Gripper::default()
    };
    // Real time: 60 mm at 20 mm/s takes 3 s; the button is pressed after 0.1 s.
    let timing = Timing {
        time_scale: 1.0,
        ..Timing::of(&g, 0.05)
    };
    let mut dev = SimulatedGripper::new(scene, &g, timing, 35.0, [0.0, 0.0, 0.0]);
    let button = dev.estop_handle();
    let presser = std::thread::spawn(move || {
        std::thread::sleep(Duration::from_millis(100));
        button.store(true, Ordering::SeqCst);
    });
    let e = dev.move_jaw(95.0, 20.0, JawLimit::Position, T).unwrap_err();
    presser.join().unwrap();
    assert_eq!(e, DeviceError::EmergencyStop);
    let s = dev.state().unwrap();
    assert_eq!(s.fault, Some(Fault::EmergencyStop));
    // Halted on the way: well short of the target (a loaded machine may run the
    // pressing thread late, so only half the travel is asserted).
    assert!(s.jaw_mm > 35.0 && s.jaw_mm < 65.0, "jaw at {}", s.jaw_mm);
    // The simulated clock agrees with the distance travelled.
    assert!((dev.clock() - ((s.jaw_mm - 35.0) / 20.0 + 0.05)).abs() < 1e-9);
}
