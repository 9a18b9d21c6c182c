//! Robust edges: whether an edge of the manipulation graph still works on a gripper
//! whose bottom plate has Coulomb friction and whose actuators miss their targets
//! (beyond the paper, which assumes a frictionless plate and exact actuation).
//!
//! One frictionless run of the edge in the simulator, traced increment by increment,
//! gives its **friction tolerance**: with friction μ the part follows exactly the
//! frictionless path until the first increment whose drive ratio is at most μ, and
//! sticks there ([`crate::sim::motion`]). The edge still works when the part sticks
//! only where it is already accepted: in the close, within the pose tolerance of the
//! planned pose, with the jaw within its in-position window of δ′0. Call the other
//! increments failing. The edge works for every μ below the smallest drive ratio of the
//! failing increments ([`EdgeRobustness::friction_tolerance`]), and for no μ above the
//! smallest drive ratio of the failing increments before the first accepted one
//! ([`EdgeRobustness::friction_fails_above`]): the part then sticks at one of them or
//! earlier. The two bracket the true limit (they are equal when the accepted
//! increments end the close, the usual case); the tests check both against runs with
//! friction.
//!
//! Its **sensitivity** comes from the end of the close rerun with one actuator off by
//! the cell's error: the jaw stopping ε above δ′0, or one of the new grasp's three
//! pins ε longer or shorter. The worst final pose's distance from the planned pose is
//! the edge's misplacement; divided by ε, from the exact run's, its sensitivity (mm of
//! pose per mm of actuator error).

use pingrip_geometry::Part;
use pingrip_planner::{Gripper, ManipulationGraph, plan_from_path};
use serde::{Deserialize, Serialize};

use crate::sim::device::JAW_TOLERANCE_MM;
use crate::sim::motion::TracePoint;
use crate::sim::{ActuatorError, Config, MotionSettings, PinArray, Timing, run_motion};
use crate::verify::{Outcome, StepRun, VerifyError, device_at_node_with, on_branch, run_step};

/// Jaw travel (mm) above δ′0 (plus the jaw error) from which the perturbed closes rerun.
pub const RERUN_MM: f64 = 0.25;

/// What the cell demands of an edge.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Demands {
    /// The plate's Coulomb friction coefficient μ.
    pub friction: f64,
    /// How far the jaw may miss its target (mm); also its in-position window.
    pub jaw_error_mm: f64,
    /// How far a pin may miss its extension (mm).
    pub pin_error_mm: f64,
    /// Largest accepted distance from the planned pose (mm, largest vertex
    /// displacement).
    pub tolerance_mm: f64,
}

impl Demands {
    /// The jaw's in-position window: its error, and never tighter than the simulated
    /// device's own tolerance.
    pub fn window_mm(&self) -> f64 {
        self.jaw_error_mm.max(JAW_TOLERANCE_MM)
    }
}

/// One edge's robustness.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EdgeRobustness {
    /// Node left.
    pub from: u32,
    /// Node reached.
    pub to: u32,
    /// The frictionless, exact run's outcome.
    pub outcome: Outcome,
    /// Its distance from the planned pose (mm).
    pub error_mm: f64,
    /// The edge works at every plate friction below this (`None`: at any; 0 when the
    /// exact run does not reach).
    pub friction_tolerance: Option<f64>,
    /// The edge fails at every plate friction above this (`None`: at none).
    pub friction_fails_above: Option<f64>,
    /// Distance from the planned pose with the jaw ε above δ′0 (mm).
    pub jaw_misplacement_mm: f64,
    /// Worst distance from the planned pose with one pin ε off (mm).
    pub pin_misplacement_mm: f64,
    /// That distance for each of the new grasp's pins ε longer, then ε shorter, in the
    /// order of the step's `set` (empty with no pin error).
    pub pin_misplacements_mm: Vec<f64>,
    /// Worst final pose change per mm of actuator error (mm/mm; 0 with ε = 0).
    pub sensitivity: f64,
}

