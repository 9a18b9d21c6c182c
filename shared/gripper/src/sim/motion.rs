//! Quasi-static motion: the actuators move from one configuration to another in small
//! increments; after each one the part takes the smallest pose change that removes
//! every penetration (the QP of [`super::project`], iterated on the true gaps until
//! none is deeper than the tolerance). The plate is frictionless and the part only
//! slides and turns on it. The motion jams when no increment, however small, can be
//! followed: the QP is infeasible, the part would have to move further than the
//! linearization can be trusted, a pin's axis meets the part, or the top plate reaches
//! the part's top.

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
}

impl JamReason {
    /// A short description.
    pub fn describe(self) -> &'static str {
        match self {
            JamReason::Infeasible => "no pose of the part clears every pin (QP infeasible)",
            JamReason::Blocked => "the part cannot move out of the way of the pins",
            JamReason::Pierced => "a pin's axis meets the part",
            JamReason::TopPlate => "the top plate reaches the part",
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
    let mut s = 0.0;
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
    // Settle the start itself (it may already penetrate).
    if let Err(why) = settle(scene, pins, &from.lerp(to, 0.0), &mut pose, settings) {
        jam = Some(why);
    }
    while jam.is_none() && s < 1.0 && !stop() {
        let next = (s + ds).min(1.0);
        let config = from.lerp(to, next);
        let mut trial = pose;
        let result = if config.jaw < scene.top {
            Err(JamReason::TopPlate)
        } else {
            settle(scene, pins, &config, &mut trial, settings)
        };
        match result {
            Ok(()) => {
                s = next;
                pose = trial;
                ds = (ds * 2.0).min(settings.step / length.max(1e-300));
            }
            Err(why) if ds <= min_ds => jam = Some(why),
            Err(_) => ds = (ds / 2.0).max(min_ds),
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
    }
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
