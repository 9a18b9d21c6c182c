//! The service catalogue: one function per pingrip service that opens it (or creates
//! it, when run without a supervisor) with its canonical types and QoS. The supervisor
//! calls them first and so owns the QoS; children call the same functions and only open.
//! See [`pingrip_wire::services`] for the table of names and types.
//!
//! **Shared memory.** Each publisher preallocates about
//! `max_subscribers × (buffer + borrowed) + loans + history` samples of its
//! `initial_max_slice_len`, so the slice services keep those small (jobs: 4 × (2 + 1) + 2
//! ≈ 14 part files per publisher). Publishers of slices pick `initial_max_slice_len`
//! and `AllocationStrategy::PowerOfTwo` (grow on demand) themselves.
//!
//! **Restarts.** The slice services have no history: a consumer that restarts misses
//! what was sent before (e.g. the graph); it must reload it (artifact) or ask again.
use std::time::Duration;

use iceoryx2::prelude::*;
use iceoryx2::service::port_factory::{event, publish_subscribe as ps, request_response as rr};
use pingrip_wire::pipeline::{GRASPS, Grasp, JOB_EVENTS, JobEvent};
use pingrip_wire::services as names;
use pingrip_wire::{
    ChildStatus, GraphGrasp, GraphGraspsHeader, GraphNode, GripperState, JobHeader, PlanRequest,
    PlanStep, ReplyHeader, StatusQuery, WireHeader,
};

use crate::{Ipc, RuntimeError, iox_err, service_name};

/// `pingrip/jobs`: part bytes with a [`JobHeader`].
pub type JobsService = ps::PortFactory<Ipc, [u8], JobHeader>;
/// `pingrip/grasps`: batches of full grasps from the grasp-enum shards.
pub type GraspsService = ps::PortFactory<Ipc, [Grasp], WireHeader>;
/// `pingrip/job-events`: progress and errors of jobs.
pub type JobEventsService = ps::PortFactory<Ipc, JobEvent, ()>;
/// `pingrip/graph`: CSR offsets/targets.
pub type GraphService = ps::PortFactory<Ipc, [u32], WireHeader>;
/// `pingrip/graph-nodes`.
pub type GraphNodesService = ps::PortFactory<Ipc, [GraphNode], WireHeader>;
/// `pingrip/graph-grasps`.
pub type GraphGraspsService = ps::PortFactory<Ipc, [GraphGrasp], GraphGraspsHeader>;
/// `pingrip/plan`.
pub type PlanService = rr::PortFactory<Ipc, PlanRequest, WireHeader, [PlanStep], ReplyHeader>;
/// `pingrip/execute`.
pub type ExecuteService = rr::PortFactory<Ipc, [PlanStep], WireHeader, GripperState, ReplyHeader>;
/// `pingrip/gripper-state`.
pub type GripperStateService = ps::PortFactory<Ipc, GripperState, WireHeader>;
/// `pingrip/supervisor/status`.
pub type StatusService = rr::PortFactory<Ipc, StatusQuery, WireHeader, [ChildStatus], ReplyHeader>;
/// Any event service (wake-ups, heartbeats, stop, graph-ready).
pub type EventService = event::PortFactory<Ipc>;

const MAX_NODES: usize = 32;

/// Samples a subscriber of `pingrip/graph`, `pingrip/graph-nodes` or
/// `pingrip/graph-grasps` may hold at once. A client reads a job's graph in place
/// (offsets and targets are two samples, the nodes one), and path-search plans on the
/// node and grasp samples it keeps, so each holds a few jobs' graphs without copying
/// them; past that they copy.
pub const GRAPH_BORROWED: usize = 8;

/// Subscribers of each graph service: the clients that wait for graphs, every
/// path-search replica and the actuator.
const GRAPH_SUBSCRIBERS: usize = 10;

fn ctx(name: &str) -> String {
    format!("open or create service `{name}`")
}

/// Opens/creates `pingrip/jobs`.
pub fn jobs(node: &Node<Ipc>) -> Result<JobsService, RuntimeError> {
    node.service_builder(&service_name(names::JOBS)?)
        .publish_subscribe::<[u8]>()
        .user_header::<JobHeader>()
        .max_publishers(4)
        .max_subscribers(4)
        .subscriber_max_buffer_size(2)
        .subscriber_max_borrowed_samples(1)
        .max_nodes(MAX_NODES)
        .open_or_create()
        .map_err(iox_err(ctx(names::JOBS)))
}

