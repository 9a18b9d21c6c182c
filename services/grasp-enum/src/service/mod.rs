//! The grasp-enum handler: accept jobs, enumerate this instance's shard, publish it.
//! Each job is one entry of the shard's job map in one state ([`state`]: to admit →
//! admitting → queued → running (or ready, when admission enumerated it whole) →
//! published, its file to persist → persisting). What becomes of a job (admission,
//! attempts, cancel, failure for good) is in [`lifecycle`].
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::AllocationStrategy;
use pingrip_geometry::mesh::{LoadOptions, MeshFormat, parse_part};
use pingrip_runtime::{
    Context, Handler, HandlerResult, Hook, Ipc, JobEventSender, Setup, Work, Worker, catalog,
    iox_err, unwoken,
};
use pingrip_store::{JobMeta, JobStore, StoreError, StoredJob};
use pingrip_wire::pipeline::{Grasp, JobEvent, JobPhase};
use pingrip_wire::services as names;
use pingrip_wire::{
    ErrorCode, ErrorResponse, JobHeader, MessageKind, PartFormat, WireHeader, flags,
};
use pingrip_wire_convert::gripper_from_params;
use tracing::{debug, error, info, warn};

use crate::GraspEnumConfig;
use crate::admission::{Admitted, Refusal, Sample};

mod lifecycle;

/// A new, valid job on its way through admission, with the bytes to store once
/// admitted.
#[derive(Debug)]
struct ToAdmit {
    job: u64,
    stored: StoredJob,
    bytes: Vec<u8>,
}

/// An admission's job and verdict.
type Admission = (ToAdmit, Result<Admitted, Refusal>);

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
    /// Every job this shard works on, each in its state, from admission to shard file.
    work: Jobs,
    /// Estimates one new job at a time ([`crate::admission`]), off the loop.
    admission: Worker<Admission>,
    /// Enumerates one job at a time ([`JobState::Running`]).
    worker: Worker<Result<Computed, ShardError>>,
    /// Stops the worker's enumeration (a cancelled or abandoned job).
    stop: Arc<AtomicBool>,
    /// The running share's progress, reported by the loop ([`Self::report_progress`]).
    progress: Arc<ShareProgress>,
    /// When the next progress report is due.
    progress_due: Instant,
    /// Writes one published shard at a time to the store, then clears its
    /// `pending-<i>` mark ([`JobState::Persisting`]).
    persist: Worker<(u64, Result<(), StoreError>)>,
    /// The enumeration's threads ([`GraspEnumConfig::enumeration_threads`]).
    pool: std::sync::Arc<rayon::ThreadPool>,
    hook: Hook,
    /// The previous process died of a refused allocation: the job whose attempt it
    /// left running fails with "memory limit".
    out_of_memory: bool,
}

mod compute;
mod handout;
mod publish;
mod state;

