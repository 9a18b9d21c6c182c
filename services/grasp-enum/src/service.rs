//! The grasp-enum handler: accept jobs, enumerate this instance's shard, publish it.
use std::collections::{BTreeSet, VecDeque};
use std::time::Instant;

use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::AllocationStrategy;
use pingrip_geometry::mesh::{LoadOptions, MeshFormat, parse_part};
use pingrip_planner::{EnumerateOptions, Grasp, PreparedPart, Pruning};
use pingrip_planner::{Enumeration, WorkPlan, enumerate};
use pingrip_runtime::{
    Context, Handler, HandlerResult, Hook, Ipc, JobEventSender, Setup, Work, Worker, catalog,
    iox_err, unwoken,
};
use pingrip_store::{JobMeta, JobStore, StoreError, StoredJob};
use pingrip_wire::pipeline::{JobEvent, JobPhase};
use pingrip_wire::services as names;
use pingrip_wire::{ErrorCode, ErrorResponse, JobHeader, MessageKind, PartFormat, WireHeader};
use pingrip_wire_convert::gripper_from_params;
use tracing::{debug, error, info, warn};

use crate::GraspEnumConfig;
use crate::stepper::{STEP, Stepper};

/// The grasp-enum service (see the crate docs).
#[derive(Debug)]
pub struct GraspEnum {
    cfg: GraspEnumConfig,
    shard: u32,
    shards: u32,
    store: JobStore,
    jobs: Subscriber<Ipc, [u8], JobHeader>,
    batches: Publisher<Ipc, [Grasp], WireHeader>,
    batches_wake: Notifier<Ipc>,
    events: JobEventSender,
    /// Jobs to enumerate, with the job itself when it was just accepted (parsed once).
    queue: VecDeque<(u64, Option<StoredJob>)>,
    worker: Worker<Result<Computed, String>>,
    /// A new job's shard enumerated on the loop (a one-thread instance).
    here: Option<Stepper>,
    /// The job of `worker` or `here`.
    current: Option<u64>,
    /// Jobs whose storing failed after their enumeration started: result dropped.
    cancelled: BTreeSet<u64>,
    /// Writes a published shard to the store, then clears its `pending-<i>` mark.
    persist: Worker<(u64, Result<(), String>)>,
    /// Published shards waiting for `persist`, each with the time it is due at the
    /// latest (earlier once its graph is published, see the crate docs).
    to_persist: VecDeque<(Instant, ShardWrite)>,
    /// The enumeration's threads ([`GraspEnumConfig::enumeration_threads`]).
    pool: std::sync::Arc<rayon::ThreadPool>,
    hook: Hook,
}

/// A published shard to write: job, shard count, grasps.
type ShardWrite = (u64, u32, Vec<Grasp>);

/// A shard computed (or reloaded) by the worker.
#[derive(Debug)]
struct Computed {
    job: u64,
    shards: u32,
    grasps: Vec<Grasp>,
    /// Read back from the store (nothing to write after publishing).
    stored: bool,
    started: Instant,
}

/// Enumerates shard `shard` of `job` (or reloads the stored shard); runs on the worker
/// thread. `accepted` is the job as just accepted (else it is read from the store).
/// The shard file is written after publishing ([`GraspEnum::poll`]), off the job's
/// critical path; until then `pending-<i>` keeps the shard owed.
fn compute_shard(
    store: &JobStore,
    pool: &rayon::ThreadPool,
    job: u64,
    shard: u32,
    accepted: Option<StoredJob>,
) -> Result<Computed, String> {
    let started = Instant::now();
    let stored = match accepted {
        Some(s) => s,
        None => store.read_job(job).map_err(|e| e.to_string())?,
    };
    let shards = stored.meta.shard_count;
    if let Some(g) = store
        .read_shard(job, shard, shards)
        .map_err(|e| e.to_string())?
    {
        info!(job, grasps = g.len(), "republishing the stored shard");
        return Ok(Computed {
            job,
            shards,
            grasps: g,
            stored: true,
            started,
        });
    }
    let prep = PreparedPart::new(&stored.part, &stored.meta.gripper);
    let opts = EnumerateOptions {
        pruning: Pruning::ProjectionShell,
        shard: Some((shard, shards)),
        ..EnumerateOptions::default()
    };
    // One thread: enumerate on this (new) worker thread, which the scheduler places on
    // the idlest core, rather than wake the pool's thread wherever it last ran.
    let set = if pool.current_num_threads() == 1 {
        Enumeration::new(
            &prep,
            &stored.meta.gripper,
            &WorkPlan::new(&prep, stored.meta.gripper.grid),
            &opts,
        )
        .run(false)
    } else {
        pool.install(|| enumerate(&prep, &stored.meta.gripper, &opts))
    };
    if let Some(p) = &set.partial {
        // Part of a shard's grasps would make a graph with missing edges: fail the job.
        return Err(format!(
            "the enumeration stopped at the {} after {:.1} s ({} of {} work units done)",
            p.limit, p.seconds, p.units_done, p.units_total
        ));
    }
    debug!(
        job,
        grasps = set.grasps.len(),
        us = started.elapsed().as_micros() as u64,
        "shard enumerated"
    );
    Ok(Computed {
        job,
        shards,
        grasps: set.grasps,
        stored: false,
        started,
    })
}