impl EdgeRobustness {
    /// Whether the edge works at `friction`.
    pub fn tolerates_friction(&self, friction: f64) -> bool {
        self.outcome == Outcome::Reached && self.friction_tolerance.is_none_or(|m| friction < m)
    }

    /// The worst misplacement under the actuator errors (mm).
    pub fn misplacement_mm(&self) -> f64 {
        self.jaw_misplacement_mm.max(self.pin_misplacement_mm)
    }

    /// Whether the edge works on the cell: it reaches, tolerates the friction, and
    /// stays within the pose tolerance under the actuator errors.
    pub fn survives(&self, d: &Demands) -> bool {
        self.tolerates_friction(d.friction) && self.misplacement_mm() <= d.tolerance_mm
    }
}

/// Traced, refined, frictionless motion settings for the analysis.
fn traced() -> MotionSettings {
    MotionSettings {
        trace: true,
        refine_end: true,
        ..MotionSettings::default()
    }
}

/// The settings of a run with friction μ that follows the analysis's increments.
pub fn with_friction(friction: f64) -> MotionSettings {
    MotionSettings {
        friction,
        ..traced()
    }
}

/// The robustness of the edge `s → t` under `demands`.
pub fn edge_robustness(
    part: &Part,
    graph: &ManipulationGraph,
    gripper: &Gripper,
    edge: (u32, u32),
    timing: Timing,
    demands: &Demands,
) -> Result<EdgeRobustness, VerifyError> {
    edge_analysis(part, graph, gripper, edge, timing, demands).map(|(_, r)| r)
}

/// [`edge_robustness`] and the exact, frictionless run it starts from (what
/// [`crate::verify::run_edge`] reports, on the analysis's finer increments).
pub fn edge_analysis(
    part: &Part,
    graph: &ManipulationGraph,
    gripper: &Gripper,
    (s, t): (u32, u32),
    timing: Timing,
    demands: &Demands,
) -> Result<(StepRun, EdgeRobustness), VerifyError> {
    let errors = ActuatorError::in_position(demands.jaw_error_mm);
    let mut dev = device_at_node_with(part, graph, gripper, s, timing, traced(), errors)?;
    dev.take_trace();
    let plan = plan_from_path(graph, gripper, vec![s, t]);
    let step = &plan.steps[0];
    let run = run_step(&mut dev, gripper, 0, step, demands.tolerance_mm)?;
    let mut out = EdgeRobustness {
        from: s,
        to: t,
        outcome: run.outcome,
        error_mm: run.error_mm,
        friction_tolerance: Some(0.0),
        friction_fails_above: Some(0.0),
        jaw_misplacement_mm: f64::INFINITY,
        pin_misplacement_mm: f64::INFINITY,
        pin_misplacements_mm: Vec::new(),
        sensitivity: f64::INFINITY,
    };
    if run.outcome != Outcome::Reached {
        return Ok((run, out));
    }
    let close = dev.motions() - 1;
    let trace = dev.take_trace();
    let planned = step.pose_after;
    let scene = dev.scene();
    let accepted = |jaw: f64, pose: [f64; 3]| {
        jaw - step.close_to <= demands.window_mm()
            && scene.pose_distance(on_branch(pose, planned[2]), planned) <= demands.tolerance_mm
    };
    // An increment fails the edge when the part sticks at its start: every pushing
    // increment before the close (its motion then stops short), and the close's
    // increments that start outside the accepted set.
    let fails = |(m, p): &(usize, TracePoint)| *m < close || !accepted(p.jaw_before, p.pose_before);
    let pushing = |(_, p): &&(usize, TracePoint)| p.drive.is_some();
    let drive = |(_, p): &(usize, TracePoint)| p.drive;
    out.friction_tolerance = trace
        .iter()
        .filter(pushing)
        .filter(|t| fails(t))
        .filter_map(drive)
        .reduce(f64::min);
    // Above the smallest drive of the failing increments before the first accepted one,
    // the part sticks at one of them, or earlier: the edge fails.
    out.friction_fails_above = trace
        .iter()
        .take_while(|t| fails(t))
        .filter(pushing)
        .filter_map(drive)
        .reduce(f64::min);
    let trace: Vec<TracePoint> = trace
        .into_iter()
        .filter_map(|(m, p)| (m == close).then_some(p))
        .collect();
    let end = dev.config().clone();
    let ends = perturbed_ends(dev.scene(), gripper, &end, &trace, step, demands);
    let exact = on_branch(dev.pose(), planned[2]);
    let distance = |p: [f64; 3]| dev.scene().pose_distance(on_branch(p, planned[2]), planned);
    let moved = |p: [f64; 3]| dev.scene().pose_distance(on_branch(p, planned[2]), exact);
    out.jaw_misplacement_mm = ends.jaw.map_or(run.error_mm, distance);
    out.pin_misplacements_mm = ends.pins.iter().map(|&p| distance(p)).collect();
    out.pin_misplacement_mm = out
        .pin_misplacements_mm
        .iter()
        .copied()
        .fold(run.error_mm, f64::max);
    let eps = demands.jaw_error_mm.max(demands.pin_error_mm);
    out.sensitivity = if eps > 0.0 {
        ends.jaw
            .iter()
            .chain(&ends.pins)
            .map(|&p| moved(p))
            .fold(0.0, f64::max)
            / eps
    } else {
        0.0
    };
    Ok((run, out))
}

