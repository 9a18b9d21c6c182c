//! The graph-build handler: every job in one map, each in one [`JobState`].
use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::AllocationStrategy;
use pingrip_planner::Grasp;
use pingrip_runtime::{
    Context, Handler, HandlerResult, Hook, Ipc, JobEventSender, Setup, Work, Worker, WorkerPanic,
    catalog, iox_err, unwoken,
};
use pingrip_store::JobStore;
use pingrip_wire::pipeline::{GRASPS, JobEvent, JobPhase};
use pingrip_wire::services as names;
use pingrip_wire::{
    ErrorCode, ErrorResponse, GraphGrasp, GraphGraspsHeader, GraphNode, MessageKind, WireHeader,
};
use tracing::{debug, error, info, warn};

use crate::GraphBuildConfig;
use crate::collect::{Added, JobShards};

mod error;
mod publish;
mod state;
mod work;

use error::JobError;
use state::{Job, JobState};
use work::{Built, Merged, build_graph, prune_jobs, save_graph};

/// The graph-build service (see the crate docs).
#[derive(Debug)]
pub struct GraphBuild {
    store: JobStore,
    /// Finished jobs kept in the store ([`GraphBuildConfig::keep_jobs`]).
    keep_jobs: usize,
    batches: Subscriber<Ipc, [Grasp], WireHeader>,
    graph: Publisher<Ipc, [u32], WireHeader>,
    graph_wake: Notifier<Ipc>,
    nodes: Publisher<Ipc, [GraphNode], WireHeader>,
    nodes_wake: Notifier<Ipc>,
    grasps: Publisher<Ipc, [GraphGrasp], GraphGraspsHeader>,
    grasps_wake: Notifier<Ipc>,
    ready: Notifier<Ipc>,
    events: JobEventSender,
    /// Every job this run has seen, by id.
    jobs: BTreeMap<u64, Job>,
    /// Last sweep of the store for shards whose batches did not all arrive.
    swept: Instant,
    /// Builds (or loads) the graph of the job in [`JobState::Building`].
    worker: Worker<(u64, Result<Built, JobError>)>,
    /// Saves the artifact of the job in [`JobState::Saving`]; prunes the store.
    saver: Worker<(u64, Result<(), JobError>)>,
    hook: Hook,
}

/// How often, and after how long without completion, a job's missing shards are looked
/// up in the store.
const SWEEP_PERIOD: Duration = Duration::from_secs(1);

/// The saver's job id of a prune (no job's save).
const PRUNE: u64 = u64::MAX;

impl Handler for GraphBuild {
    type Config = GraphBuildConfig;

    fn setup(cfg: GraphBuildConfig, setup: &mut Setup<'_>) -> HandlerResult<Self> {
        let node = setup.node();
        let store = JobStore::open(&cfg.common.data_dir)?;
        let batches = catalog::grasps(node)?
            .subscriber_builder()
            .create()
            .map_err(iox_err("create grasps subscriber"))?;
        let graph = catalog::graph(node)?
            .publisher_builder()
            .initial_max_slice_len(4096)
            .allocation_strategy(AllocationStrategy::PowerOfTwo)
            .create()
            .map_err(iox_err("create graph publisher"))?;
        let nodes = catalog::graph_nodes(node)?
            .publisher_builder()
            .initial_max_slice_len(1024)
            .allocation_strategy(AllocationStrategy::PowerOfTwo)
            .create()
            .map_err(iox_err("create graph-nodes publisher"))?;
        let grasps = catalog::graph_grasps(node)?
            .publisher_builder()
            .initial_max_slice_len(1024)
            .allocation_strategy(AllocationStrategy::PowerOfTwo)
            .create()
            .map_err(iox_err("create graph-grasps publisher"))?;
        setup.wake_on(GRASPS)?;
        let config = setup.config();
        let mut me = Self {
            graph_wake: setup.notifier(names::GRAPH)?,
            nodes_wake: setup.notifier(names::GRAPH_NODES)?,
            grasps,
            grasps_wake: setup.notifier(names::GRAPH_GRASPS)?,
            ready: setup.notifier(names::GRAPH_READY)?,
            events: JobEventSender::create(node)?,
            hook: Hook::new(
                cfg.common.test_hook_dir.clone(),
                &config.name,
                config.instance,
            ),
            store,
            keep_jobs: cfg.keep_jobs,
            batches,
            graph,
            nodes,
            jobs: BTreeMap::new(),
            worker: Worker::with_waker(setup.waker()),
            saver: Worker::with_waker(setup.waker()),
            swept: Instant::now(),
        };
        me.recover();
        Ok(me)
    }