/// Queue depth of a grasps subscriber, in batches. The service has no safe
/// overflow: a publisher waits for a full queue (grasp-enum's `bounded_backpressure`).
/// A batch that is still discarded is not lost to graph-build, which then reads the
/// shard file.
pub const GRASPS_BUFFER: usize = 32;

/// Opens/creates `pingrip/grasps`.
pub fn grasps(node: &Node<Ipc>) -> Result<GraspsService, RuntimeError> {
    node.service_builder(&service_name(GRASPS)?)
        .publish_subscribe::<[Grasp]>()
        .user_header::<WireHeader>()
        .max_publishers(8)
        .max_subscribers(4)
        .subscriber_max_buffer_size(GRASPS_BUFFER)
        .subscriber_max_borrowed_samples(2)
        .enable_safe_overflow(false)
        .max_nodes(MAX_NODES)
        .open_or_create()
        .map_err(iox_err(ctx(GRASPS)))
}

/// Queue depth of a job-events subscriber.
pub const JOB_EVENTS_BUFFER: usize = 64;

/// Opens/creates `pingrip/job-events`.
pub fn job_events(node: &Node<Ipc>) -> Result<JobEventsService, RuntimeError> {
    node.service_builder(&service_name(JOB_EVENTS)?)
        .publish_subscribe::<JobEvent>()
        .max_publishers(16)
        .max_subscribers(8)
        .subscriber_max_buffer_size(JOB_EVENTS_BUFFER)
        .subscriber_max_borrowed_samples(2)
        .enable_safe_overflow(true)
        .max_nodes(MAX_NODES)
        .open_or_create()
        .map_err(iox_err(ctx(JOB_EVENTS)))
}

/// Opens/creates `pingrip/graph`.
pub fn graph(node: &Node<Ipc>) -> Result<GraphService, RuntimeError> {
    graph_part(node, names::GRAPH)
}

/// Opens/creates `pingrip/graph-nodes`.
pub fn graph_nodes(node: &Node<Ipc>) -> Result<GraphNodesService, RuntimeError> {
    graph_part(node, names::GRAPH_NODES)
}

/// Opens/creates `pingrip/graph-grasps`.
pub fn graph_grasps(node: &Node<Ipc>) -> Result<GraphGraspsService, RuntimeError> {
    graph_part(node, names::GRAPH_GRASPS)
}

/// The QoS of the services that carry a published graph: a few slices per job, kept
/// by their subscribers ([`GRAPH_BORROWED`]).
fn graph_part<T, H>(
    node: &Node<Ipc>,
    name: &str,
) -> Result<ps::PortFactory<Ipc, [T], H>, RuntimeError>
where
    T: ZeroCopySend + std::fmt::Debug + 'static,
    H: ZeroCopySend + std::fmt::Debug + 'static,
{
    node.service_builder(&service_name(name)?)
        .publish_subscribe::<[T]>()
        .user_header::<H>()
        .max_publishers(2)
        .max_subscribers(GRAPH_SUBSCRIBERS)
        .subscriber_max_buffer_size(2)
        .subscriber_max_borrowed_samples(GRAPH_BORROWED)
        .max_nodes(MAX_NODES)
        .open_or_create()
        .map_err(iox_err(ctx(name)))
}

/// Opens/creates `pingrip/plan`.
pub fn plan(node: &Node<Ipc>) -> Result<PlanService, RuntimeError> {
    node.service_builder(&service_name(names::PLAN)?)
        .request_response::<PlanRequest, [PlanStep]>()
        .request_user_header::<WireHeader>()
        .response_user_header::<ReplyHeader>()
        .max_servers(4)
        .max_clients(16)
        .max_active_requests_per_client(4)
        .max_response_buffer_size(4)
        .max_nodes(MAX_NODES)
        .open_or_create()
        .map_err(iox_err(ctx(names::PLAN)))
}

/// Opens/creates `pingrip/execute`.
pub fn execute(node: &Node<Ipc>) -> Result<ExecuteService, RuntimeError> {
    node.service_builder(&service_name(names::EXECUTE)?)
        .request_response::<[PlanStep], GripperState>()
        .request_user_header::<WireHeader>()
        .response_user_header::<ReplyHeader>()
        .max_servers(2)
        .max_clients(8)
        .max_active_requests_per_client(2)
        .max_response_buffer_size(16)
        .max_nodes(MAX_NODES)
        .open_or_create()
        .map_err(iox_err(ctx(names::EXECUTE)))
}

