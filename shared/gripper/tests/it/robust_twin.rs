//! The robustness analysis against runs of the real thing: the drive ratio against its
//! closed form on random moves, the friction bracket against runs with friction just
//! below and just above it, and the perturbed close ends against whole steps run with
//! an actuator off.

use pingrip_gripper::robust::{Demands, EdgeRobustness, edge_robustness, with_friction};
use pingrip_gripper::sim::SimulatedGripper;
use pingrip_gripper::sim::motion::centroid;
use pingrip_gripper::sim::{ActuatorError, MotionSettings};
use pingrip_gripper::sim::{Config, drive_ratio};
use pingrip_gripper::verify::{Outcome, StepRun, device_at_node_with, run_step};
use pingrip_planner::{PlanStep, node_placement, plan_from_path};

use crate::common::{Fixture, Rng, tetra, timing};

/// Pose tolerance of the analysis (mm).
const TOLERANCE_MM: f64 = 0.1;

/// Runs the edge's step on a device made with `settings` and `errors`.
fn run(
    f: &Fixture,
    (s, t): (u32, u32),
    settings: MotionSettings,
    errors: ActuatorError,
) -> StepRun {
    let step = the_step(f, s, t);
    let mut dev: SimulatedGripper = device_at_node_with(
        &f.part,
        &f.graph,
        &f.gripper,
        s,
        timing(&f.gripper),
        settings,
        errors,
    )
    .unwrap();
    run_step(&mut dev, &f.gripper, 0, &step, TOLERANCE_MM).unwrap()
}

fn the_step(f: &Fixture, s: u32, t: u32) -> PlanStep {
    plan_from_path(&f.graph, &f.gripper, vec![s, t]).steps[0].clone()
}

/// Exact pins, and a jaw whose in-position window is 5 µm: the last micrometres of a
/// close turn the part into its grasp along a very shallow wedge, which any friction
/// stops; the window accepts where it stops.
fn exact() -> Demands {
    Demands {
        friction: 0.0,
        jaw_error_mm: 0.005,
        pin_error_mm: 0.0,
        tolerance_mm: TOLERANCE_MM,
    }
}

fn robustness(f: &Fixture, e: (u32, u32), d: &Demands) -> EdgeRobustness {
    edge_robustness(&f.part, &f.graph, &f.gripper, e, timing(&f.gripper), d).unwrap()
}

/// Every `n`th edge of the fixture, at most `most`.
fn some_edges(f: &Fixture, n: usize, most: usize) -> Vec<(u32, u32)> {
    f.graph.edges.edges().step_by(n).take(most).collect()
}

#[test]
fn the_drive_ratio_is_the_furthest_tip_descent_over_the_part_s_move() {
    let f = tetra();
    let dev = device_at_node_with(
        &f.part,
        &f.graph,
        &f.gripper,
        0,
        timing(&f.gripper),
        MotionSettings::default(),
        ActuatorError::default(),
    )
    .unwrap();
    let scene = dev.scene();
    let n = (f.gripper.grid * f.gripper.grid) as usize;
    let config = |jaw: f64, ext: &[(usize, f64)]| {
        let mut c = Config {
            jaw,
            ext: vec![0.0; n],
        };
        for &(i, e) in ext {
            c.ext[i] = e;
        }
        c
    };
    let mut rng = Rng::new(5);
    for _ in 0..2000 {
        let pose = [
            rng.range(-5.0, 5.0),
            rng.range(-5.0, 5.0),
            rng.range(-3.0, 3.0),
        ];
        let (travel, ext) = (rng.range(0.001, 0.1), rng.range(0.0, 0.1));
        let before = config(30.0, &[(1, 2.0)]);
        // The jaw down by `travel`, pin 1 out by `ext`: its tip descends both.
        let after = config(30.0 - travel, &[(1, 2.0 + ext)]);
        // A shift of the centroid by d, and a turn about it by φ.
        let (d, phi) = (
            [rng.range(-0.05, 0.05), rng.range(-0.05, 0.05)],
            rng.range(-0.01, 0.01),
        );
        let c = centroid(scene, pose);
        let moved = pingrip_gripper::sim::motion::apply(pose, c, [d[0], d[1], phi]);
        let m = (d[0] * d[0] + d[1] * d[1] + (phi * scene.radius).powi(2)).sqrt();
        let r = drive_ratio(scene, &before, &after, pose, moved).unwrap();
        let want = (travel + ext) / m;
        assert!((r - want).abs() <= 1e-9 * want.max(1.0), "{r} vs {want}");
        // No move, or tips that only rise: nothing to say.
        assert_eq!(drive_ratio(scene, &before, &after, pose, pose), None);
        assert_eq!(
            drive_ratio(scene, &after, &config(30.0, &[]), pose, moved),
            None
        );
    }
}

