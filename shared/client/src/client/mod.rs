//! The client of a running cell: jobs, graph, plans, execution, status.
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use iceoryx2::config::Config;
use iceoryx2::port::client::Client as IoxClient;
use iceoryx2::port::listener::Listener;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;
use pingrip_planner::Gripper;
use pingrip_runtime::{Ipc, catalog, create_node, iox_err};
use pingrip_wire::pipeline::{GRASPS, Grasp, JOB_EVENTS, JobEvent, JobPhase};
use pingrip_wire::services as names;
use pingrip_wire::{
    ChildStatus, GraphNode, GripperState, JobHeader, MessageKind, PartFormat, PlanRequest,
    PlanStep, ReplyHeader, WireHeader, child_name,
};
use pingrip_wire_convert::params_from_gripper;

use crate::error::{ClientError, ClientResult};

mod requests;

pub use pingrip_runtime::{Leases, Received};

pub use requests::NOTIFY_AFTER;

/// A job's progress, as reported to [`Client::wait_graph`]'s callback.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// The job.
    pub job: u64,
    /// What happened.
    pub phase: JobPhase,
    /// Reporting shard (grasp-enum phases).
    pub shard: u32,
    /// Phase-dependent count (grasps of a shard, shards held, nodes).
    pub count: u32,
    /// Phase-dependent total (shards, edges).
    pub total: u32,
    /// Time since the job was submitted.
    pub elapsed: Duration,
}

/// The result of a job: every grasp (merged shards) and the graph.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct JobResult {
    /// The job id (= graph id).
    pub job: u64,
    /// Every grasp the shards published (the feasible ones), in the unsharded order.
    pub grasps: Vec<Grasp>,
    /// Whether every batch of every shard arrived (else `grasps` is partial; always
    /// false for a client connected without [`ConnectOptions::grasps`]).
    pub grasps_complete: bool,
    /// Number of feasible grasps the shards reported (their `ShardDone` events),
    /// received or not.
    pub grasp_count: u64,
    /// Every grasp the shards found, feasible or not.
    pub grasps_found: u64,
    /// The infeasible ones by reason, in the order of
    /// [`INFEASIBLE_REASONS`](pingrip_wire::pipeline::INFEASIBLE_REASONS).
    pub infeasible: [u64; 3],
    /// CSR offsets (`nodes + 1`), read in shared memory (see [`Received`]).
    pub offsets: Received<u32>,
    /// CSR targets, read in shared memory.
    pub targets: Received<u32>,
    /// Graph nodes, read in shared memory.
    pub nodes: Received<GraphNode>,
}

/// What a job submission is.
#[derive(Debug, Clone)]
pub struct JobSpec<'a> {
    /// Part name (logs).
    pub name: &'a str,
    /// The part file's bytes.
    pub bytes: &'a [u8],
    /// Its format.
    pub format: PartFormat,
    /// The gripper to plan for.
    pub gripper: &'a Gripper,
}

/// What a [`Client`] subscribes to besides job events, graphs, plans and execution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ConnectOptions {
    /// Receive every grasp batch of a job ([`JobResult::grasps`]). The batches of the
    /// tetrahedron are ≈ 2 MB: a client that only needs the graph (the demo, plan
    /// and execute) leaves them to graph-build and spares the cell the copy.
    pub grasps: bool,
}

impl Default for ConnectOptions {
    fn default() -> Self {
        Self { grasps: true }
    }
}

#[derive(Debug, Default)]
struct Collected {
    events: Vec<JobEvent>,
    batches: BTreeMap<(u32, u32), Vec<Grasp>>,
    batch_totals: BTreeMap<u32, u32>,
    shard_count: u32,
    offsets: Option<Received<u32>>,
    targets: Option<Received<u32>>,
    nodes: Option<Received<GraphNode>>,
}

type GraspsSubscriber = Subscriber<Ipc, [Grasp], WireHeader>;

