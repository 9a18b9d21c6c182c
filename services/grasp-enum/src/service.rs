//! The grasp-enum handler: accept jobs, enumerate this instance's shard, publish it.
use std::collections::VecDeque;
use std::time::Instant;

use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::AllocationStrategy;
use pingrip_geometry::mesh::{LoadOptions, MeshFormat, parse_part};
use pingrip_planner::grasp::enumerate::enumerate;
use pingrip_planner::{EnumerateOptions, Grasp, PreparedPart, Pruning};
use pingrip_runtime::{Context, Handler, HandlerResult, Ipc, Setup, Work, catalog, iox_err};
use pingrip_wire::pipeline::{GraspDetail, JobEvent, JobPhase};
use pingrip_wire::services as names;
use pingrip_wire::{ErrorCode, ErrorResponse, JobHeader, MessageKind, PartFormat, WireHeader};
use tracing::{debug, error, info, warn};

use crate::GraspEnumConfig;
use crate::convert::{gripper_from_params, to_detail};
use crate::hook::Hook;
use crate::ports::{self, JobEventSender};
use crate::store::{JobMeta, JobStore};
use crate::worker::Worker;

/// The grasp-enum service (see the crate docs).
#[derive(Debug)]
pub struct GraspEnum {
    cfg: GraspEnumConfig,
    shard: u32,
    shards: u32,
    store: JobStore,
    jobs: Subscriber<Ipc, [u8], JobHeader>,
    batches: Publisher<Ipc, [GraspDetail], WireHeader>,
    batches_wake: Notifier<Ipc>,
    events: JobEventSender,
    queue: VecDeque<u64>,
    worker: Worker<Result<Computed, String>>,
    current: Option<u64>,
    hook: Hook,
}

/// A shard computed (or reloaded) by the worker.
#[derive(Debug)]
struct Computed {
    job: u64,
    shards: u32,
    grasps: Vec<Grasp>,
    started: Instant,
}

/// Enumerates shard `shard` of `job` (or reloads the stored shard) and stores it; runs
/// on the worker thread.
fn compute_shard(store: &JobStore, job: u64, shard: u32) -> Result<Computed, String> {
    let started = Instant::now();
    let stored = store.read_job(job).map_err(|e| e.to_string())?;
    let shards = stored.meta.shard_count;
    let grasps = match store
        .read_shard(job, shard, shards)
        .map_err(|e| e.to_string())?
    {
        Some(g) => {
            info!(job, grasps = g.len(), "republishing the stored shard");
            g
        }
        None => {
            let prep = PreparedPart::new(&stored.part, &stored.meta.gripper);
            let opts = EnumerateOptions {
                pruning: Pruning::ProjectionShell,
                shard: Some((shard, shards)),
            };
            let set = enumerate(&prep, &stored.meta.gripper, &opts, false, None);
            store
                .write_shard(job, shard, shards, &set.grasps)
                .map_err(|e| e.to_string())?;
            set.grasps
        }
    };
    Ok(Computed {
        job,
        shards,
        grasps,
        started,
    })
}

impl Handler for GraspEnum {
    fn setup(setup: &mut Setup<'_>) -> HandlerResult<Self> {
        let cfg: GraspEnumConfig = crate::args::take()?;
        let node = setup.node();
        let store = JobStore::open(&cfg.common.data_dir)?;
        let jobs = catalog::jobs(node)?
            .subscriber_builder()
            .create()
            .map_err(iox_err("create jobs subscriber"))?;
        let batches = ports::grasp_details(node)?
            .publisher_builder()
            .initial_max_slice_len(cfg.batch_size.max(1))
            .allocation_strategy(AllocationStrategy::PowerOfTwo)
            .set_backpressure_handler(ports::bounded_backpressure())
            .create()
            .map_err(iox_err("create grasp-details publisher"))?;
        let batches_wake = setup.notifier(pingrip_wire::pipeline::GRASP_DETAILS)?;
        let events = JobEventSender::create(node)?;
        setup.wake_on(names::JOBS)?;
        let config = setup.config();
        let queue: VecDeque<u64> = store.pending_jobs(config.instance).into();
        if !queue.is_empty() {
            info!(jobs = ?queue, "resuming unfinished jobs of this shard");
        }
        Ok(Self {
            hook: Hook::new(
                cfg.common.test_hook_dir.clone(),
                &config.name,
                config.instance,
            ),
            shard: config.instance,
            shards: config.instance_count,
            cfg,
            store,
            jobs,
            batches,
            batches_wake,
            events,
            queue,
            worker: Worker::default(),
            current: None,
        })
    }