/// How far above the bound a run must fail. The analysis sees the friction limit at
/// the resolution of the traced increments: a run with friction that sticks retries
/// with smaller increments, and where the drive ratio rises within an increment (it
/// changes by up to twice between neighbours at the end of a close) the part creeps on
/// a little. Just above the bound it then stops right at the tolerance's edge; a
/// quarter above, it stops clearly outside.
const ABOVE: f64 = 1.25;

#[test]
fn friction_below_the_tolerance_keeps_an_edge_and_above_the_bracket_breaks_it() {
    let f = tetra();
    let (mut below, mut above) = (0, 0);
    for e in some_edges(f, 3, 30) {
        let r = robustness(f, e, &exact());
        if r.outcome != Outcome::Reached {
            continue;
        }
        let window = ActuatorError {
            in_position_mm: exact().window_mm(),
            ..ActuatorError::default()
        };
        if let (Some(lo), Some(hi)) = (r.friction_tolerance, r.friction_fails_above) {
            assert!(
                lo <= hi,
                "{e:?}: tolerance {lo} above the failure bound {hi}"
            );
        }
        if let Some(mu) = r.friction_tolerance.filter(|&m| m > 1e-3) {
            let got = run(f, e, with_friction(0.97 * mu), window.clone());
            assert_eq!(
                got.outcome,
                Outcome::Reached,
                "{e:?} at μ = 0.97·{mu}: {got:?}"
            );
            below += 1;
        }
        if let Some(mu) = r.friction_fails_above.filter(|&m| m < 5.0) {
            let got = run(f, e, with_friction(ABOVE * mu), window);
            assert_ne!(
                got.outcome,
                Outcome::Reached,
                "{e:?} at μ = {ABOVE}·{mu}: {got:?}"
            );
            above += 1;
        }
    }
    assert!(below >= 5, "only {below} edges tried below their tolerance");
    assert!(above >= 5, "only {above} edges tried above their bound");
}

#[test]
fn perturbed_close_ends_match_whole_steps_run_with_an_actuator_off() {
    let f = tetra();
    let eps = 0.03;
    let demands = Demands {
        jaw_error_mm: eps,
        pin_error_mm: eps,
        ..exact()
    };
    let k = f.gripper.grid as i32;
    let mut compared = 0;
    for e in some_edges(f, 4, 12) {
        let r = robustness(f, e, &demands);
        if r.outcome != Outcome::Reached {
            continue;
        }
        let window = demands.window_mm();
        let full = run(
            f,
            e,
            MotionSettings::default(),
            ActuatorError {
                jaw_mm: eps,
                pin_mm: Vec::new(),
                in_position_mm: window,
            },
        );
        if full.outcome != Outcome::Jammed {
            let d = (full.error_mm - r.jaw_misplacement_mm).abs();
            assert!(
                d <= 0.2 * eps,
                "{e:?}, jaw ε high: whole step {}, shortcut {}",
                full.error_mm,
                r.jaw_misplacement_mm
            );
            compared += 1;
        }
        // Pins the start grasp also stands on would carry the error from the start.
        let (start_pins, _, _) = node_placement(&f.graph, &f.gripper, e.0);
        let step = the_step(f, e.0, e.1);
        for (j, p) in step.set.iter().enumerate() {
            if start_pins.iter().any(|s| (s.q, s.r) == (p.q, p.r)) {
                continue;
            }
            for (m, sign) in [1.0, -1.0].into_iter().enumerate() {
                let mut pin_mm = vec![0.0; (k * k) as usize];
                pin_mm[(p.r * k + p.q) as usize] = sign * eps;
                let full = run(
                    f,
                    e,
                    MotionSettings::default(),
                    ActuatorError {
                        jaw_mm: 0.0,
                        pin_mm,
                        in_position_mm: window,
                    },
                );
                if full.outcome == Outcome::Jammed {
                    continue;
                }
                let short = r.pin_misplacements_mm[2 * j + m];
                let d = (full.error_mm - short).abs();
                assert!(
                    d <= 0.2 * eps,
                    "{e:?}, pin {j} {sign}ε: whole step {}, shortcut {short}",
                    full.error_mm
                );
                compared += 1;
            }
        }
    }
    assert!(compared >= 20, "only {compared} perturbed runs compared");
}