use compute::{Computed, ShardError, ShareProgress, Watch, compute_shard, persist_shard};
use handout::Handout;
use state::{JobState, Jobs};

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
        // A subscriber counts as connected to a new publisher only once it calls
        // `receive()`; until then the publisher skips it. Wake the grasps' subscribers
        // now, so that after a restart they connect before this process's first batch
        // (else a restarted shard's batches are lost to every consumer).
        if let Err(e) = batches_wake.notify() {
            warn!(error = ?e, "waking the grasps subscribers failed");
        }
        let events = JobEventSender::create(node)?;
        setup.wake_on(names::JOBS)?;
        // A built graph makes its shards' files due soon (see `persist_imminent`).
        setup.wake_on(names::GRAPH_READY)?;
        let config = setup.config();
        let oom_note = cfg
            .common
            .data_dir
            .join("limits")
            .join(format!("{}-{}", config.name, config.instance));
        // Its predecessor died of its memory limit: a refused allocation under
        // RLIMIT_AS (noted by the allocator), or the kernel's OOM kill in its memory
        // cgroup (told by the supervisor).
        let out_of_memory = pingrip_runtime::take_allocation_failure(&oom_note)
            || std::env::var(pingrip_runtime::env::PREVIOUS_EXIT)
                .is_ok_and(|v| v == pingrip_runtime::env::MEMORY_LIMIT);
        if let Err(e) = pingrip_runtime::note_allocation_failures_in(&oom_note) {
            warn!(file = %oom_note.display(), error = %e,
                  "cannot note refused allocations; a memory limit will look like a crash");
        }
        let threads = cfg.enumeration_threads(config.instance_count);
        // The enumeration is the heavy work: its threads run at background priority, so
        // the service loops and the plan path keep their cores.
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("enumerate-{i}"))
            .start_handler(|_| pingrip_runtime::lower_this_thread())
            .build()
            .map_err(|e| format!("cannot start {threads} enumeration threads: {e}"))?;
        debug!(threads, "enumeration threads");
        let mut me = Self {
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
            work: Jobs::default(),
            admission: Worker::with_waker(setup.waker()),
            worker: Worker::with_waker(setup.waker()),
            stop: Arc::new(AtomicBool::new(false)),
            progress: Arc::new(ShareProgress::default()),
            progress_due: Instant::now(),
            persist: Worker::with_waker(setup.waker()),
            out_of_memory,
        };
        me.resume_pending();
        Ok(me)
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
            if header.wire.flags & flags::CANCELLED != 0
                && header.wire.check(MessageKind::Job).is_ok()
            {
                self.cancel(job);
                continue;
            }
            // Validate, start enumerating, then store: the enumeration (on the worker)
            // overlaps the store writes, and `Accepted` still goes out only once the job
            // is stored (what the client relies on to survive restarts).
            #[allow(
                clippy::result_large_err,
                reason = "the wire record is sent as is; one per rejected job"
            )]
            let result = self.validate(&header, sample.payload()).and_then(|stored| {
                if let Some(why) = self.abandoned(job) {
                    // A repeat of a job that failed for good or was cancelled.
                    return Err(ErrorResponse::new(ErrorCode::BadRequest, &why));
                }
                match self.work.get(job) {
                    Some(JobState::ToAdmit { .. } | JobState::Admitting) => {
                        // A repeat of a job being admitted: its answer comes with the
                        // estimate.
                        return Ok(false);
                    }
                    Some(s) if s.is_published() => {
                        // A repeat of a job whose shard is published: nothing to redo.
                        return Ok(true);
                    }
                    None => {
                        // New here: admitted on the admission thread, then stored.
                        let bytes = sample.payload().to_vec();
                        self.work.insert(job, JobState::ToAdmit { stored, bytes });
                        return Ok(false);
                    }
                    Some(_) => {}
                }
                // A repeated submission of a job this shard holds, queued or running.
                let meta = stored.meta;
                self.store_job(job, &meta, sample.payload()).map(|()| true)
            });
            match result {
                Ok(true) => self.accepted(job),
                Ok(false) => {}
                Err(err) => self.rejected(job, err),
            }
        }
        if let Some(done) = self.admission.finished() {
            work = Work::Busy;
            match done {
                Ok((pending, result)) => self.admitted(pending, result),
                Err(panic) => {
                    let msg = format!("admission failed: {panic}");
                    if let Some(job) = self.work.first(|s| matches!(s, JobState::Admitting)) {
                        self.work.remove(job);
                        self.rejected(job, ErrorResponse::new(ErrorCode::Internal, &msg));
                    }
                }
            }
        }
        if !self.admission.is_busy()
            && let Some(job) = self.work.first(|s| matches!(s, JobState::ToAdmit { .. }))
            && let Some(JobState::ToAdmit { stored, bytes }) =
                self.work.set(job, JobState::Admitting)
        {
            work = Work::Busy;
            self.admit(ToAdmit { job, stored, bytes });
        }
        self.stop_if_abandoned();
        if let Some(result) = self.worker.finished() {
            work = Work::Busy;
            let job = self
                .work
                .first(|s| matches!(s, JobState::Running | JobState::Dropping));
            match job.and_then(|j| self.work.remove(j).map(|s| (j, s))) {
                Some((job, JobState::Dropping)) => debug!(
                    job,
                    "result of a cancelled job, or of one that could not be stored, dropped"
                ),
                Some((job, _)) => {
                    if matches!(result, Ok(Ok(_))) {
                        // The share's last progress: all of its part of the job.
                        self.report_progress(job);
                    }
                    self.computed(job, result.unwrap_or_else(|e| Err(e.into())))
                }
                None => {}
            }
        }
        if let Some(job) = self.work.first(|s| matches!(s, JobState::Ready(_)))
            && let Some(JobState::Ready(c)) = self.work.remove(job)
        {
            // Published after the receive loop, so only once the job is stored.
            work = Work::Busy;
            self.hook.point("enumerate");
            self.computed(job, Ok(c));
        }
        if let Some(result) = self.persist.finished() {
            work = Work::Busy;
            // On failure `pending-<i>` stays: a restart recomputes and republishes the
            // shard.
            match result {
                Ok((job, done)) => {
                    self.work.remove(job);
                    if let Err(e) = done {
                        error!(job, error = %e, "storing a published shard failed");
                    }
                }
                Err(panic) => {
                    if let Some(job) = self.work.first(|s| matches!(s, JobState::Persisting)) {
                        self.work.remove(job);
                    }
                    error!(error = %panic, "storing a published shard failed");
                }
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
                self.work.remove(job);
                error!(job, error = %e, "cannot start the shard writer; the shard stays pending");
            }
        }
        if let Some(job) = self.work.first(|s| matches!(s, JobState::Running))
            && Instant::now() >= self.progress_due
        {
            self.progress_due = Instant::now() + self.cfg.progress_every();
            self.report_progress(job);
        }
        if !self.worker.is_busy()
            && self
                .work
                .first(|s| matches!(s, JobState::Queued(_)))
                .is_some()
        {
            work = Work::Busy;
            self.start_next();
        }
        if matches!(work, Work::Idle)
            && (unwoken(&self.worker)
                || unwoken(&self.persist)
                || unwoken(&self.admission)
                || self.persist_imminent())
        {
            // A busy worker that cannot wake the loop, or a graph about to be published:
            // poll again soon, not a period later.
            work = Work::Pending;
        }
        Ok(work)
    }

    fn on_stop(&mut self, _ctx: &Context<'_>) {
        // A graceful stop is not a death: the running attempt ends here.
        if let Some(job) = self.work.first(JobState::is_current)
            && let Err(e) = self.store.end_attempt(job, self.shard)
        {
            warn!(job, error = %e, "cannot record the end of the attempt");
        }
        // A graceful stop finishes storing published shards (else they are recomputed).
        let deadline = Instant::now() + std::time::Duration::from_secs(2);
        while Instant::now() < deadline {
            if self.persist.finished().is_some() || !self.persist.is_busy() {
                let Some(job) = self.work.first(|s| matches!(s, JobState::ToPersist { .. })) else {
                    break;
                };
                if let Some(JobState::ToPersist { shards, grasps, .. }) = self.work.remove(job)
                    && let Err(e) = persist_shard(&self.store, job, self.shard, shards, &grasps)
                {
                    error!(job, error = %e, "storing a published shard failed");
                }
            } else {
                std::thread::sleep(std::time::Duration::from_millis(1));
            }
        }
    }
}