/// A connection to a cell's services. Not `Send` (iceoryx2 ports).
#[derive(Debug)]
pub struct Client {
    cfg: Config,
    _node: Node<Ipc>,
    jobs: Publisher<Ipc, [u8], JobHeader>,
    jobs_wake: Notifier<Ipc>,
    events: Subscriber<Ipc, JobEvent, ()>,
    events_wake: Listener<Ipc>,
    /// `None` without [`ConnectOptions::grasps`].
    details: Option<(GraspsSubscriber, Listener<Ipc>)>,
    graph: Subscriber<Ipc, [u32], WireHeader>,
    graph_nodes: Subscriber<Ipc, [GraphNode], WireHeader>,
    /// Graph and node samples held in results and collected jobs.
    graph_leases: Leases,
    node_leases: Leases,
    other_wakes: Vec<Listener<Ipc>>,
    plan: IoxClient<Ipc, PlanRequest, WireHeader, [PlanStep], ReplyHeader>,
    plan_notify: Notifier<Ipc>,
    plan_wake: Listener<Ipc>,
    exec: IoxClient<Ipc, [PlanStep], WireHeader, GripperState, ReplyHeader>,
    exec_notify: Notifier<Ipc>,
    exec_wake: Listener<Ipc>,
    collected: HashMap<u64, Collected>,
    /// Spin budget of plan queries before blocking.
    pub spin_budget: Duration,
}

fn listener(node: &Node<Ipc>, name: &str) -> ClientResult<Listener<Ipc>> {
    Ok(catalog::event(node, name)?
        .listener_builder()
        .create()
        .map_err(iox_err(format!("create listener on `{name}`")))?)
}

fn notifier(node: &Node<Ipc>, name: &str) -> ClientResult<Notifier<Ipc>> {
    Ok(catalog::event(node, name)?
        .notifier_builder()
        .default_event_id(EventId::new(names::EVENT_DATA))
        .create()
        .map_err(iox_err(format!("create notifier on `{name}`")))?)
}

fn drain(l: &Listener<Ipc>) {
    let _ = l.try_wait(|_| {});
}

/// How long [`Client::submit`] waits for every shard's acceptance before it sends the
/// job again.
pub const RESUBMIT_AFTER: Duration = Duration::from_secs(2);

/// A fresh job id: unique per process and time, never 0.
pub fn new_job_id() -> u64 {
    static N: AtomicU64 = AtomicU64::new(1);
    let t = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_micros() as u64)
        .unwrap_or(0);
    ((t << 12) ^ (u64::from(std::process::id()) << 44) ^ N.fetch_add(1, Ordering::Relaxed)).max(1)
}

impl Client {
    /// Connects to the cell of the iceoryx2 domain `cfg` (the cell's
    /// `iceoryx_settings().to_config()`).
    pub fn connect(cfg: &Config) -> ClientResult<Self> {
        Self::connect_with(cfg, ConnectOptions::default())
    }

    /// [`Client::connect`] with `opts`.
    pub fn connect_with(cfg: &Config, opts: ConnectOptions) -> ClientResult<Self> {
        static N: AtomicU64 = AtomicU64::new(0);
        let node = create_node(
            &format!(
                "pingrip-client-{}-{}",
                std::process::id(),
                N.fetch_add(1, Ordering::Relaxed)
            ),
            cfg,
        )?;
        let jobs = catalog::jobs(&node)?
            .publisher_builder()
            .initial_max_slice_len(64 << 10)
            .allocation_strategy(AllocationStrategy::PowerOfTwo)
            .create()
            .map_err(iox_err("create jobs publisher"))?;
        let events = catalog::job_events(&node)?
            .subscriber_builder()
            .buffer_size(catalog::JOB_EVENTS_BUFFER)
            .create()
            .map_err(iox_err("create job-events subscriber"))?;
        let details = if opts.grasps {
            let sub = catalog::grasps(&node)?
                .subscriber_builder()
                .buffer_size(catalog::GRASPS_BUFFER)
                .create()
                .map_err(iox_err("create grasps subscriber"))?;
            Some((sub, listener(&node, GRASPS)?))
        } else {
            None
        };
        let graph = catalog::graph(&node)?
            .subscriber_builder()
            .create()
            .map_err(iox_err("create graph subscriber"))?;
        let graph_nodes = catalog::graph_nodes(&node)?
            .subscriber_builder()
            .create()
            .map_err(iox_err("create graph-nodes subscriber"))?;
        let plan = catalog::plan(&node)?
            .client_builder()
            .create()
            .map_err(iox_err("create plan client"))?;
        let exec = catalog::execute(&node)?
            .client_builder()
            .initial_max_slice_len(64)
            .allocation_strategy(AllocationStrategy::PowerOfTwo)
            .create()
            .map_err(iox_err("create execute client"))?;
        let other_wakes = vec![
            listener(&node, names::GRAPH)?,
            listener(&node, names::GRAPH_NODES)?,
            listener(&node, names::GRAPH_READY)?,
        ];
        Ok(Self {
            cfg: cfg.clone(),
            jobs_wake: notifier(&node, names::JOBS)?,
            events_wake: listener(&node, JOB_EVENTS)?,
            plan_notify: notifier(&node, names::PLAN)?,
            plan_wake: listener(&node, names::PLAN)?,
            exec_notify: notifier(&node, names::EXECUTE)?,
            exec_wake: listener(&node, names::EXECUTE)?,
            jobs,
            events,
            details,
            graph,
            graph_nodes,
            graph_leases: Leases::new(catalog::GRAPH_BORROWED - 1),
            node_leases: Leases::new(catalog::GRAPH_BORROWED - 1),
            other_wakes,
            plan,
            exec,
            collected: HashMap::new(),
            spin_budget: Duration::from_micros(200),
            _node: node,
        })
    }

