//! The path-search handler. Graphs arrive as graph-build publishes them (offsets,
//! targets, nodes and grasps: [`pingrip_graph_feed::GraphFeed`]); their search index is built on a
//! worker thread, as is a graph read back from its artifact when this replica missed its
//! samples (it restarted since). Requests for a graph that is not in yet wait (parked)
//! and are answered when it is.
use std::collections::{HashMap, VecDeque};
use std::time::Instant;

use iceoryx2::port::ReceiveError;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::server::Server;
use iceoryx2::prelude::AllocationStrategy;
use pingrip_planner::{Csr, CsrError, Gripper, Plan};
use pingrip_runtime::{
    Context, Handler, HandlerResult, Hook, Ipc, Received, Setup, Work, Worker, catalog, iox_err,
    unwoken,
};
use pingrip_store::JobStore;
use pingrip_wire::services as names;
use pingrip_wire::{
    ErrorCode, ErrorResponse, GraphGrasp, GraphGraspsHeader, GraphNode, MessageKind, PlanRequest,
    PlanStep, ReplyHeader, WireHeader,
};
use pingrip_wire_convert::steps;
use tracing::{debug, error, info, warn};

use crate::PathSearchConfig;
use crate::graphs::{self, FromArtifact, Graphs, Index, Loaded, QueryError};
use pingrip_graph_feed::{GraphFeed, Table};

type Active =
    iceoryx2::active_request::ActiveRequest<Ipc, PlanRequest, WireHeader, [PlanStep], ReplyHeader>;

/// Work for the worker thread.
#[derive(Debug)]
enum Task {
    /// Index a published graph's CSR.
    Index {
        job: u64,
        offsets: Vec<u32>,
        targets: Vec<u32>,
    },
    /// Read a graph back from its artifact.
    Load(u64),
}

/// What the worker made.
#[derive(Debug)]
enum Made {
    Indexed(u64, Result<Index, CsrError>),
    Loaded(u64, Result<Box<FromArtifact>, QueryError>),
}

/// A published graph's records while its index is built.
#[derive(Debug)]
struct Records {
    nodes: Received<GraphNode>,
    grasps: Received<GraphGrasp, GraphGraspsHeader>,
    gripper: Gripper,
}

/// The path-search service (see the crate docs).
#[derive(Debug)]
pub struct PathSearch {
    server: Server<Ipc, PlanRequest, WireHeader, [PlanStep], ReplyHeader>,
    wake: Notifier<Ipc>,
    feed: GraphFeed,
    /// Published graphs whose index the worker is building (or will).
    indexing: HashMap<u64, Records>,
    graphs: Graphs,
    store: JobStore,
    /// Requests waiting for their graph.
    parked: Vec<(Active, Instant)>,
    tasks: VecDeque<Task>,
    /// The job of the worker's task.
    working: Option<u64>,
    worker: Worker<Made>,
    hook: Hook,
    /// The wire steps of a reply slice, built here and then copied into the loan in one
    /// go ([`PathSearch::reply`]).
    wire: std::cell::RefCell<Vec<PlanStep>>,
    /// Most steps in one reply slice ([`PathSearchConfig::steps_per_reply`]).
    steps_per_reply: usize,
}

impl Handler for PathSearch {
    type Config = PathSearchConfig;

    fn setup(cfg: PathSearchConfig, setup: &mut Setup<'_>) -> HandlerResult<Self> {
        let steps_per_reply = cfg.steps_per_reply.max(1);
        let node = setup.node();
        let server = catalog::plan(node)?
            .server_builder()
            // Replies are slices of at most `steps_per_reply` steps: one static segment.
            // A growable one (PowerOfTwo) made iceoryx2 walk the used-chunk lists of
            // all its possible segments at every request's end (perf: ≈ 15 % of a
            // replica's time under load).
            .initial_max_slice_len(steps_per_reply)
            .allocation_strategy(AllocationStrategy::Static)
            .create()
            .map_err(iox_err("create plan server"))?;
        let feed = GraphFeed::new(setup)?;
        setup.wake_on(names::PLAN)?;
        let config = setup.config();
        Ok(Self {
            server,
            wake: setup.notifier(names::PLAN)?,
            feed,
            indexing: HashMap::new(),
            graphs: Graphs::new(cfg.max_graphs),
            store: JobStore::open(&cfg.common.data_dir)?,
            parked: Vec::new(),
            tasks: VecDeque::new(),
            working: None,
            worker: Worker::with_waker(setup.waker()),
            hook: Hook::new(
                cfg.common.test_hook_dir.clone(),
                &config.name,
                config.instance,
            ),
            wire: std::cell::RefCell::new(Vec::with_capacity(steps_per_reply)),
            steps_per_reply,
        })
    }