/// Final poses of the close rerun with one actuator off.
struct PerturbedEnds {
    /// With the jaw ε above δ′0 (`None` with no jaw error).
    jaw: Option<[f64; 3]>,
    /// With each of the new pins ε longer and ε shorter (a jam counts where it stopped).
    pins: Vec<[f64; 3]>,
}

/// Reruns the end of the close from the traced pose at RERUN_MM above the target, once
/// with the jaw ε high and once per new pin and sign with that pin ε off.
fn perturbed_ends(
    scene: &crate::sim::Scene,
    gripper: &Gripper,
    end: &Config,
    trace: &[TracePoint],
    step: &pingrip_planner::PlanStep,
    demands: &Demands,
) -> PerturbedEnds {
    let pins = PinArray::of(gripper);
    let settings = MotionSettings::default();
    let from_jaw = step.close_to + demands.jaw_error_mm + RERUN_MM;
    // The traced pose where the jaw was last at or above the rerun's start.
    let start = trace
        .iter()
        .rev()
        .find(|p| p.jaw_before >= from_jaw)
        .or(trace.first());
    let Some(start) = start else {
        return PerturbedEnds {
            jaw: None,
            pins: Vec::new(),
        };
    };
    let rerun = |ext: Vec<f64>, jaw_error: f64| {
        let from = Config {
            jaw: start.jaw_before,
            ext: ext.clone(),
        };
        let to = Config {
            jaw: end.jaw + jaw_error,
            ext,
        };
        run_motion(
            scene,
            &pins,
            &from,
            &to,
            start.pose_before,
            &settings,
            &|| false,
        )
        .pose
    };
    let jaw = (demands.jaw_error_mm > 0.0).then(|| rerun(end.ext.clone(), demands.jaw_error_mm));
    let k = gripper.grid as i32;
    let mut ends = Vec::new();
    if demands.pin_error_mm > 0.0 {
        for p in &step.set {
            let i = (p.r * k + p.q) as usize;
            for sign in [1.0, -1.0] {
                let mut ext = end.ext.clone();
                ext[i] += sign * demands.pin_error_mm;
                ends.push(rerun(ext, 0.0));
            }
        }
    }
    PerturbedEnds { jaw, pins: ends }
}