impl GraspEnum {
    /// Publishes a computed shard and queues its file, or reports the shard failed.
    /// Either way the attempt ended without a death.
    fn computed(&mut self, job: u64, result: Result<Computed, ShardError>) {
        if let Err(e) = self.store.end_attempt(job, self.shard) {
            warn!(job, error = %e, "cannot record the end of the attempt");
        }
        match result.and_then(|c| self.publish_shard(c)) {
            Ok(Some((job, shards, grasps))) => {
                let due = Instant::now() + self.cfg.persist_after();
                self.work.insert(
                    job,
                    JobState::ToPersist {
                        due,
                        shards,
                        grasps,
                    },
                );
            }
            Ok(None) => {}
            Err(e) if e.for_good() => self.fail_for_good(job, ErrorCode::Internal, &e.to_string()),
            Err(e) => self.shard_failed(job, &e.to_string()),
        }
    }

    /// Starts the next queued job, if no job runs: a job its admission enumerated whole
    /// is published as it is, any other is computed by the worker at background
    /// priority. Each start is an attempt, counted in the store first.
    fn start_next(&mut self) {
        if self.worker.is_busy() || self.work.first(JobState::is_current).is_some() {
            return;
        }
        let Some(job) = self.work.first(|s| matches!(s, JobState::Queued(_))) else {
            return;
        };
        let Some(JobState::Queued(accepted)) = self.work.set(job, JobState::Running) else {
            return;
        };
        if let Some(why) = self.abandoned(job) {
            debug!(job, why, "not starting an abandoned job");
            self.work.remove(job);
            let _ = self.store.clear_pending(job, self.shard);
            return self.start_next();
        }
        // An attempt the previous process left running was a death (one attempt of a
        // shard runs at a time): count it, and fail the job at its limit.
        match self.store.attempts(job, self.shard) {
            Ok(a) if a.running => {
                let a = self.store.reap_attempt(job, self.shard).unwrap_or(a);
                let name = format!("grasp-enum/{}", self.shard);
                let why = if std::mem::take(&mut self.out_of_memory) {
                    Some(format!(
                        "memory limit: {name} ran out of memory on it (attempt {})",
                        a.started
                    ))
                } else if a.died >= self.cfg.max_attempts {
                    Some(format!(
                        "its work killed or hung {name} {} times (jobs.max-attempts {})",
                        a.died, self.cfg.max_attempts
                    ))
                } else {
                    None
                };
                if let Some(why) = why {
                    self.work.remove(job);
                    self.fail_for_good(job, ErrorCode::Internal, &why);
                    return self.start_next();
                }
                warn!(
                    job,
                    died = a.died,
                    "the last attempt at this job killed this shard; trying again"
                );
            }
            Ok(_) => {}
            Err(e) => warn!(job, error = %e, "cannot read the job's attempts"),
        }
        let attempt = match self.store.begin_attempt(job, self.shard) {
            Ok(a) => a.started,
            Err(e) => {
                // Without the record a death here would go uncounted: still run the job
                // (the store is failing; the job most likely fails storing anyway).
                warn!(job, error = %e, "cannot record the attempt");
                0
            }
        };
        let mut ev = self.event(JobPhase::Started, job);
        ev.count = attempt;
        self.events.send(ev);
        info!(job, attempt, "attempt started");
        let accepted = match accepted {
            Some((stored, admitted)) if matches!(admitted.sample, Sample::Whole(_)) => {
                let Sample::Whole(grasps) = admitted.sample else {
                    return;
                };
                let shards = stored.meta.shard_count;
                // Of the static share, the chunks no other instance took first.
                let held = if shards > 1 {
                    Handout::open(&self.store, &admitted.plan, (job, self.shard, shards))
                        .and_then(|h| h.keep_held(grasps))
                } else {
                    Ok(grasps)
                };
                let grasps = match held {
                    Ok(g) => g,
                    Err(e) => {
                        return self.attempt_failed(job, &e.to_string());
                    }
                };
                let c = Computed {
                    job,
                    shards,
                    grasps,
                    stored: false,
                    started: Instant::now(),
                };
                self.work.set(job, JobState::Ready(c));
                return;
            }
            other => other,
        };
        self.stop = Arc::new(AtomicBool::new(false));
        let (store, shard, pool) = (self.store.clone(), self.shard, self.pool.clone());
        self.progress = Arc::new(ShareProgress::default());
        self.progress_due = Instant::now() + self.cfg.progress_every();
        let watch = Watch {
            budget: self.cfg.budget(),
            stop: self.stop.clone(),
            hook: self.hook.clone(),
            progress: self.progress.clone(),
        };
        if let Err(e) = self.worker.start_background("enumerate", move || {
            watch.hook.point("enumerate");
            compute_shard(&store, &pool, (job, shard), accepted, &watch)
        }) {
            self.attempt_failed(job, &format!("cannot start the worker: {e}"));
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
        crate::admission::check_faces(&part, self.cfg.job_max_faces)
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

    /// An attempt that failed before its work ran: the job leaves the map, the attempt
    /// ends (not a death) and the job stays pending.
    fn attempt_failed(&mut self, job: u64, e: &str) {
        self.work.remove(job);
        let _ = self.store.end_attempt(job, self.shard);
        self.shard_failed(job, e);
    }

    fn shard_failed(&self, job: u64, e: &str) {
        error!(job, error = %e, "shard failed; the job stays pending");
        let mut ev = JobEvent::new(JobPhase::Failed, job);
        ev.wire = ev.wire.with_shard(self.shard, self.shards);
        ev.error = ErrorResponse::new(ErrorCode::Internal, e);
        self.events.send(ev);
    }
}