    fn poll(&mut self, _ctx: &Context<'_>) -> HandlerResult<Work> {
        let mut work = Work::Idle;
        if let Some(result) = self.worker.finished() {
            work = Work::Busy;
            let job = self.working.take().unwrap_or_default();
            match result {
                Ok(made) => self.made(made),
                Err(panic) => {
                    self.indexing.remove(&job);
                    self.fail_parked(job, (ErrorCode::Internal, panic.to_string()));
                }
            }
        }
        // The graphs first: a client asks for a plan once it holds the graph, and by then
        // its samples are in this replica's queues too.
        if self.feed.receive() {
            work = Work::Busy;
        }
        while let Some((job, p)) = self.feed.take_complete() {
            work = Work::Busy;
            debug!(
                job,
                nodes = p.nodes.len(),
                shared = p.nodes.is_shared(),
                "graph received"
            );
            self.indexing.insert(
                job,
                Records {
                    nodes: p.nodes,
                    grasps: p.grasps,
                    gripper: p.gripper,
                },
            );
            self.tasks.push_back(Task::Index {
                job,
                offsets: p.offsets,
                targets: p.targets,
            });
        }
        loop {
            let active = match self.server.receive() {
                Ok(Some(a)) => a,
                Ok(None) => break,
                // Requests parked while their graph loads stay borrowed; a client with
                // more in flight than the service's active-request limit is read again
                // once they are answered. Expected, and polled every spin: no error log.
                Err(ReceiveError::ExceedsMaxBorrows) => {
                    debug!(
                        parked = self.parked.len(),
                        "request limit reached while parked"
                    );
                    break;
                }
                Err(e) => {
                    error!(error = ?e, "receiving a plan request failed");
                    break;
                }
            };
            work = Work::Busy;
            self.hook.point("request");
            self.answer(active, Instant::now());
        }
        self.load_missed();
        if !self.worker.is_busy()
            && let Some(task) = self.tasks.pop_front()
        {
            work = Work::Busy;
            self.start(task);
        }
        if matches!(work, Work::Idle) && unwoken(&self.worker) {
            // A busy worker that cannot wake the loop: poll again soon, not a period later.
            work = Work::Pending;
        }
        Ok(work)
    }
}

impl PathSearch {
    /// Queues an artifact load for each parked request whose graph is neither held nor
    /// on its way (this replica missed its samples).
    fn load_missed(&mut self) {
        for i in 0..self.parked.len() {
            let id = self.parked[i].0.payload().graph_id;
            let coming = self.graphs.contains(id)
                || self.indexing.contains_key(&id)
                || self.feed.is_arriving(id)
                || self.working == Some(id)
                || self
                    .tasks
                    .iter()
                    .any(|t| matches!(t, Task::Load(j) | Task::Index { job: j, .. } if *j == id));
            if !coming {
                self.tasks.push_back(Task::Load(id));
            }
        }
    }

    fn start(&mut self, task: Task) {
        let job = match &task {
            Task::Index { job, .. } | Task::Load(job) => *job,
        };
        let store = self.store.clone();
        self.working = Some(job);
        // At background priority: a graph goes out to its client and to path-search at
        // once, and indexing it (a transpose of every edge) on a normal thread took the
        // cores that graph-build's publish and the client's receive were still using.
        let started = self
            .worker
            .start_background("graph-index", move || match task {
                Task::Index {
                    job,
                    offsets,
                    targets,
                } => Made::Indexed(job, Csr::from_parts(offsets, targets).map(Index::new)),
                Task::Load(job) => Made::Loaded(job, graphs::load(&store, job).map(Box::new)),
            });
        if let Err(e) = started {
            self.working = None;
            self.indexing.remove(&job);
            self.fail_parked(
                job,
                (ErrorCode::Internal, format!("cannot start the worker: {e}")),
            );
        }
    }

    /// Takes in what the worker made, and answers the requests that waited for it.
    fn made(&mut self, made: Made) {
        let (job, loaded) = match made {
            Made::Indexed(job, index) => {
                let Some(r) = self.indexing.remove(&job) else {
                    return;
                };
                let loaded = index
                    .map_err(|e| (ErrorCode::Internal, format!("graph {job}: {e}")))
                    .and_then(|index| published(job, r, index));
                (job, loaded)
            }
            Made::Loaded(job, loaded) => (job, loaded.map(|a| Loaded::from(*a))),
        };
        match loaded {
            Ok(l) => {
                info!(
                    job,
                    nodes = l.index.edges.num_nodes(),
                    source = l.table.source(),
                    "graph in"
                );
                self.graphs.insert(job, l);
                for (active, started) in self.take_parked(job) {
                    self.answer(active, started);
                }
            }
            Err(e) => {
                warn!(job, error = %e.1, "graph not usable");
                self.fail_parked(job, e);
            }
        }
    }