    /// Publishes a job with a raw header (tests use it to send malformed headers);
    /// returns its job id. Prefer [`Client::submit`].
    pub fn submit_raw(&mut self, header: JobHeader, bytes: &[u8]) -> ClientResult<u64> {
        let job = header.wire.job_id;
        self.collected.entry(job).or_default();
        let mut s = self
            .jobs
            .loan_slice_uninit(bytes.len())
            .map_err(iox_err(format!("loan a job of {} bytes", bytes.len())))?;
        *s.user_header_mut() = header;
        s.write_from_slice(bytes)
            .send()
            .map_err(iox_err("send the job"))?;
        self.jobs_wake.notify().map_err(iox_err("notify the job"))?;
        Ok(job)
    }

    /// The header [`Client::submit`] sends.
    pub fn job_header(job: u64, spec: &JobSpec<'_>) -> JobHeader {
        JobHeader {
            wire: WireHeader::new(MessageKind::Job, job),
            part_format: spec.format as u32,
            reserved: 0,
            gripper: params_from_gripper(spec.gripper),
            part_name: child_name(spec.name),
        }
    }

    /// Submits a job and waits until every grasp-enum shard accepted it (so it is in the
    /// job store and survives restarts), or one refused it. Returns the job id.
    ///
    /// A shard that was restarting when the job went out never saw it (the jobs service
    /// keeps no history), so the job is sent again every [`RESUBMIT_AFTER`] until all
    /// shards accepted; shards that already have it ignore the repeat.
    pub fn submit(&mut self, spec: &JobSpec<'_>, timeout: Duration) -> ClientResult<u64> {
        let job = new_job_id();
        let header = Self::job_header(job, spec);
        let start = Instant::now();
        loop {
            self.submit_raw(header, spec.bytes)?;
            let left = timeout.saturating_sub(start.elapsed());
            match self.wait_accepted(job, left.min(RESUBMIT_AFTER)) {
                Err(ClientError::Timeout { .. }) if start.elapsed() < timeout => {
                    tracing::debug!(
                        job,
                        "not every shard accepted the job yet; sending it again"
                    );
                }
                Err(ClientError::Timeout { .. }) => {
                    return Err(ClientError::Timeout {
                        what: format!("acceptance of job {job}"),
                        timeout,
                    });
                }
                Err(e) => {
                    self.collected.remove(&job);
                    return Err(e);
                }
                Ok(()) => return Ok(job),
            }
        }
    }