/// Opens/creates `pingrip/gripper-state` (history 1).
pub fn gripper_state(node: &Node<Ipc>) -> Result<GripperStateService, RuntimeError> {
    node.service_builder(&service_name(names::GRIPPER_STATE)?)
        .publish_subscribe::<GripperState>()
        .user_header::<WireHeader>()
        .history_size(1)
        .max_publishers(2)
        .max_subscribers(8)
        .subscriber_max_buffer_size(4)
        .max_nodes(MAX_NODES)
        .open_or_create()
        .map_err(iox_err(ctx(names::GRIPPER_STATE)))
}

/// Opens/creates `pingrip/supervisor/status`.
pub fn status(node: &Node<Ipc>) -> Result<StatusService, RuntimeError> {
    node.service_builder(&service_name(names::SUPERVISOR_STATUS)?)
        .request_response::<StatusQuery, [ChildStatus]>()
        .request_user_header::<WireHeader>()
        .response_user_header::<ReplyHeader>()
        .max_servers(2)
        .max_clients(8)
        .max_active_requests_per_client(2)
        .max_response_buffer_size(2)
        .max_nodes(MAX_NODES)
        .open_or_create()
        .map_err(iox_err(ctx(names::SUPERVISOR_STATUS)))
}

/// Opens/creates the event service named `name` (the wake-up pair of a data service,
/// or `pingrip/graph-ready`, `pingrip/stop`).
pub fn event(node: &Node<Ipc>, name: &str) -> Result<EventService, RuntimeError> {
    node.service_builder(&service_name(name)?)
        .event()
        .max_listeners(16)
        .max_notifiers(16)
        .max_nodes(MAX_NODES)
        .open_or_create()
        .map_err(iox_err(ctx(name)))
}

/// Opens/creates the heartbeat event service of `service` instance `instance`.
/// `deadline` is set only by the creator (the supervisor); children pass `None`.
/// No notifier-dead event: the supervisor sees exits through `try_wait`, and iceoryx2
/// would warn when it cannot deliver that event to a listener whose deadline was missed.
pub fn heartbeat(
    node: &Node<Ipc>,
    service: &str,
    instance: u32,
    deadline: Option<Duration>,
) -> Result<EventService, RuntimeError> {
    let name = names::heartbeat(service, instance);
    let mut b = node
        .service_builder(&service_name(&name)?)
        .event()
        .max_listeners(4)
        .max_notifiers(4)
        .max_nodes(MAX_NODES);
    if let Some(d) = deadline {
        b = b.deadline(d);
    }
    b.open_or_create().map_err(iox_err(ctx(&name)))
}

/// Every catalogue service, held open. The supervisor creates this before spawning
/// children, so it is the QoS owner and the services outlive child restarts.
#[derive(Debug)]
pub struct Catalog {
    /// `pingrip/jobs`.
    pub jobs: JobsService,
    /// `pingrip/grasps`.
    pub grasps: GraspsService,
    /// `pingrip/job-events`.
    pub job_events: JobEventsService,
    /// `pingrip/graph`.
    pub graph: GraphService,
    /// `pingrip/graph-nodes`.
    pub graph_nodes: GraphNodesService,
    /// `pingrip/graph-grasps`.
    pub graph_grasps: GraphGraspsService,
    /// `pingrip/plan`.
    pub plan: PlanService,
    /// `pingrip/execute`.
    pub execute: ExecuteService,
    /// `pingrip/gripper-state`.
    pub gripper_state: GripperStateService,
    /// `pingrip/supervisor/status`.
    pub status: StatusService,
    /// Paired wake-up event services and `graph-ready`, `stop`.
    pub events: Vec<EventService>,
}

impl Catalog {
    /// Opens or creates every fixed service and its wake-up event service.
    pub fn open_or_create(node: &Node<Ipc>) -> Result<Self, RuntimeError> {
        let mut events = Vec::new();
        for name in [
            names::JOBS,
            GRASPS,
            JOB_EVENTS,
            names::GRAPH,
            names::GRAPH_NODES,
            names::GRAPH_GRASPS,
            names::GRAPH_READY,
            names::PLAN,
            names::EXECUTE,
            names::GRIPPER_STATE,
            names::SUPERVISOR_STATUS,
            names::STOP,
        ] {
            events.push(event(node, name)?);
        }
        Ok(Self {
            jobs: jobs(node)?,
            grasps: grasps(node)?,
            job_events: job_events(node)?,
            graph: graph(node)?,
            graph_nodes: graph_nodes(node)?,
            graph_grasps: graph_grasps(node)?,
            plan: plan(node)?,
            execute: execute(node)?,
            gripper_state: gripper_state(node)?,
            status: status(node)?,
            events,
        })
    }
}