    fn fail_parked(&mut self, job: u64, e: QueryError) {
        for (active, started) in self.take_parked(job) {
            self.reply(&active, started, Err(e.clone()));
        }
    }

    fn take_parked(&mut self, id: u64) -> Vec<(Active, Instant)> {
        let (mine, rest) = std::mem::take(&mut self.parked)
            .into_iter()
            .partition(|(a, _)| a.payload().graph_id == id);
        self.parked = rest;
        mine
    }

    /// Answers `active` now, or parks it until its graph is loaded.
    fn answer(&mut self, active: Active, started: Instant) {
        let h = *active.user_header();
        if let Err(e) = h.check(MessageKind::PlanRequest) {
            let code = ErrorResponse::from(&e).error_code();
            return self.reply(&active, started, Err((code, e.to_string())));
        }
        let req = *active.payload();
        match self.graphs.get(req.graph_id) {
            Some(l) => {
                let result = graphs::plan(l, req.from_node, req.to_node, req.fastest != 0);
                self.reply(&active, started, result);
            }
            None => self.parked.push((active, started)),
        }
    }

    /// Streams a plan (or the error) back, one loaned slice of at most
    /// `steps_per_reply` steps at a time.
    ///
    /// The wire steps are built in a local buffer and copied into the loan in one go:
    /// the loan's cache lines were last read by the client on another core, and writing
    /// the steps there field by field took a cross-core miss per line (BENCHMARKS.md,
    /// "The plan query: the floor and the p99").
    fn reply(&self, active: &Active, started: Instant, result: Result<Plan, QueryError>) {
        let req = *active.payload();
        let job = req.graph_id;
        let result = result.and_then(|plan| {
            if plan.steps.iter().all(steps::fits_wire) {
                Ok(plan)
            } else {
                Err((
                    ErrorCode::Internal,
                    "a plan step does not fit the wire format".into(),
                ))
            }
        });
        let plan = match result {
            Ok(p) => p,
            Err((code, msg)) => {
                warn!(job, from = req.from_node, to = req.to_node, error = %msg, "plan request refused");
                reply_error(active, job, code, &msg);
                self.notify();
                return;
            }
        };
        let steps = &plan.steps;
        let per = self.steps_per_reply;
        let total = steps.len().div_ceil(per).max(1) as u32;
        for seq in 0..total {
            let lo = (seq as usize * per).min(steps.len());
            let chunk = &steps[lo..(lo + per).min(steps.len())];
            let mut wire = self.wire.borrow_mut();
            wire.clear();
            wire.extend(chunk.iter().map(|s| steps::to_wire(s).unwrap_or_default()));
            let sent = active.loan_slice_uninit(chunk.len()).map(|mut r| {
                // The loan wrote `ReplyHeader::default()` (no error): set the stream header.
                r.user_header_mut().wire =
                    WireHeader::new(MessageKind::PlanReply, job).with_seq(seq, total);
                r.write_from_slice(&wire).send()
            });
            match sent {
                Ok(Ok(())) => {}
                Ok(Err(e)) => return error!(job, error = ?e, "sending plan steps failed"),
                Err(e) => return error!(job, error = ?e, "loaning plan steps failed"),
            }
        }
        self.notify();
        debug!(
            job,
            from = req.from_node,
            to = req.to_node,
            steps = steps.len(),
            us = started.elapsed().as_micros() as u64,
            "plan sent"
        );
    }

    fn notify(&self) {
        if let Err(e) = self.wake.notify() {
            debug!(error = ?e, "plan notify failed");
        }
    }
}

fn reply_error(active: &Active, job: u64, code: ErrorCode, msg: &str) {
    let sent = active.loan_slice_uninit(0).map(|mut r| {
        let mut header =
            ReplyHeader::err(MessageKind::PlanReply, job, ErrorResponse::new(code, msg));
        header.wire = header.wire.with_seq(0, 1);
        *r.user_header_mut() = header;
        r.write_from_fn(|_| PlanStep::default()).send()
    });
    if !matches!(sent, Ok(Ok(()))) {
        error!(job, "sending an error reply failed");
    }
}

/// A published graph made ready: its records checked against each other and its index.
fn published(job: u64, r: Records, index: Index) -> Result<Loaded, QueryError> {
    let table = Table::published(&index.edges, r.nodes, r.grasps)
        .map_err(|m| (ErrorCode::Internal, format!("graph {job}: {m}")))?;
    Ok(Loaded {
        table,
        gripper: r.gripper,
        index,
    })
}
