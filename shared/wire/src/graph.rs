//! The records of a published grasp graph. The edges travel as CSR `[u32]` slices on
//! `pingrip/graph` (kind `GraphOffsets`: `node_count + 1` offsets; kind `GraphTargets`:
//! the concatenated target lists); nodes travel as `[GraphNode]` on `pingrip/graph-nodes`;
//! what a plan needs of each node's grasp travels as `[GraphGrasp]` on
//! `pingrip/graph-grasps`, with the gripper in its [`GraphGraspsHeader`]. With the three,
//! a subscriber (path-search) plans without reading the job store.
use iceoryx2::prelude::ZeroCopySend;

use crate::gripper::GripperParams;
use crate::header::WireHeader;

/// One graph node: a grasp at a pin-grid shift.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::GraphNode")]
pub struct GraphNode {
    /// Index of the grasp in the job's feasible grasps, in the unsharded order.
    pub grasp_id: u32,
    /// Grid shift along q.
    pub shift_q: i32,
    /// Grid shift along r.
    pub shift_r: i32,
    /// Zero.
    pub reserved: u32,
}

/// What a plan needs of one grasp of the graph: its bottom, its pins at the prototype
/// placement, its closed and open jaw, and the part's pose. Grid units as in the
/// planner's `Grasp`; the steps of a plan are computed from these and the gripper, and
/// a simulated gripper is placed from these and the part.
#[derive(Debug, Clone, Copy, PartialEq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::GraphGrasp")]
pub struct GraphGrasp {
    /// The three pins: grid column, row and extension (steps), normalised (min 0).
    pub pins: [[i32; 3]; 3],
    /// The grasp's bottom support (index of the part's hull facet on the plate).
    pub bottom: u32,
    /// Jaw separation δ0 with the normalised heights (grid units).
    pub delta: f64,
    /// The maximal opening δ* of its inescapable region (grid units).
    pub delta_star: f64,
    /// The part's pose at the prototype placement: x, y (grid units), θ (rad).
    pub pose: [f64; 3],
}

/// Header of a `[GraphGrasp]` slice: the stream header and the gripper the graph was
/// built for.
#[derive(Debug, Clone, Copy, PartialEq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::GraphGraspsHeader")]
pub struct GraphGraspsHeader {
    /// Kind `GraphGrasps`, the job.
    pub wire: WireHeader,
    /// The job's gripper.
    pub gripper: GripperParams,
}
