//! Quasi-static motion: the actuators move from one configuration to another in small
//! increments; after each one the part takes the smallest pose change that removes
//! every penetration (the QP of [`super::project`], iterated on the true gaps until
//! none is deeper than the tolerance). The part only slides and turns on the plate. The
//! motion jams when no increment, however small, can be followed: the QP is infeasible,
//! the part would have to move further than the linearization can be trusted, a pin's
//! axis meets the part, or the top plate reaches the part's top.
//!
//! **Friction.** The bottom plate may have Coulomb friction μ
//! ([`MotionSettings::friction`]). The pins are position-driven and the part's weight
//! is negligible beside their forces, so the plate's normal force N is the pins' press
//! on the part and the friction dissipates at most μ·N·|m| over a move m, measured as
//! the centroid's shift and the turn times the part's radius. The pins' work over an
//! increment is at most N·t, t the furthest any pin tip descends in it (for a jaw
//! motion every tip descends the jaw travel, and the bound is the work). So the part
//! can slide only when t ≥ μ·|m|: the increment's **drive ratio** t/|m|
//! ([`drive_ratio`]) must exceed μ. Otherwise the part sticks, the pins cannot
//! advance, and the motion stops: [`JamReason::Wedged`]. A part that slides far for a
//! little jaw travel (a shallow wedge) is the one friction stops; on a single face
//! whose normal leans α from the vertical the ratio is tan α. With μ = 0 the plate is
//! frictionless, as in the paper.

use serde::{Deserialize, Serialize};

use super::gaps::{Config, Contact, PinArray, near_contacts};
use super::project::{Projection, project};
use super::scene::Scene;

/// The motion's numerical parameters (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionSettings {
    /// Largest actuator travel per increment.
    pub step: f64,
    /// Smallest increment tried before declaring a jam.
    pub min_step: f64,
    /// Largest move of the part per QP iteration (trust region).
    pub trust: f64,
    /// Penetration accepted as contact.
    pub tolerance: f64,
    /// Pairs closer than this are constraints of the QP.
    pub near: f64,
    /// QP iterations per increment.
    pub iterations: usize,
    /// Coulomb friction coefficient of the bottom plate (0: frictionless).
    pub friction: f64,
    /// Record every increment in [`MotionOutcome::trace`].
    pub trace: bool,
    /// Shrink the increments towards the target (at most a fifth of the remaining
    /// travel), so that a trace resolves the last micrometres of a close, where the part
    /// moves fastest.
    pub refine_end: bool,
}

impl Default for MotionSettings {
    fn default() -> Self {
        MotionSettings {
            step: 0.05,
            min_step: 1e-6,
            trust: 0.25,
            tolerance: 1e-6,
            near: 1.5,
            iterations: 40,
            friction: 0.0,
            trace: false,
            refine_end: false,
        }
    }
}

/// Why a motion jammed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JamReason {
    /// No pose of the part removes every penetration (the QP is infeasible).
    Infeasible,
    /// The part cannot get out of the way fast enough: even the smallest increment
    /// needs a move beyond the trust region, or the iteration does not settle.
    Blocked,
    /// A pin's axis meets a face of the part (pushed into it by more than its radius).
    Pierced,
    /// The top plate reaches the part's highest point.
    TopPlate,
    /// The plate's friction holds the part: the pins' push cannot slide it.
    Wedged,
}

impl JamReason {
    /// A short description.
    pub fn describe(self) -> &'static str {
        match self {
            JamReason::Infeasible => "no pose of the part clears every pin (QP infeasible)",
            JamReason::Blocked => "the part cannot move out of the way of the pins",
            JamReason::Pierced => "a pin's axis meets the part",
            JamReason::TopPlate => "the top plate reaches the part",
            JamReason::Wedged => "the plate's friction holds the part against the pins",
        }
    }
}

/// How a motion ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MotionOutcome {
    /// Share of the motion done, 0..1 (1: the target was reached).
    pub progress: f64,
    /// The jam, when the target was not reached.
    pub jam: Option<JamReason>,
    /// The configuration where the motion stopped.
    pub config: Config,
    /// The part's pose there (x mm, y mm, θ rad).
    pub pose: [f64; 3],
    /// Pins touching the part there (gap within 1e-3 mm).
    pub contacts: Vec<Contact>,
    /// Every increment taken, when [`MotionSettings::trace`] is set.
    pub trace: Vec<TracePoint>,
}

/// One increment of a traced motion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TracePoint {
    /// Jaw separation before the increment (mm).
    pub jaw_before: f64,
    /// Jaw separation after it (mm).
    pub jaw: f64,
    /// The part's pose before it.
    pub pose_before: [f64; 3],
    /// The part's pose after it.
    pub pose: [f64; 3],
    /// The increment's drive ratio: the largest plate friction at which it still
    /// happens (`None`: the pins did not press the part, no friction to overcome).
    pub drive: Option<f64>,
}