/// Writes a published shard and clears its pending mark; runs on the persist thread.
fn persist_shard(
    store: &JobStore,
    job: u64,
    shard: u32,
    shards: u32,
    grasps: &[Grasp],
) -> Result<(), String> {
    let t = Instant::now();
    store
        .write_shard(job, shard, shards, grasps)
        .map_err(|e| e.to_string())?;
    store.clear_pending(job, shard).map_err(|e| e.to_string())?;
    debug!(job, us = t.elapsed().as_micros() as u64, "shard stored");
    Ok(())
}

impl Handler for GraspEnum {
    type Config = GraspEnumConfig;

    fn setup(cfg: GraspEnumConfig, setup: &mut Setup<'_>) -> HandlerResult<Self> {
        let node = setup.node();
        let store = JobStore::open(&cfg.common.data_dir)?;
        let jobs = catalog::jobs(node)?
            .subscriber_builder()
            .create()
            .map_err(iox_err("create jobs subscriber"))?;
        let batches = catalog::grasps(node)?
            .publisher_builder()
            .initial_max_slice_len(cfg.batch_size.max(1))
            .allocation_strategy(AllocationStrategy::PowerOfTwo)
            .set_backpressure_handler(pingrip_runtime::bounded_backpressure())
            .create()
            .map_err(iox_err("create grasps publisher"))?;
        let batches_wake = setup.notifier(pingrip_wire::pipeline::GRASPS)?;
        let events = JobEventSender::create(node)?;
        setup.wake_on(names::JOBS)?;
        // A built graph makes its shards' files due soon (see `persist_imminent`).
        setup.wake_on(names::GRAPH_READY)?;
        let config = setup.config();
        let queue: VecDeque<(u64, Option<StoredJob>)> = store
            .pending_jobs(config.instance)
            .into_iter()
            .map(|j| (j, None))
            .collect();
        if !queue.is_empty() {
            info!(jobs = ?queue, "resuming unfinished jobs of this shard");
        }
        let threads = cfg.enumeration_threads(config.instance_count);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("enumerate-{i}"))
            .build()
            .map_err(|e| format!("cannot start {threads} enumeration threads: {e}"))?;
        debug!(threads, "enumeration threads");
        Ok(Self {
            pool: std::sync::Arc::new(pool),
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
            worker: Worker::with_waker(setup.waker()),
            here: None,
            current: None,
            cancelled: BTreeSet::new(),
            persist: Worker::with_waker(setup.waker()),
            to_persist: VecDeque::new(),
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
            // Validate, start enumerating, then store: the enumeration (on the worker)
            // overlaps the store writes, and `Accepted` still goes out only once the job
            // is stored (what the client relies on to survive restarts).
            #[allow(
                clippy::result_large_err,
                reason = "the wire record is sent as is; one per rejected job"
            )]
            let result = self.validate(&header, sample.payload()).and_then(|stored| {
                // A repeated submission of a job this shard already holds.
                if self.current != Some(job) && !self.queue.iter().any(|(j, _)| *j == job) {
                    let meta = stored.meta.clone();
                    self.queue.push_back((job, Some(stored)));
                    self.start_next();
                    self.store_job(job, &meta, sample.payload())
                } else {
                    let meta = stored.meta;
                    self.store_job(job, &meta, sample.payload())
                }
            });
            match result {
                Ok(()) => {
                    info!(job, part = %header.part_name, "job accepted");
                    let mut ev = JobEvent::new(JobPhase::Accepted, job);
                    ev.wire = ev.wire.with_shard(self.shard, self.shards);
                    self.events.send(ev);
                }
                Err(err) => {
                    warn!(job, part = %header.part_name, error = %err.message, "job rejected");
                    self.queue.retain(|(j, _)| *j != job);
                    if self.here.as_ref().is_some_and(|h| h.job == job) {
                        // Its storing failed: the shard is dropped, as a worker's result
                        // would be.
                        self.here = None;
                        self.current = None;
                    } else if self.current == Some(job) {
                        self.cancelled.insert(job);
                    }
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
            if self.cancelled.remove(&job) {
                debug!(job, "result of a job that could not be stored dropped");
            } else {
                self.computed(job, result.and_then(|r| r));
            }
        }
        if let Some(h) = &mut self.here {
            work = Work::Busy;
            if h.step(STEP)
                && let Some(done) = self.here.take()
            {
                let job = done.job;
                let (shards, grasps, started) = done.finish();
                self.current = None;
                debug!(
                    job,
                    grasps = grasps.len(),
                    us = started.elapsed().as_micros() as u64,
                    "shard enumerated"
                );
                let c = Computed {
                    job,
                    shards,
                    grasps,
                    stored: false,
                    started,
                };
                self.computed(job, Ok(c));
            }
        }
        if let Some(result) = self.persist.finished() {
            work = Work::Busy;
            let (job, r) = result.unwrap_or_else(|e| (0, Err(e)));
            if let Err(e) = r {
                // `pending-<i>` stays: a restart recomputes and republishes the shard.
                error!(job, error = %e, "storing a published shard failed");
            }
        }
        if !self.persist.is_busy()
            && let Some((job, shards, grasps)) = self.next_to_persist()
        {
            work = Work::Busy;
            let (store, shard) = (self.store.clone(), self.shard);
            if let Err(e) = self.persist.start_background("store-shard", move || {
                (job, persist_shard(&store, job, shard, shards, &grasps))
            }) {
                error!(job, error = %e, "cannot start the shard writer; the shard stays pending");
            }
        }
        if !self.worker.is_busy() && !self.queue.is_empty() {
            work = Work::Busy;
            self.start_next();
        }
        if matches!(work, Work::Idle)
            && (unwoken(&self.worker) || unwoken(&self.persist) || self.persist_imminent())
        {
            // A busy worker that cannot wake the loop, or a graph about to be published:
            // poll again soon, not a period later.
            work = Work::Pending;
        }
        Ok(work)
    }