    fn poll(&mut self, _ctx: &Context<'_>) -> HandlerResult<Work> {
        let mut work = Work::Idle;
        loop {
            let sample = match self.batches.receive() {
                Ok(Some(s)) => s,
                Ok(None) => break,
                Err(e) => {
                    error!(error = ?e, "receiving a grasp batch failed");
                    break;
                }
            };
            work = Work::Busy;
            let h = *sample.user_header();
            if let Err(e) = h.check(MessageKind::GraspBatch) {
                warn!(job = h.job_id, error = %e, "rejected a grasp batch");
                continue;
            }
            if h.seq == 0 || h.is_last() {
                debug!(
                    job = h.job_id,
                    shard = h.shard,
                    seq = h.seq,
                    "batch received"
                );
            }
            self.add_batch(&h, sample.payload());
        }
        if self.swept.elapsed() >= SWEEP_PERIOD {
            self.swept = Instant::now();
            self.sweep();
            self.prune_late();
        }
        if let Some(result) = self.worker.finished() {
            work = Work::Busy;
            match result {
                Ok((job, r)) => self.built(job, r),
                Err(panic) => {
                    let job = self.in_state(|s| matches!(s, JobState::Building));
                    if let Some(job) = job {
                        self.failed(job, &JobError::Panicked(panic));
                    }
                }
            }
        }
        if let Some(result) = self.saver.finished() {
            work = Work::Busy;
            self.saved(result);
        }
        if !self.saver.is_busy() && self.start_save() {
            work = Work::Busy;
        }
        if !self.worker.is_busy() && self.start_build() {
            work = Work::Busy;
        }
        if matches!(work, Work::Idle) && (unwoken(&self.worker) || unwoken(&self.saver)) {
            // A busy worker that cannot wake the loop: poll again soon, not a period later.
            work = Work::Pending;
        }
        Ok(work)
    }

    fn on_stop(&mut self, _ctx: &Context<'_>) {
        self.finish_saving();
    }
}

impl GraphBuild {
    /// The first job (by id) whose state passes `pick`.
    fn in_state(&self, pick: impl Fn(&JobState) -> bool) -> Option<u64> {
        self.jobs
            .iter()
            .find(|(_, j)| pick(&j.state))
            .map(|(id, _)| *id)
    }

    /// Hands the first due job to the build thread; false when none is due.
    fn start_build(&mut self) -> bool {
        let Some(id) = self.in_state(|s| matches!(s, JobState::Due(_))) else {
            return false;
        };
        let Some(job) = self.jobs.get_mut(&id) else {
            return false;
        };
        let JobState::Due(merged) = std::mem::replace(&mut job.state, JobState::Building) else {
            return false;
        };
        if let Some(m) = &merged {
            self.hook.point("build");
            let mut ev = JobEvent::new(JobPhase::Building, id);
            ev.count = m.shard_count;
            ev.total = m.shard_count;
            self.events.send(ev);
        }
        let stored = job.stored.take();
        let store = self.store.clone();
        // A large graph's build is heavy work: at a lowered priority (nice 10, its rayon
        // pool too), so the plan path and the service loops keep their cores meanwhile.
        // Not SCHED_IDLE like the persistence threads: there every wake-up of another
        // thread preempted the build, and the demo's took 10.4 ms instead of 9.8
        // (in-process 9.3–9.6).
        if let Err(e) = self.worker.start_lowered("build", move || {
            (id, build_graph(&store, id, merged, stored))
        }) {
            self.failed(id, &JobError::Start(e));
        }
        true
    }