    /// Cancels `job`: every grasp-enum shard stops it (a running enumeration within a
    /// heartbeat), drops its share and marks it cancelled in the job store, so it is
    /// never resumed. Returns how many shards were working on it. A job that is not in
    /// the store, or whose graph is already published, is an error naming why.
    pub fn cancel(&mut self, job: u64, timeout: Duration) -> ClientResult<u32> {
        let mut header = JobHeader {
            wire: WireHeader::new(MessageKind::Job, job),
            part_format: PartFormat::Obj as u32,
            reserved: 0,
            gripper: Default::default(),
            part_name: child_name("cancel"),
        };
        header.wire.flags |= pingrip_wire::flags::CANCELLED;
        self.pump();
        let seen = self.collected.get(&job).map_or(0, |c| c.events.len());
        self.submit_raw(header, &[])?;
        let start = Instant::now();
        loop {
            self.pump();
            let c = self.collected.entry(job).or_default();
            let (mut answered, mut running, mut count) = (BTreeSet::new(), 0, 0);
            let mut cancelled = 0;
            let mut refusal = None;
            for e in &c.events[seen.min(c.events.len())..] {
                match e.check() {
                    Ok(JobPhase::Cancelled) => {
                        answered.insert(e.wire.shard);
                        cancelled += 1;
                        running += e.count;
                        count = e.wire.shard_count;
                    }
                    Ok(JobPhase::Failed) => {
                        answered.insert(e.wire.shard);
                        count = e.wire.shard_count;
                        refusal.get_or_insert(e.error);
                    }
                    _ => {}
                }
            }
            if count > 0 && answered.len() as u32 >= count {
                return match refusal {
                    // Every shard refused: not in the store, or finished.
                    Some(err) if cancelled == 0 => {
                        let e = err
                            .to_result()
                            .err()
                            .unwrap_or(pingrip_wire::WireError::Remote {
                                code: pingrip_wire::ErrorCode::Internal,
                                message: "cancel refused".into(),
                            });
                        Err(ClientError::from_wire("grasp-enum", e))
                    }
                    _ => Ok(running),
                };
            }
            if start.elapsed() > timeout {
                return Err(ClientError::Timeout {
                    what: format!("cancel of job {job}"),
                    timeout,
                });
            }
            self.wait_job_traffic();
        }
    }

    /// Waits until every shard accepted `job` or one refused it.
    pub fn wait_accepted(&mut self, job: u64, timeout: Duration) -> ClientResult<()> {
        let start = Instant::now();
        loop {
            self.pump();
            let c = self.collected.entry(job).or_default();
            let mut accepted = BTreeSet::new();
            let mut count = 0;
            for e in &c.events {
                match e.check() {
                    Ok(JobPhase::Failed) => {
                        return Err(ClientError::from_wire(
                            "grasp-enum",
                            e.error
                                .to_result()
                                .err()
                                .unwrap_or(pingrip_wire::WireError::Remote {
                                    code: pingrip_wire::ErrorCode::Internal,
                                    message: "job failed".into(),
                                }),
                        ));
                    }
                    Ok(JobPhase::Accepted) => {
                        accepted.insert(e.wire.shard);
                        count = e.wire.shard_count;
                    }
                    _ => {}
                }
            }
            if count > 0 && accepted.len() as u32 >= count {
                return Ok(());
            }
            if start.elapsed() > timeout {
                return Err(ClientError::Timeout {
                    what: format!("acceptance of job {job}"),
                    timeout,
                });
            }
            self.wait_job_traffic();
        }
    }

    /// Blocks until any job service (events, grasp batches if received, graph) is
    /// notified, at most 5 ms. Waking on the batches too keeps this subscriber's queue
    /// drained, so a shard never waits on the client's backpressure.
    fn wait_job_traffic(&self) {
        let mut all = Vec::with_capacity(2 + self.other_wakes.len());
        all.push(&self.events_wake);
        if let Some((_, l)) = &self.details {
            all.push(l);
        }
        all.extend(self.other_wakes.iter());
        pingrip_runtime::wait_any(&all, Duration::from_millis(5));
    }