    fn on_stop(&mut self, _ctx: &Context<'_>) {
        // A graceful stop finishes storing published shards (else they are recomputed).
        let deadline = Instant::now() + std::time::Duration::from_secs(2);
        while Instant::now() < deadline {
            if self.persist.finished().is_some() || !self.persist.is_busy() {
                let Some((_, (job, shards, grasps))) = self.to_persist.pop_front() else {
                    break;
                };
                if let Err(e) = persist_shard(&self.store, job, self.shard, shards, &grasps) {
                    error!(job, error = %e, "storing a published shard failed");
                }
            } else {
                std::thread::sleep(std::time::Duration::from_millis(1));
            }
        }
    }
}

impl GraspEnum {
    /// The first published shard whose file is due: its graph is published (the
    /// artifact is saved, graph-build and its clients are done with the job), or it
    /// waited [`GraspEnumConfig::persist_after`](crate::GraspEnumConfig::persist_after).
    fn next_to_persist(&mut self) -> Option<ShardWrite> {
        let now = Instant::now();
        let i = self
            .to_persist
            .iter()
            .position(|(due, (job, ..))| now >= *due || self.store.is_published(*job))?;
        self.to_persist.remove(i).map(|(_, w)| w)
    }

    /// Whether a waiting shard's graph is built (graph-ready woke the loop): it is
    /// published within milliseconds, so poll again soon rather than at the next
    /// heartbeat.
    fn persist_imminent(&self) -> bool {
        self.to_persist
            .iter()
            .any(|(_, (job, ..))| self.store.is_built(*job))
    }

