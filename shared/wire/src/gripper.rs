//! Gripper parameters and the actuator's state record.
use iceoryx2::prelude::ZeroCopySend;

use crate::grasp::Pose2;
use crate::header::WireHeader;

/// Geometry of the pin-array gripper (lengths in metres).
#[derive(Debug, Clone, Copy, PartialEq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::GripperParams")]
pub struct GripperParams {
    /// K: pins per row of a jaw's hexagonal array.
    pub k: u32,
    /// Number of discrete pin height levels.
    pub height_levels: u32,
    /// Distance between neighbouring pins.
    pub pitch: f64,
    /// Pin radius.
    pub pin_radius: f64,
    /// Height difference between two levels.
    pub height_step: f64,
    /// Smallest jaw opening.
    pub jaw_min: f64,
    /// Largest jaw opening.
    pub jaw_max: f64,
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
    /// Current jaw opening.
    pub jaw_opening: f64,
    /// Current part pose.
    pub pose: Pose2,
}