    /// Receives everything pending on the job services.
    fn pump(&mut self) {
        drain(&self.events_wake);
        if let Some((_, l)) = &self.details {
            drain(l);
        }
        for l in &self.other_wakes {
            drain(l);
        }
        while let Ok(Some(e)) = self.events.receive() {
            let e = *e.payload();
            if let Some(c) = self.collected.get_mut(&e.wire.job_id) {
                c.events.push(e);
            }
        }
        while let Some(Ok(Some(s))) = self.details.as_ref().map(|(d, _)| d.receive()) {
            let h = *s.user_header();
            if h.check(MessageKind::GraspBatch).is_err() {
                continue;
            }
            if let Some(c) = self.collected.get_mut(&h.job_id) {
                c.shard_count = h.shard_count;
                if h.is_last() {
                    c.batch_totals.insert(h.shard, h.seq + 1);
                }
                c.batches
                    .entry((h.shard, h.seq))
                    .or_insert_with(|| s.payload().to_vec());
            }
        }
        while let Ok(Some(s)) = self.graph.receive() {
            let h = *s.user_header();
            if let Some(c) = self.collected.get_mut(&h.job_id) {
                match h.message_kind() {
                    Some(MessageKind::GraphOffsets) => c.offsets = Some(self.graph_leases.keep(s)),
                    Some(MessageKind::GraphTargets) => c.targets = Some(self.graph_leases.keep(s)),
                    _ => {}
                }
            }
        }
        while let Ok(Some(s)) = self.graph_nodes.receive() {
            let h = *s.user_header();
            if h.check(MessageKind::GraphNodes).is_ok()
                && let Some(c) = self.collected.get_mut(&h.job_id)
            {
                c.nodes = Some(self.node_leases.keep(s));
            }
        }
    }

    /// Waits for the graph of `job`, calling `progress` for every job event.
    pub fn wait_graph(
        &mut self,
        job: u64,
        timeout: Duration,
        mut progress: impl FnMut(&Progress),
    ) -> ClientResult<JobResult> {
        let start = Instant::now();
        let mut seen = 0;
        loop {
            self.pump();
            let c = self.collected.entry(job).or_default();
            let mut ready = false;
            for e in &c.events[seen..] {
                let Ok(phase) = e.check() else { continue };
                progress(&Progress {
                    job,
                    phase,
                    shard: e.wire.shard,
                    count: e.count,
                    total: e.total,
                    elapsed: start.elapsed(),
                });
                match phase {
                    JobPhase::Failed => {
                        let err =
                            e.error
                                .to_result()
                                .err()
                                .unwrap_or(pingrip_wire::WireError::Remote {
                                    code: pingrip_wire::ErrorCode::Internal,
                                    message: "job failed".into(),
                                });
                        return Err(ClientError::from_wire("pipeline", err));
                    }
                    JobPhase::Ready => ready = true,
                    JobPhase::Cancelled => return Err(ClientError::Cancelled { job }),
                    _ => {}
                }
            }
            seen = c.events.len();
            if ready && c.offsets.is_some() && c.targets.is_some() && c.nodes.is_some() {
                let c = self.collected.remove(&job).unwrap_or_default();
                return Ok(assemble(job, c));
            }
            if start.elapsed() > timeout {
                return Err(ClientError::Timeout {
                    what: format!("graph of job {job}"),
                    timeout,
                });
            }
            self.wait_job_traffic();
        }
    }

    /// The supervisor's table of children.
    pub fn status(&self, timeout: Duration) -> ClientResult<Vec<ChildStatus>> {
        Ok(pingrip_runtime::query_status(&self.cfg, timeout)?)
    }
}

fn assemble(job: u64, c: Collected) -> JobResult {
    let complete = c.shard_count > 0
        && (0..c.shard_count).all(|s| {
            c.batch_totals
                .get(&s)
                .is_some_and(|t| (0..*t).all(|q| c.batches.contains_key(&(s, q))))
        });
    let mut done = BTreeMap::new();
    for e in &c.events {
        if matches!(e.check(), Ok(JobPhase::ShardDone)) {
            done.insert(e.wire.shard, (e.count, e.found, e.infeasible));
        }
    }
    let mut infeasible = [0u64; 3];
    for (_, _, by) in done.values() {
        for (sum, n) in infeasible.iter_mut().zip(by) {
            *sum += u64::from(*n);
        }
    }
    let mut grasps: Vec<Grasp> = c.batches.into_values().flatten().collect();
    grasps.sort_by_key(|g| g.quadruple);
    JobResult {
        job,
        grasps,
        grasps_complete: complete,
        grasp_count: done.values().map(|d| u64::from(d.0)).sum(),
        grasps_found: done.values().map(|d| u64::from(d.1)).sum(),
        infeasible,
        offsets: c.offsets.unwrap_or_default(),
        targets: c.targets.unwrap_or_default(),
        nodes: c.nodes.unwrap_or_default(),
    }
}
