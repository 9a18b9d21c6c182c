//! The path-search handler. Graphs load on a worker thread; requests for a graph that
//! is loading wait (parked) and are answered when it is in.
use std::time::Instant;

use iceoryx2::port::ReceiveError;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::server::Server;
use iceoryx2::prelude::AllocationStrategy;
use pingrip_planner::Plan;
use pingrip_runtime::{
    Context, Handler, HandlerResult, Hook, Ipc, Setup, Work, Worker, catalog, iox_err, unwoken,
};
use pingrip_store::JobStore;
use pingrip_wire::services as names;
use pingrip_wire::{
    ErrorCode, ErrorResponse, MessageKind, PlanRequest, PlanStep, ReplyHeader, WireHeader,
};
use pingrip_wire_convert::steps;
use tracing::{debug, error, info, warn};

use crate::PathSearchConfig;
use crate::graphs::{self, Graphs, Loaded, QueryError};

type Active =
    iceoryx2::active_request::ActiveRequest<Ipc, PlanRequest, WireHeader, [PlanStep], ReplyHeader>;

/// The path-search service (see the crate docs).
#[derive(Debug)]
pub struct PathSearch {
    server: Server<Ipc, PlanRequest, WireHeader, [PlanStep], ReplyHeader>,
    wake: Notifier<Ipc>,
    graphs: Graphs,
    /// Requests waiting for their graph to load.
    parked: Vec<(Active, Instant)>,
    loading: Option<u64>,
    worker: Worker<Result<Loaded, QueryError>>,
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
        let server = catalog::plan(setup.node())?
            .server_builder()
            // Replies are slices of at most `steps_per_reply` steps: one static segment.
            // A growable one (PowerOfTwo) made iceoryx2 walk the used-chunk lists of
            // all its possible segments at every request's end (perf: ≈ 15 % of a
            // replica's time under load).
            .initial_max_slice_len(steps_per_reply)
            .allocation_strategy(AllocationStrategy::Static)
            .create()
            .map_err(iox_err("create plan server"))?;
        setup.wake_on(names::PLAN)?;
        let config = setup.config();
        Ok(Self {
            server,
            wake: setup.notifier(names::PLAN)?,
            graphs: Graphs::new(JobStore::open(&cfg.common.data_dir)?, cfg.max_graphs),
            parked: Vec::new(),
            loading: None,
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
            let id = self.loading.take().unwrap_or_default();
            let result = result.unwrap_or_else(|e| Err((ErrorCode::Internal, e.to_string())));
            match result {
                Ok(loaded) => {
                    info!(job = id, nodes = loaded.graph.num_nodes(), "graph loaded");
                    self.graphs.insert(id, loaded);
                }
                Err(e) => {
                    for (active, started) in self.take_parked(id) {
                        self.reply(&active, started, Err(e.clone()));
                    }
                }
            }
            for (active, started) in self.take_parked(id) {
                self.answer(active, started);
            }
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
        if !self.worker.is_busy()
            && let Some(id) = self.parked.first().map(|(a, _)| a.payload().graph_id)
        {
            let store = self.graphs.store().clone();
            self.loading = Some(id);
            if let Err(e) = self
                .worker
                .start("load-graph", move || graphs::load(&store, id))
            {
                self.loading = None;
                for (active, started) in self.take_parked(id) {
                    self.reply(
                        &active,
                        started,
                        Err((ErrorCode::Internal, format!("cannot start the loader: {e}"))),
                    );
                }
            }
        }
        if matches!(work, Work::Idle) && unwoken(&self.worker) {
            // A busy worker that cannot wake the loop: poll again soon, not a period later.
            work = Work::Pending;
        }
        Ok(work)
    }
}

impl PathSearch {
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