    /// Publishes a computed shard and queues its file, or reports the shard failed.
    fn computed(&mut self, job: u64, result: Result<Computed, String>) {
        match result.and_then(|c| self.publish_shard(c)) {
            Ok(Some(write)) => self
                .to_persist
                .push_back((Instant::now() + self.cfg.persist_after(), write)),
            Ok(None) => {}
            Err(e) => self.shard_failed(job, &e),
        }
    }

    /// Starts the next queued job, if no job runs: a one-thread instance steps a new job
    /// on the loop ([`Stepper`]), else the worker computes it.
    fn start_next(&mut self) {
        if self.worker.is_busy() || self.here.is_some() {
            return;
        }
        let Some((job, accepted)) = self.queue.pop_front() else {
            return;
        };
        self.current = Some(job);
        let accepted = match accepted {
            Some(stored)
                if self.pool.current_num_threads() == 1
                    && !self
                        .store
                        .shard_path(job, self.shard, stored.meta.shard_count)
                        .is_file() =>
            {
                self.here = Some(Stepper::new(job, self.shard, stored));
                return;
            }
            other => other,
        };
        let (store, shard, pool) = (self.store.clone(), self.shard, self.pool.clone());
        if let Err(e) = self.worker.start("enumerate", move || {
            compute_shard(&store, &pool, job, shard, accepted)
        }) {
            self.current = None;
            self.shard_failed(job, &format!("cannot start the worker: {e}"));
        }
    }

    /// Validates a job (the parsed job, or the error for the submitter).
    #[allow(
        clippy::result_large_err,
        reason = "the wire record is sent as is; one per rejected job"
    )]
    fn validate(&self, header: &JobHeader, bytes: &[u8]) -> Result<StoredJob, ErrorResponse> {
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
        let gripper = gripper_from_params(&header.gripper);
        gripper.validate().map_err(|e| bad(e.to_string()))?;
        let (mesh, fmt) = match format {
            PartFormat::Obj => (MeshFormat::Obj, "obj"),
            PartFormat::Stl => (MeshFormat::Stl, "stl"),
        };
        let name = header.part_name.to_string();
        let part = parse_part(&name, bytes, mesh, &LoadOptions::default())
            .map_err(|e| bad(e.to_string()))?;
        let meta = JobMeta {
            name,
            format: fmt.into(),
            gripper,
            shard_count: self.shards,
        };
        Ok(StoredJob { job, meta, part })
    }

    /// Stores a validated job and marks this shard pending for it.
    #[allow(
        clippy::result_large_err,
        reason = "the wire record is sent as is; one per rejected job"
    )]
    fn store_job(&self, job: u64, meta: &JobMeta, bytes: &[u8]) -> Result<(), ErrorResponse> {
        let internal = |e: StoreError| ErrorResponse::new(ErrorCode::Internal, &e.to_string());
        self.store.write_job(job, meta, bytes).map_err(internal)?;
        self.store.mark_pending(job, self.shard).map_err(internal)
    }

    fn shard_failed(&self, job: u64, e: &str) {
        error!(job, error = %e, "shard failed; the job stays pending");
        let mut ev = JobEvent::new(JobPhase::Failed, job);
        ev.wire = ev.wire.with_shard(self.shard, self.shards);
        ev.error = ErrorResponse::new(ErrorCode::Internal, e);
        self.events.send(ev);
    }

    /// Publishes a computed shard as batches. A stored shard's pending mark is cleared
    /// at once; a computed one is returned to be written (then its mark is cleared).
    fn publish_shard(&mut self, c: Computed) -> Result<Option<ShardWrite>, String> {
        let Computed {
            job,
            shards,
            grasps,
            stored,
            started,
        } = c;
        let t = Instant::now();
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
                .write_from_slice(chunk)
                .send()
                .map_err(|e| format!("send batch {seq}: {e:?}"))?;
            if let Err(e) = self.batches_wake.notify() {
                debug!(error = ?e, "grasps notify failed");
            }
            if seq == 0 {
                self.hook.point("batch");
            }
        }
        if stored {
            self.store
                .clear_pending(job, self.shard)
                .map_err(|e| e.to_string())?;
        }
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
            publish_us = t.elapsed().as_micros() as u64,
            "shard published"
        );
        Ok((!stored).then_some((job, shards, grasps)))
    }
}