    /// Hands the first published graph to the save thread; false when none waits.
    fn start_save(&mut self) -> bool {
        let Some(id) = self.in_state(|s| matches!(s, JobState::ToSave { .. })) else {
            return false;
        };
        let Some(job) = self.jobs.get_mut(&id) else {
            return false;
        };
        let JobState::ToSave { graph, key } = std::mem::replace(&mut job.state, JobState::Saving)
        else {
            return false;
        };
        let (store, keep, hook) = (self.store.clone(), self.keep_jobs, self.hook.clone());
        if let Err(e) = self.saver.start_background("save", move || {
            hook.point("save");
            let saved = save_graph(&store, id, &graph, &key);
            if saved.is_ok() {
                prune_jobs(&store, keep);
            }
            (id, saved)
        }) {
            // Published, not saved: a restart rebuilds it.
            self.store.clear_built(id);
            error!(job = id, error = %e, "cannot start the artifact writer");
            job.state = JobState::Done;
        }
        true
    }

    /// The save thread finished a save (or a prune).
    fn saved(&mut self, result: Result<(u64, Result<(), JobError>), WorkerPanic>) {
        let (id, r) = result.unwrap_or_else(|e| (PRUNE, Err(JobError::Panicked(e))));
        if let Err(e) = r {
            // Not `published`: a restart rebuilds the graph from the shards.
            error!(job = id, error = %e, "saving the graph artifact failed");
        }
        if let Some(job) = self.jobs.get_mut(&id) {
            job.state = JobState::Done;
        }
    }

