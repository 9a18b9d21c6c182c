//! Service names and event ids. Services never spell a name as a literal; they use
//! these constants (or the helper functions for per-instance names).
//!
//! | name | pattern | payload / header |
//! |---|---|---|
//! | [`JOBS`] | pub-sub | `[u8]` / [`JobHeader`](crate::JobHeader) |
//! | [`GRASPS`](crate::pipeline::GRASPS) | pub-sub | `[Grasp]` / [`WireHeader`](crate::WireHeader) |
//! | [`JOB_EVENTS`](crate::pipeline::JOB_EVENTS) | pub-sub | `JobEvent` / none |
//! | [`GRAPH`] | pub-sub | `[u32]` CSR offsets or targets / `WireHeader` |
//! | [`GRAPH_NODES`] | pub-sub | `[GraphNode]` / `WireHeader` |
//! | [`GRAPH_GRASPS`] | pub-sub | `[GraphGrasp]` / [`GraphGraspsHeader`](crate::GraphGraspsHeader) |
//! | [`GRAPH_READY`] | event | id [`EVENT_DATA`] once a graph is complete |
//! | [`PLAN`] | request-response | `PlanRequest` / `WireHeader` → `[PlanStep]` / `ReplyHeader` |
//! | [`EXECUTE`] | request-response | `[PlanStep]` / `WireHeader` → `GripperState` / `ReplyHeader`; with kind `EmergencyStop` or `Resume` and no steps, the actuator's commands |
//! | [`GRIPPER_STATE`] | pub-sub | `GripperState` / `WireHeader`, history 1 |
//! | [`heartbeat`]`(name, i)` | event with deadline | id [`EVENT_HEARTBEAT`] |
//! | [`SUPERVISOR_STATUS`] | request-response | `StatusQuery` / `WireHeader` → `[ChildStatus]` / `ReplyHeader` |
//! | [`STOP`] | event | id [`EVENT_STOP`], from the supervisor to all children |
//!
//! Every pub-sub and request-response service has a paired *event* service of the same
//! name: senders `notify()` with [`EVENT_DATA`] after each send so receivers can block.

/// Job requests (part bytes + job header).
pub const JOBS: &str = "pingrip/jobs";
/// CSR slices of the grasp graph.
pub const GRAPH: &str = "pingrip/graph";
/// Node records of the grasp graph.
pub const GRAPH_NODES: &str = "pingrip/graph-nodes";
/// What plans need of the graph's grasps, and the gripper.
pub const GRAPH_GRASPS: &str = "pingrip/graph-grasps";
/// Event: a graph is complete.
pub const GRAPH_READY: &str = "pingrip/graph-ready";
/// Plan queries.
pub const PLAN: &str = "pingrip/plan";
/// Plan execution on the actuator.
pub const EXECUTE: &str = "pingrip/execute";
/// Gripper state updates.
pub const GRIPPER_STATE: &str = "pingrip/gripper-state";
/// Prefix of the per-instance heartbeat event services.
pub const HEARTBEAT: &str = "pingrip/heartbeat";
/// Supervisor status queries.
pub const SUPERVISOR_STATUS: &str = "pingrip/supervisor/status";
/// Event: the supervisor asks every child to stop.
pub const STOP: &str = "pingrip/stop";

/// Event id: "data was sent" on a paired event service.
pub const EVENT_DATA: usize = 1;
/// Event id of a heartbeat.
pub const EVENT_HEARTBEAT: usize = 1;
/// Event id of a stop request on [`STOP`].
pub const EVENT_STOP: usize = 1;

/// Name of the heartbeat event service of `service` instance `instance`:
/// `pingrip/heartbeat/<service>/<instance>`.
pub fn heartbeat(service: &str, instance: u32) -> String {
    format!("{HEARTBEAT}/{service}/{instance}")
}

/// All fixed service names (not the per-instance heartbeats), for listings.
pub const ALL: &[&str] = &[
    JOBS,
    crate::pipeline::GRASPS,
    crate::pipeline::JOB_EVENTS,
    GRAPH,
    GRAPH_NODES,
    GRAPH_GRASPS,
    GRAPH_READY,
    PLAN,
    EXECUTE,
    GRIPPER_STATE,
    SUPERVISOR_STATUS,
    STOP,
];