    fn poll(&mut self, _ctx: &Context<'_>) -> HandlerResult<Work> {
        let mut work = Work::Idle;
        loop {
            let sample = match self.jobs.receive() {
                Ok(Some(s)) => s,
                Ok(None) => break,
                Err(e) => {
                    error!(error = ?e, "receiving a job failed");
                    break;
                }
            };
            work = Work::Busy;
            let header = *sample.user_header();
            let job = header.wire.job_id;
            match self.accept(&header, sample.payload()) {
                Ok(()) => {
                    info!(job, part = %header.part_name, "job accepted");
                    let mut ev = JobEvent::new(JobPhase::Accepted, job);
                    ev.wire = ev.wire.with_shard(self.shard, self.shards);
                    self.events.send(ev);
                    // A repeated submission of a job this shard already holds.
                    if self.current != Some(job) && !self.queue.contains(&job) {
                        self.queue.push_back(job);
                    }
                }
                Err(err) => {
                    warn!(job, part = %header.part_name, error = %err.message, "job rejected");
                    let mut ev = JobEvent::new(JobPhase::Failed, job);
                    ev.wire = ev.wire.with_shard(self.shard, self.shards);
                    ev.error = err;
                    self.events.send(ev);
                }
            }
        }
        if let Some(result) = self.worker.finished() {
            work = Work::Busy;
            let job = self.current.take().unwrap_or_default();
            if let Err(e) = result.and_then(|r| r).and_then(|c| self.publish_shard(c)) {
                self.shard_failed(job, &e);
            }
        }
        if !self.worker.is_busy()
            && let Some(job) = self.queue.pop_front()
        {
            work = Work::Busy;
            let (store, shard) = (self.store.clone(), self.shard);
            self.current = Some(job);
            if let Err(e) = self
                .worker
                .start("enumerate", move || compute_shard(&store, job, shard))
            {
                self.current = None;
                self.shard_failed(job, &format!("cannot start the worker: {e}"));
            }
        }
        if matches!(work, Work::Idle) && self.worker.is_busy() {
            // The worker's result wakes nothing: poll again soon, not a period later.
            work = Work::Pending;
        }
        Ok(work)
    }
}

impl GraspEnum {
    /// Validates a job and stores it; the error goes back to the submitter.
    #[allow(
        clippy::result_large_err,
        reason = "the wire record is sent as is; one per rejected job"
    )]
    fn accept(&self, header: &JobHeader, bytes: &[u8]) -> Result<(), ErrorResponse> {
        let bad = |m: String| ErrorResponse::new(ErrorCode::BadRequest, &m);
        let format = header.check().map_err(|e| ErrorResponse::from(&e))?;
        let job = header.wire.job_id;
        if job == 0 {
            return Err(bad("job id 0 is reserved".into()));
        }
        if bytes.len() > self.cfg.max_part_bytes {
            return Err(bad(format!(
                "part of {} bytes exceeds the limit of {} bytes",
                bytes.len(),
                self.cfg.max_part_bytes
            )));
        }
        let gripper = gripper_from_params(&header.gripper, self.cfg.jaw_speed, self.cfg.pin_speed);
        gripper.validate().map_err(|e| bad(e.to_string()))?;
        let (mesh, fmt) = match format {
            PartFormat::Obj => (MeshFormat::Obj, "obj"),
            PartFormat::Stl => (MeshFormat::Stl, "stl"),
        };
        let name = header.part_name.to_string();
        parse_part(&name, bytes, mesh, &LoadOptions::default()).map_err(|e| bad(e.to_string()))?;
        let meta = JobMeta {
            name,
            format: fmt.into(),
            gripper,
            shard_count: self.shards,
        };
        let internal =
            |e: crate::store::StoreError| ErrorResponse::new(ErrorCode::Internal, &e.to_string());
        self.store.write_job(job, &meta, bytes).map_err(internal)?;
        self.store.mark_pending(job, self.shard).map_err(internal)
    }

    fn shard_failed(&self, job: u64, e: &str) {
        error!(job, error = %e, "shard failed; the job stays pending");
        let mut ev = JobEvent::new(JobPhase::Failed, job);
        ev.wire = ev.wire.with_shard(self.shard, self.shards);
        ev.error = ErrorResponse::new(ErrorCode::Internal, e);
        self.events.send(ev);
    }

    /// Publishes a computed shard as batches and clears its pending mark.
    fn publish_shard(&mut self, c: Computed) -> Result<(), String> {
        let Computed {
            job,
            shards,
            grasps,
            started,
        } = c;
        let batch = self.cfg.batch_size.max(1);
        let total = grasps.len().div_ceil(batch).max(1) as u32;
        for seq in 0..total {
            let lo = seq as usize * batch;
            let chunk = &grasps[lo.min(grasps.len())..(lo + batch).min(grasps.len())];
            let mut sample = self
                .batches
                .loan_slice_uninit(chunk.len())
                .map_err(|e| format!("loan a batch of {}: {e:?}", chunk.len()))?;
            *sample.user_header_mut() = WireHeader::new(MessageKind::GraspBatch, job)
                .with_shard(self.shard, shards)
                .with_seq(seq, total);
            sample
                .write_from_fn(|i| to_detail(&chunk[i]))
                .send()
                .map_err(|e| format!("send batch {seq}: {e:?}"))?;
            if let Err(e) = self.batches_wake.notify() {
                debug!(error = ?e, "grasp-details notify failed");
            }
            if seq == 0 {
                self.hook.point("batch");
            }
        }
        self.store
            .clear_pending(job, self.shard)
            .map_err(|e| e.to_string())?;
        let mut ev = JobEvent::new(JobPhase::ShardDone, job);
        ev.wire = ev.wire.with_shard(self.shard, shards);
        ev.count = grasps.len() as u32;
        ev.total = shards;
        ev.elapsed_us = started.elapsed().as_micros() as u64;
        self.events.send(ev);
        info!(
            job,
            grasps = grasps.len(),
            batches = total,
            ms = started.elapsed().as_millis() as u64,
            "shard published"
        );
        Ok(())
    }
}
