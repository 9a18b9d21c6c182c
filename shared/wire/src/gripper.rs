//! Gripper parameters and the actuator's state record.
use iceoryx2::prelude::ZeroCopySend;

use crate::grasp::Pose2;
use crate::header::WireHeader;

/// The pin-array gripper a job is planned for: a K×K grid of pins over a bare plate,
/// lengths in millimetres and speeds in mm/s (as in `deploy/cell.toml`). The speeds set
/// the actuation time that a `fastest` plan minimises.
#[derive(Debug, Clone, Copy, PartialEq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::GripperParams")]
pub struct GripperParams {
    /// K: pins per side of the K×K grid.
    pub k: u32,
    /// H: number of discrete pin extensions, 0..H−1.
    pub height_levels: u32,
    /// Distance between neighbouring pins (mm).
    pub pitch: f64,
    /// Radius of the spherical pin tip and of the shaft (mm).
    pub pin_radius: f64,
    /// Extension per step (mm).
    pub height_step: f64,
    /// Smallest jaw separation the actuator reaches (mm).
    pub jaw_min: f64,
    /// Largest jaw separation the actuator reaches (mm).
    pub jaw_max: f64,
    /// Jaw speed (mm/s).
    pub jaw_speed: f64,
    /// Pin extension speed (mm/s).
    pub pin_speed: f64,
}

/// State of the (simulated) gripper, published by the actuator on
/// `pingrip/gripper-state` (history 1, so late joiners see the last state).
#[derive(Debug, Clone, Copy, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::GripperState")]
pub struct GripperState {
    /// Stream header (kind `GripperState`, job of the running plan or 0).
    pub wire: WireHeader,
    /// Index of the last completed plan step.
    pub step: u32,
    /// 1 while a step is executing, else 0.
    pub moving: u32,
    /// Current jaw separation (mm).
    pub jaw_opening: f64,
    /// Current part pose (mm, rad).
    pub pose: Pose2,
}
