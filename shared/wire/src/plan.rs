//! Plan requests (`pingrip/plan`, request-response) and plan steps (reply payload
//! `[PlanStep]`, also the request payload of `pingrip/execute`).
use iceoryx2::prelude::ZeroCopySend;

use crate::grasp::Pose2;

/// Maximum pins one step retracts or sets (a grasp has 3 pins; one spare). Schema 2
/// cut this from 8: a step is 144 bytes instead of 240, and a plan reply is written
/// into and read from shared memory once per query.
pub const MAX_STEP_PINS: usize = 4;

/// A plan query between two nodes of a built graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::PlanRequest")]
pub struct PlanRequest {
    /// Job id of the graph to search.
    pub graph_id: u64,
    /// Start node index.
    pub from_node: u32,
    /// Goal node index.
    pub to_node: u32,
    /// 1: minimise execution time; 0: minimise the number of steps.
    pub fastest: u32,
    /// Zero.
    pub reserved: u32,
}

/// A pin by grid position (used for retraction).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::PinRef")]
pub struct PinRef {
    /// Grid column q, 0..K−1.
    pub q: i32,
    /// Grid row r, 0..K−1.
    pub r: i32,
}

/// A pin set to an absolute height level.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::PinSetting")]
pub struct PinSetting {
    /// Grid column q, 0..K−1.
    pub q: i32,
    /// Grid row r, 0..K−1.
    pub r: i32,
    /// Absolute extension in steps, 0..H−1 (0 = retracted).
    pub h: u32,
    /// Zero.
    pub reserved: u32,
}

/// One step of a regrasp plan.
#[derive(Debug, Clone, Copy, PartialEq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::PlanStep")]
pub struct PlanStep {
    /// Number of valid entries in `retract`.
    pub retract_count: u32,
    /// Number of valid entries in `set`.
    pub set_count: u32,
    /// Pins to retract first.
    pub retract: [PinRef; MAX_STEP_PINS],
    /// Pins to set afterwards.
    pub set: [PinSetting; MAX_STEP_PINS],
    /// Jaw separation to open to before the pins move (δ*′, mm).
    pub open_to: f64,
    /// Jaw separation to close to after the pins moved (δ′0, mm).
    pub close_to: f64,
    /// Part pose after the step (mm, rad; gripper frame).
    pub pose_after: Pose2,
}

impl PlanStep {
    /// The valid retract entries (clamped to the capacity).
    pub fn retracted(&self) -> &[PinRef] {
        &self.retract[..(self.retract_count as usize).min(MAX_STEP_PINS)]
    }

    /// The valid set entries (clamped to the capacity).
    pub fn settings(&self) -> &[PinSetting] {
        &self.set[..(self.set_count as usize).min(MAX_STEP_PINS)]
    }
}
