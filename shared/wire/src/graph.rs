//! Node records of the grasp graph. The edges travel as CSR `[u32]` slices on
//! `pingrip/graph` (kind `GraphOffsets`: `node_count + 1` offsets; kind `GraphTargets`:
//! the concatenated target lists); nodes travel as `[GraphNode]` on `pingrip/graph-nodes`.
use iceoryx2::prelude::ZeroCopySend;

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
