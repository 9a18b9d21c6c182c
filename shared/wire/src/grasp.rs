//! Grasp records produced by grasp-enum shards.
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

/// One contacting pin of a grasp: hex-grid coordinates, height level, touched face.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::PinContact")]
pub struct PinContact {
    /// Axial hex coordinate q.
    pub q: i32,
    /// Axial hex coordinate r.
    pub r: i32,
    /// Height level, `0..height_levels`.
    pub h: u32,
    /// Index of the part face the pin touches.
    pub face: u32,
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

/// One grasp candidate (bottom face + three pins), fixed size.
#[derive(Debug, Clone, Copy, PartialEq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::GraspRecord")]
pub struct GraspRecord {
    /// Grasp id, unique within a job.
    pub grasp_id: u32,
    /// Index of the part face resting on the bottom jaw.
    pub bottom_index: u32,
    /// The three contacting pins.
    pub pins: [PinContact; 3],
    /// Contact points in part coordinates.
    pub contacts: [[f64; 3]; 3],
    /// Jaw opening of this grasp.
    pub jaw: f64,
    /// Part pose.
    pub pose: Pose2,
    /// 1 when feasible, else 0 (see `reason`).
    pub feasible: u32,
    /// Why (in)feasible.
    pub reason: ReasonCode,
}

impl GraspRecord {
    /// Whether the grasp is feasible.
    pub fn is_feasible(&self) -> bool {
        self.feasible != 0
    }
}
