//! The simulator against the planner: a part held at a planned grasp stays put when the
//! jaw closes on it, is driven back to the grasp pose from a nearby pose, and most edges
//! of the tetrahedron's graph reach their planned pose (the paper's inescapability
//! argument, checked on the real geometry).

use std::time::Duration;

use pingrip_gripper::verify::{Outcome, device_at_node, run_edge};

use crate::common::{Fixture, tetra, timing};
use pingrip_gripper::{GripperDevice, JawLimit};
use pingrip_planner::Budget;
use pingrip_planner::enumerate;
use pingrip_planner::node_placement;
use pingrip_planner::{EnumerateOptions, build_graph};

/// Every 7th node, at most 12.
fn some_nodes(f: &Fixture) -> Vec<u32> {
    (0..f.graph.nodes.nodes.len() as u32)
        .step_by(7)
        .take(12)
        .collect()
}

#[test]
fn a_held_part_stays_put_when_the_jaw_closes_on_its_grasp() {
    let f = tetra();
    for n in some_nodes(f) {
        let (_, close, _) = node_placement(&f.graph, &f.gripper, n);
        let mut dev = device_at_node(&f.part, &f.graph, &f.gripper, n, timing(&f.gripper)).unwrap();
        let start = dev.pose();
        let t = Duration::from_secs(10);
        dev.move_jaw(close + 0.5, 20.0, JawLimit::Position, t)
            .unwrap();
        let m = dev.move_jaw(close, 20.0, JawLimit::Force(50.0), t).unwrap();
        assert!(m.reached, "node {n}: the jaw stopped at {}", m.position_mm);
        let moved = dev.scene().pose_distance(start, dev.pose());
        assert!(moved < 1e-4, "node {n}: the held part moved {moved} mm");
        assert!(
            dev.contacts().len() >= 3,
            "node {n}: {} contacts",
            dev.contacts().len()
        );
    }
}

#[test]
fn a_part_near_its_grasp_pose_is_driven_back_to_it() {
    let f = tetra();
    let mut checked = 0;
    for n in some_nodes(f) {
        let (_, close, open) = node_placement(&f.graph, &f.gripper, n);
        if open - close < 0.5 {
            continue;
        }
        let mut dev = device_at_node(&f.part, &f.graph, &f.gripper, n, timing(&f.gripper)).unwrap();
        let planned = dev.pose();
        let t = Duration::from_secs(10);
        dev.move_jaw(open, 20.0, JawLimit::Position, t).unwrap();
        // Nudge the part a little while the jaw is open, then close.
        dev.set_pose([planned[0] + 0.02, planned[1] - 0.015, planned[2] + 0.0005]);
        let m = dev.move_jaw(close, 20.0, JawLimit::Force(50.0), t).unwrap();
        assert!(m.reached, "node {n}: jammed at {}", m.position_mm);
        let err = dev.scene().pose_distance(planned, dev.pose());
        assert!(err < 0.01, "node {n}: ended {err} mm from the grasp pose");
        checked += 1;
    }
    assert!(checked >= 3, "only {checked} nodes with room to open");
}

#[test]
fn most_edges_of_the_tetrahedron_reach_their_planned_pose() {
    let f = tetra();
    let edges: Vec<(u32, u32)> = f.graph.edges.edges().step_by(5).take(25).collect();
    let mut reached = 0;
    for &(s, t) in &edges {
        let run = run_edge(&f.part, &f.graph, &f.gripper, s, t, timing(&f.gripper), 0.1).unwrap();
        if run.outcome == Outcome::Reached {
            reached += 1;
        }
    }
    assert!(
        reached * 10 >= edges.len() * 8,
        "only {reached} of {} edges reached their pose",
        edges.len()
    );
}

