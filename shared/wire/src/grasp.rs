//! The part's planar pose, shared by the plan and gripper messages.
use iceoryx2::prelude::ZeroCopySend;

/// Planar pose of the part in the gripper frame: x, y in millimetres on the plate
/// (pin (q, r) sits at (q, r) · pitch), θ in radians about the plate normal.
#[derive(Debug, Clone, Copy, PartialEq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::Pose2")]
pub struct Pose2 {
    /// x translation (mm, along q).
    pub x: f64,
    /// y translation (mm, along r).
    pub y: f64,
    /// Rotation about the plate normal (rad).
    pub theta: f64,
}
