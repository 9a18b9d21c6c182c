//! The part's planar pose and the (in)feasibility code, shared by the grasp, plan and
//! gripper messages.
use iceoryx2::prelude::ZeroCopySend;

/// Planar pose of the part relative to the gripper (metres, radians).
#[derive(Debug, Clone, Copy, PartialEq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::Pose2")]
pub struct Pose2 {
    /// x translation.
    pub x: f64,
    /// y translation.
    pub y: f64,
    /// Rotation about the jaw normal.
    pub theta: f64,
}

/// Why a grasp candidate is (in)feasible.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::ReasonCode")]
pub enum ReasonCode {
    /// Feasible.
    #[default]
    Feasible,
    /// Pins or jaws intersect the part.
    Collision,
    /// Required jaw opening outside `[jaw_min, jaw_max]`.
    JawOutOfRange,
    /// A pin height outside the available levels.
    HeightOutOfRange,
    /// Force closure fails.
    NotForceClosure,
    /// The contact solver did not converge.
    SolverFailed,
    /// Other reason; see the service log.
    Other,
}