#[test]
fn an_edge_whose_open_jaw_is_below_the_old_grasp_retracts_first_and_reaches() {
    // On poly10 with a 3×3 plate some edges have δ*′ of the new grasp under δ0 of the
    // old one: opening first would lower the jaw onto a part its old pins still hold.
    let part = pingrip_test_fixtures::bundled("poly10.obj");
    let (gripper, prep) = pingrip_test_fixtures::prepared("poly10.obj", 3);
    let set = enumerate(&prep, &gripper, &EnumerateOptions::default());
    let graph = build_graph(&prep, set, &gripper, Budget::UNLIMITED).unwrap();
    let lower: Vec<(u32, u32)> = graph
        .edges
        .edges()
        .filter(|&(s, t)| {
            let (_, close_s, _) = node_placement(&graph, &gripper, s);
            let (_, _, open_t) = node_placement(&graph, &gripper, t);
            open_t < close_s - 0.1
        })
        .take(5)
        .collect();
    assert!(!lower.is_empty(), "poly10 at K = 3 has such edges");
    for (s, t) in lower {
        let run = run_edge(&part, &graph, &gripper, s, t, timing(&gripper), 0.1).unwrap();
        assert_eq!(run.outcome, Outcome::Reached, "{s} → {t}: {run:?}");
    }
}

#[test]
fn a_step_edited_to_close_too_far_is_a_jam_and_the_part_stays_held() {
    let f = tetra();
    let (s, t) = f.graph.edges.edges().next().unwrap();
    let mut dev = device_at_node(&f.part, &f.graph, &f.gripper, s, timing(&f.gripper)).unwrap();
    let mut step =
        pingrip_planner::plan_from_path(&f.graph, &f.gripper, vec![s, t]).steps[0].clone();
    step.close_to -= 1.0;
    let e = pingrip_gripper::execute_step(&mut dev, &f.gripper, 0, &step).unwrap_err();
    let pingrip_gripper::ExecuteError::Jam {
        stopped_mm,
        target_mm,
        ..
    } = e
    else {
        panic!("{e}")
    };
    assert!(
        stopped_mm > target_mm + 0.5,
        "stopped at {stopped_mm}, target {target_mm}"
    );
    // Held: the jaw stays where it stopped, the part in the pins, and no fault latched
    // (a force-limited stop), so the operator can open and recover.
    let state = dev.state().unwrap();
    assert_eq!(state.jaw_mm, stopped_mm);
    assert!(
        dev.contacts().len() >= 3,
        "{} contacts",
        dev.contacts().len()
    );
    assert_eq!(state.fault, None);
}

#[test]
fn acquiring_a_grasp_from_an_open_gripper_ends_where_the_node_holds_the_part() {
    // A device that keeps its own state (a controller) starts a plan from wherever it
    // is: with the part loose on the plate at the first node's pose, the jaw fully open
    // and every pin retracted, acquiring the node's grasp must end in the node's
    // configuration, with the part at the node's pose.
    let f = tetra();
    for n in some_nodes(f).into_iter().take(6) {
        let (pins, close, _) = node_placement(&f.graph, &f.gripper, n);
        let held = device_at_node(&f.part, &f.graph, &f.gripper, n, timing(&f.gripper)).unwrap();
        let planned = held.pose();
        let mut dev = pingrip_gripper::sim::SimulatedGripper::new(
            held.scene().clone(),
            &f.gripper,
            timing(&f.gripper),
            f.gripper.jaw_max,
            planned,
        );
        let moved = pingrip_gripper::acquire(&mut dev, &f.gripper, 0, &pins, close).unwrap();
        assert!(moved, "node {n}: an open gripper must move to acquire");
        let state = dev.state().unwrap();
        assert!(
            (state.jaw_mm - close).abs() < 1e-3,
            "node {n}: jaw {}",
            state.jaw_mm
        );
        for p in &pins {
            let mm = state.pin_mm(p.q, p.r).unwrap();
            assert!((mm - f64::from(p.h) * f.gripper.height_step).abs() < 1e-9);
        }
        let extended = state.pins_mm.iter().filter(|&&mm| mm > 0.0).count();
        assert_eq!(
            extended,
            pins.iter().filter(|p| p.h > 0).count(),
            "node {n}"
        );
        let err = dev.scene().pose_distance(planned, dev.pose());
        assert!(
            err < 0.01,
            "node {n}: acquired {err} mm from the node's pose"
        );
        // Held so already: a second acquire does not move.
        let clock = dev.clock();
        let again = pingrip_gripper::acquire(&mut dev, &f.gripper, 0, &pins, close).unwrap();
        assert!(!again && dev.clock() == clock, "node {n}: moved again");
    }
}