/// Moves the actuators from `from` to `to` with the part starting at `pose`; `stop` is
/// polled between increments and ends the motion early (as a jam-free stop) when true.
pub fn run_motion(
    scene: &Scene,
    pins: &PinArray,
    from: &Config,
    to: &Config,
    pose: [f64; 3],
    settings: &MotionSettings,
    stop: &dyn Fn() -> bool,
) -> MotionOutcome {
    let length = from.travel(to);
    let mut s: f64 = 0.0;
    let mut pose = pose;
    let mut ds = if length > 0.0 {
        (settings.step / length).min(1.0)
    } else {
        1.0
    };
    let min_ds = if length > 0.0 {
        settings.min_step / length
    } else {
        1.0
    };
    let mut jam = None;
    let mut trace = Vec::new();
    let mut record =
        |before: &Config, after: &Config, from: [f64; 3], to: [f64; 3], drive: Option<f64>| {
            if settings.trace {
                trace.push(TracePoint {
                    jaw_before: before.jaw,
                    jaw: after.jaw,
                    pose_before: from,
                    pose: to,
                    drive,
                });
            }
        };
    // The drive ratio is needed only to trace or to apply friction.
    let wants_drive = settings.trace || settings.friction > 0.0;
    // Settle the start itself (it may already penetrate).
    let start = from.lerp(to, 0.0);
    let mut trial = pose;
    match settle(scene, pins, &start, &mut trial, settings) {
        Ok(()) => {
            // No actuator moved: nothing drove the part.
            record(&start, &start, pose, trial, None);
            pose = trial;
        }
        Err(why) => jam = Some(why),
    }
    while jam.is_none() && s < 1.0 && !stop() {
        let d = if settings.refine_end {
            ds.min((0.2 * (1.0 - s)).max(min_ds))
        } else {
            ds
        };
        let next = (s + d).min(1.0);
        let config = from.lerp(to, next);
        let mut trial = pose;
        let result = if config.jaw < scene.top {
            Err(JamReason::TopPlate)
        } else {
            let before = from.lerp(to, s);
            settle(scene, pins, &config, &mut trial, settings).and_then(|()| {
                let drive = wants_drive
                    .then(|| drive_ratio(scene, &before, &config, pose, trial))
                    .flatten();
                sticks(drive, settings).map(|()| (before, drive))
            })
        };
        match result {
            Ok((before, drive)) => {
                record(&before, &config, pose, trial, drive);
                s = next;
                pose = trial;
                ds = (ds * 2.0).min(settings.step / length.max(1e-300));
            }
            Err(why) if d <= min_ds => jam = Some(why),
            Err(_) => ds = (d / 2.0).max(min_ds),
        }
    }
    let config = from.lerp(to, s);
    let contacts = near_contacts(scene, pins, &config, pose, 1e-3).unwrap_or_default();
    MotionOutcome {
        progress: s,
        jam,
        config,
        pose,
        contacts,
        trace,
    }
}

/// [`JamReason::Wedged`] when the plate's friction holds the part against an increment
/// of drive ratio `drive`.
fn sticks(drive: Option<f64>, settings: &MotionSettings) -> Result<(), JamReason> {
    match drive {
        Some(r) if settings.friction > 0.0 && r <= settings.friction => Err(JamReason::Wedged),
        _ => Ok(()),
    }
}

/// The drive ratio of an increment from `before` to `after` that moves the part from
/// `from` to `to` (see the module docs): the furthest descent of a pin tip over the
/// part's move. `None` when the part does not move (nothing for friction to stop) or
/// no tip descends (the pins cannot push it).
pub fn drive_ratio(
    scene: &Scene,
    before: &Config,
    after: &Config,
    from: [f64; 3],
    to: [f64; 3],
) -> Option<f64> {
    let jaw = before.jaw - after.jaw;
    let descent = before
        .ext
        .iter()
        .zip(&after.ext)
        .map(|(b, a)| jaw + (a - b))
        .fold(jaw, f64::max);
    let [c0, c1] = [centroid(scene, from), centroid(scene, to)];
    let turn = (to[2] - from[2]) * scene.radius;
    let moved = ((c1[0] - c0[0]).powi(2) + (c1[1] - c0[1]).powi(2) + turn * turn).sqrt();
    (moved > 1e-12 && descent > 0.0).then(|| descent / moved)
}

/// Moves the part at `config` until no gap is below −tolerance (the QP iterated on the
/// true gaps); the reason when it cannot.
pub fn settle(
    scene: &Scene,
    pins: &PinArray,
    config: &Config,
    pose: &mut [f64; 3],
    settings: &MotionSettings,
) -> Result<(), JamReason> {
    for _ in 0..settings.iterations {
        let contacts = near_contacts(scene, pins, config, *pose, settings.near)
            .map_err(|_| JamReason::Pierced)?;
        if contacts.iter().all(|k| k.gap >= -settings.tolerance) {
            return Ok(());
        }
        let c = centroid(scene, *pose);
        match project(&contacts, c, scene.radius, Some(settings.trust)) {
            Projection::Move(d) => *pose = apply(*pose, c, d),
            Projection::Infeasible => {
                return Err(match project(&contacts, c, scene.radius, None) {
                    Projection::Infeasible => JamReason::Infeasible,
                    Projection::Move(_) => JamReason::Blocked,
                });
            }
        }
    }
    Err(JamReason::Blocked)
}

/// The part's (u, v) centroid in the gripper frame at `pose`.
pub fn centroid(scene: &Scene, pose: [f64; 3]) -> [f64; 2] {
    let p = scene.to_gripper(
        pose,
        &nalgebra::Vector3::new(scene.centroid[0], scene.centroid[1], 0.0),
    );
    [p.x, p.y]
}

/// `pose` moved by (Δc_u, Δc_v, Δθ): turned by Δθ about `c`, then shifted; exact, not
/// linearized.
pub fn apply(pose: [f64; 3], c: [f64; 2], d: [f64; 3]) -> [f64; 3] {
    let (s, co) = d[2].sin_cos();
    let (tx, ty) = (pose[0] - c[0], pose[1] - c[1]);
    [
        co * tx - s * ty + c[0] + d[0],
        s * tx + co * ty + c[1] + d[1],
        pose[2] + d[2],
    ]
}
