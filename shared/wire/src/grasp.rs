//! The part's planar pose and the (in)feasibility code, shared by the grasp, plan and
//! gripper messages.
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