    /// A graceful stop finishes saving published graphs (else they are rebuilt after
    /// the restart).
    fn finish_saving(&mut self) {
        let deadline = Instant::now() + Duration::from_secs(5);
        while self.saver.is_busy() && self.saver.finished().is_none() && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(1));
        }
        for (id, job) in &mut self.jobs {
            if !matches!(job.state, JobState::ToSave { .. }) {
                continue;
            }
            if let JobState::ToSave { graph, key } =
                std::mem::replace(&mut job.state, JobState::Done)
                && let Err(e) = save_graph(&self.store, *id, &graph, &key)
            {
                error!(job = id, error = %e, "saving the graph artifact failed");
            }
        }
    }

    /// Picks up what a previous run left: published graphs are done, built ones are
    /// (re)published, stored shards are reloaded.
    fn recover(&mut self) {
        for id in self.store.jobs() {
            if self.store.is_published(id) {
                self.jobs.insert(id, Job::new(JobState::Done));
                continue;
            }
            if !self.store.has_job(id) {
                continue;
            }
            if self.store.artifact_path(id).is_file() {
                info!(job = id, "graph built before a restart: publishing it");
                self.jobs.insert(id, Job::new(JobState::Due(None)));
                continue;
            }
            match self.store.read_job(id) {
                Ok(stored) => {
                    let n = stored.meta.shard_count;
                    let mut shards = JobShards::new(n);
                    for s in 0..n {
                        if let Ok(Some(g)) = self.store.read_shard(id, s, n) {
                            shards.set_complete(s, g);
                        }
                    }
                    info!(
                        job = id,
                        shards = shards.complete(),
                        of = n,
                        "resuming a job after a restart"
                    );
                    let done = shards.done();
                    let mut job = Job::new(JobState::Collecting {
                        shards,
                        since: Instant::now(),
                    });
                    job.stored = Some(stored);
                    self.jobs.insert(id, job);
                    if done {
                        self.merge(id);
                    }
                }
                Err(e) => warn!(job = id, error = %e, "cannot resume a stored job"),
            }
        }
    }

    /// Completes, from the store, every shard of a collecting job that its shard has
    /// finished publishing (no `pending-<i>` mark) but whose batches did not all arrive
    /// here (e.g. the last batch was discarded while this service was slow).
    fn sweep(&mut self) {
        let mut done = Vec::new();
        let mut abandoned = Vec::new();
        for (id, job) in &mut self.jobs {
            let JobState::Collecting { shards, since } = &mut job.state else {
                continue;
            };
            if since.elapsed() < SWEEP_PERIOD {
                continue;
            }
            if self.store.is_abandoned(*id) {
                // Failed for good or cancelled: the missing shards never come.
                abandoned.push(*id);
                continue;
            }
            let n = shards.shard_count;
            for s in 0..n {
                if shards.is_complete(s) || self.store.is_pending(*id, s) {
                    continue;
                }
                if let Ok(Some(g)) = self.store.read_shard(*id, s, n) {
                    warn!(
                        job = id,
                        shard = s,
                        "shard finished but its batches are missing here; read from the store"
                    );
                    shards.set_complete(s, g);
                }
            }
            if shards.done() {
                done.push(*id);
            }
        }
        for id in abandoned {
            info!(
                job = id,
                "dropping the shards held for a failed or cancelled job"
            );
            if let Some(job) = self.jobs.get_mut(&id) {
                job.state = JobState::Failed;
                job.stored = None;
            }
        }
        for id in done {
            self.merge(id);
        }
    }

    /// Prunes the store on the save thread when it is idle and holds more than
    /// `keep_jobs` jobs (see [`prune_jobs`]).
    fn prune_late(&mut self) {
        if self.keep_jobs == 0
            || self.saver.is_busy()
            || self
                .in_state(|s| matches!(s, JobState::ToSave { .. }))
                .is_some()
            || self.store.jobs().len() <= self.keep_jobs
        {
            return;
        }
        let (store, keep) = (self.store.clone(), self.keep_jobs);
        if let Err(e) = self.saver.start_background("prune", move || {
            prune_jobs(&store, keep);
            (PRUNE, Ok(()))
        }) {
            warn!(error = %e, "cannot start pruning the job store");
        }
    }

    /// Adds batch `h` (its grasps `grasps`, still in the sample) to its job, if the job
    /// is collecting; a batch of a job in any later state is ignored.
    fn add_batch(&mut self, h: &WireHeader, grasps: &[Grasp]) {
        let id = h.job_id;
        if !self.jobs.contains_key(&id) {
            let mut job = Job::new(JobState::Collecting {
                shards: JobShards::new(h.shard_count),
                since: Instant::now(),
            });
            // Read now, off the job's critical path (the last shard is still coming).
            match self.store.read_job(id) {
                Ok(stored) => job.stored = Some(stored),
                Err(e) => debug!(job = id, error = %e, "job not readable yet; the build reads it"),
            }
            self.jobs.insert(id, job);
        }
        let Some(job) = self.jobs.get_mut(&id) else {
            return;
        };
        let JobState::Collecting { shards, .. } = &mut job.state else {
            debug!(
                job = id,
                shard = h.shard,
                seq = h.seq,
                state = job.state.name(),
                "batch of a job past collecting ignored"
            );
            return;
        };
        if shards.shard_count != h.shard_count {
            warn!(
                job = id,
                got = h.shard_count,
                expected = shards.shard_count,
                "batch with another shard count ignored"
            );
            return;
        }
        // The batch out of its sample (grasp-enum sends only feasible grasps; the merge
        // drops any other, as it does for the shard files, which hold them all).
        let added = shards.add(h.shard, h.seq, h.total, h.is_last(), grasps.to_vec());
        match added {
            Added::Duplicate => {
                debug!(
                    job = id,
                    shard = h.shard,
                    seq = h.seq,
                    "duplicate batch ignored"
                );
                return;
            }
            Added::Gap => match self.store.read_shard(id, h.shard, h.shard_count) {
                Ok(Some(g)) => {
                    warn!(
                        job = id,
                        shard = h.shard,
                        "batches were dropped; shard read from the store"
                    );
                    shards.set_complete(h.shard, g);
                }
                // The shard file is written after the batches: the sweep reads it later.
                Ok(None) => warn!(
                    job = id,
                    shard = h.shard,
                    "batches were dropped; the shard is read from the store once stored"
                ),
                other => {
                    error!(job = id, shard = h.shard, result = ?other.err(), "batches were dropped and the shard file is unreadable");
                }
            },
            Added::New => {}
        }
        if shards.is_complete(h.shard) {
            let mut ev = JobEvent::new(JobPhase::Collecting, id);
            ev.count = shards.complete();
            ev.total = shards.shard_count;
            self.events.send(ev);
        }
        if shards.done() {
            self.merge(id);
        }
    }

    /// A collecting job whose shards are all in becomes due: the build thread merges
    /// its shards into the unsharded order and builds.
    fn merge(&mut self, id: u64) {
        let Some(job) = self.jobs.get_mut(&id) else {
            return;
        };
        if !matches!(job.state, JobState::Collecting { .. }) {
            return;
        }
        let JobState::Collecting { shards, .. } =
            std::mem::replace(&mut job.state, JobState::Due(None))
        else {
            return;
        };
        job.state = JobState::Due(Some(Merged {
            shard_count: shards.shard_count,
            shards: shards.take(),
        }));
    }

    /// Publishes a built (or loaded) graph and queues its artifact for saving, or
    /// reports the job failed.
    fn built(&mut self, id: u64, result: Result<Built, JobError>) {
        let built = match result {
            Ok(b) => b,
            Err(e) => return self.failed(id, &e),
        };
        if let Err(e) = self.finish(id, &built, built.started) {
            if built.unsaved.is_some() {
                self.store.clear_built(id);
            }
            return self.failed(id, &e);
        }
        let state = match built.unsaved {
            Some(key) => JobState::ToSave {
                graph: Box::new(built.graph),
                key,
            },
            None => {
                if let Err(e) = self.store.mark_published(id) {
                    warn!(job = id, error = %e, "cannot record the graph as published");
                }
                JobState::Done
            }
        };
        if let Some(job) = self.jobs.get_mut(&id) {
            job.state = state;
        }
    }

    fn failed(&mut self, id: u64, e: &JobError) {
        error!(job = id, error = %e, "building the graph failed");
        let mut ev = JobEvent::new(JobPhase::Failed, id);
        ev.error = ErrorResponse::new(ErrorCode::Internal, &e.to_string());
        self.events.send(ev);
        let job = self
            .jobs
            .entry(id)
            .or_insert_with(|| Job::new(JobState::Failed));
        job.state = JobState::Failed;
        job.stored = None;
    }

    /// Publishes the built graph of `job` (its artifact is saved afterwards).
    fn finish(&mut self, job: u64, built: &Built, started: Instant) -> Result<(), JobError> {
        let t = Instant::now();
        self.publish(job, built)?;
        let edges = &built.graph.edges;
        let publish_us = t.elapsed().as_micros() as u64;
        let mut ev = JobEvent::new(JobPhase::Ready, job);
        ev.count = edges.as_parts().0.len().saturating_sub(1) as u32;
        ev.total = edges.num_edges() as u32;
        ev.elapsed_us = started.elapsed().as_micros() as u64;
        self.events.send(ev);
        self.wake_graph_readers();
        info!(
            job,
            nodes = ev.count,
            edges = ev.total,
            ms = started.elapsed().as_millis() as u64,
            publish_us,
            "graph published"
        );
        Ok(())
    }
}
