//! The path-search handler.
use std::time::Instant;

use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::server::Server;
use iceoryx2::prelude::AllocationStrategy;
use pingrip_grasp_enum::hook::Hook;
use pingrip_grasp_enum::store::JobStore;
use pingrip_runtime::{Context, Handler, HandlerResult, Ipc, Setup, Work, catalog, iox_err};
use pingrip_wire::services as names;
use pingrip_wire::{
    ErrorCode, ErrorResponse, MessageKind, PlanRequest, PlanStep, ReplyHeader, WireHeader,
};
use tracing::{debug, error, info, warn};

use crate::graphs::{self, Graphs};
use crate::{PathSearchConfig, STEPS_PER_REPLY};

/// The path-search service (see the crate docs).
#[derive(Debug)]
pub struct PathSearch {
    server: Server<Ipc, PlanRequest, WireHeader, [PlanStep], ReplyHeader>,
    wake: Notifier<Ipc>,
    graphs: Graphs,
    hook: Hook,
}

type Active =
    iceoryx2::active_request::ActiveRequest<Ipc, PlanRequest, WireHeader, [PlanStep], ReplyHeader>;

impl Handler for PathSearch {
    fn setup(setup: &mut Setup<'_>) -> HandlerResult<Self> {
        let cfg: PathSearchConfig = pingrip_grasp_enum::args::take()?;
        let server = catalog::plan(setup.node())?
            .server_builder()
            .initial_max_slice_len(STEPS_PER_REPLY)
            .allocation_strategy(AllocationStrategy::PowerOfTwo)
            .create()
            .map_err(iox_err("create plan server"))?;
        setup.wake_on(names::PLAN)?;
        let config = setup.config();
        Ok(Self {
            server,
            wake: setup.notifier(names::PLAN)?,
            graphs: Graphs::new(JobStore::open(&cfg.common.data_dir)?, cfg.max_graphs),
            hook: Hook::new(
                cfg.common.test_hook_dir.clone(),
                &config.name,
                config.instance,
            ),
        })
    }

    fn poll(&mut self, _ctx: &Context<'_>) -> HandlerResult<Work> {
        let mut work = Work::Idle;
        loop {
            let active = match self.server.receive() {
                Ok(Some(a)) => a,
                Ok(None) => break,
                Err(e) => {
                    error!(error = ?e, "receiving a plan request failed");
                    break;
                }
            };
            work = Work::Busy;
            self.hook.point("request");
            self.answer(&active);
            if let Err(e) = self.wake.notify() {
                debug!(error = ?e, "plan notify failed");
            }
        }
        Ok(work)
    }
}

impl PathSearch {
    fn answer(&mut self, active: &Active) {
        let started = Instant::now();
        let h = *active.user_header();
        let req = *active.payload();
        let job = req.graph_id;
        let result = match h.check(MessageKind::PlanRequest) {
            Err(e) => Err((ErrorResponse::from(&e).error_code(), e.to_string())),
            Ok(()) => self
                .graphs
                .get(job)
                .and_then(|l| graphs::plan(l, req.from_node, req.to_node, req.fastest != 0)),
        };
        let steps: Vec<PlanStep> = match result {
            Ok(plan) => match plan
                .steps
                .iter()
                .map(crate::steps::to_wire)
                .collect::<Option<Vec<_>>>()
            {
                Some(s) => s,
                None => {
                    return reply_error(
                        active,
                        job,
                        ErrorCode::Internal,
                        "plan step does not fit the wire format",
                    );
                }
            },
            Err((code, msg)) => {
                warn!(job, from = req.from_node, to = req.to_node, error = %msg, "plan request refused");
                return reply_error(active, job, code, &msg);
            }
        };
        let total = steps.len().div_ceil(STEPS_PER_REPLY).max(1) as u32;
        for seq in 0..total {
            let lo = (seq as usize * STEPS_PER_REPLY).min(steps.len());
            let chunk = &steps[lo..(lo + STEPS_PER_REPLY).min(steps.len())];
            let sent = active.loan_slice_uninit(chunk.len()).map(|mut r| {
                let mut header = ReplyHeader::ok(MessageKind::PlanReply, job);
                header.wire = header.wire.with_seq(seq, total);
                *r.user_header_mut() = header;
                r.write_from_fn(|i| chunk[i]).send()
            });
            match sent {
                Ok(Ok(())) => {}
                Ok(Err(e)) => return error!(job, error = ?e, "sending plan steps failed"),
                Err(e) => return error!(job, error = ?e, "loaning plan steps failed"),
            }
        }
        info!(
            job,
            from = req.from_node,
            to = req.to_node,
            steps = steps.len(),
            us = started.elapsed().as_micros() as u64,
            "plan sent"
        );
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
