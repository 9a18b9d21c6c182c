//! What a message is: the kind every header names, below both the header and the
//! errors that report an unexpected one.

/// What a message is; stored raw in [`WireHeader::kind`](crate::WireHeader::kind).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum MessageKind {
    /// A job request on `pingrip/jobs` (part bytes + [`JobHeader`](crate::JobHeader)).
    Job = 1,
    /// A batch of [`Grasp`](crate::pipeline::Grasp)s on `pingrip/grasps`.
    GraspBatch = 2,
    /// CSR offsets (`[u32]`, one per node + 1) on `pingrip/graph`.
    GraphOffsets = 3,
    /// CSR targets (`[u32]`) on `pingrip/graph`.
    GraphTargets = 4,
    /// Node records ([`GraphNode`](crate::GraphNode)) on `pingrip/graph-nodes`.
    GraphNodes = 5,
    /// A [`PlanRequest`](crate::PlanRequest) on `pingrip/plan`.
    PlanRequest = 6,
    /// A plan reply (`[PlanStep]`) on `pingrip/plan`.
    PlanReply = 7,
    /// An execute request (`[PlanStep]`) on `pingrip/execute`.
    Execute = 8,
    /// A [`GripperState`](crate::GripperState) update.
    GripperState = 9,
    /// A [`StatusQuery`](crate::StatusQuery) on `pingrip/supervisor/status`.
    StatusQuery = 10,
    /// A status reply (`[ChildStatus]`).
    StatusReply = 11,
    /// What plans need of the graph's grasps ([`GraphGrasp`](crate::GraphGrasp)) on
    /// `pingrip/graph-grasps`.
    GraphGrasps = 12,
    /// An emergency stop on `pingrip/execute` (no steps): the actuator halts the
    /// gripper at once and runs no plan until a [`MessageKind::Resume`].
    EmergencyStop = 13,
    /// The explicit resume after an emergency stop, on `pingrip/execute` (no steps).
    Resume = 14,
}

impl MessageKind {
    /// Decodes a raw kind; `None` for a value this build does not know.
    pub fn from_raw(raw: u32) -> Option<Self> {
        use MessageKind::*;
        Some(match raw {
            1 => Job,
            2 => GraspBatch,
            3 => GraphOffsets,
            4 => GraphTargets,
            5 => GraphNodes,
            6 => PlanRequest,
            7 => PlanReply,
            8 => Execute,
            9 => GripperState,
            10 => StatusQuery,
            11 => StatusReply,
            12 => GraphGrasps,
            13 => EmergencyStop,
            14 => Resume,
            _ => return None,
        })
    }
}
