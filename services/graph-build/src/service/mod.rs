//! The graph-build handler.
use std::collections::{BTreeMap, BTreeSet};
use std::time::{Duration, Instant};

use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::AllocationStrategy;
use pingrip_planner::graph::ManipulationGraph;
use pingrip_planner::graph::nodes::NodeSet;
use pingrip_runtime::{
    Context, Handler, HandlerResult, Hook, Ipc, JobEventSender, Setup, Work, Worker, catalog,
    iox_err, unwoken,
};
use pingrip_store::{JobStore, StoredJob};
use pingrip_wire::pipeline::{GRASP_DETAILS, GraspDetail, JobEvent, JobPhase};
use pingrip_wire::services as names;
use pingrip_wire::{ErrorCode, ErrorResponse, GraphNode, MessageKind, WireHeader};
use pingrip_wire_convert::{from_detail, merged_items, to_grasps};
use tracing::{debug, error, info, warn};

use crate::GraphBuildConfig;
use crate::collect::{Added, JobShards};

mod in_place;
mod publish;
mod work;

use publish::Edges;

use work::{Built, Grasps, Merged, build_graph, pieces_of, prune_jobs, save_graph};

/// The graph-build service (see the crate docs).
#[derive(Debug)]
pub struct GraphBuild {
    store: JobStore,
    /// Finished jobs kept in the store ([`GraphBuildConfig::keep_jobs`]).
    keep_jobs: usize,
    /// [`GraphBuildConfig::loop_merge_max`].
    loop_merge_max: usize,
    /// [`GraphBuildConfig::loop_build_max`].
    loop_build_max: usize,
    batches: Subscriber<Ipc, [GraspDetail], WireHeader>,
    graph: Publisher<Ipc, [u32], WireHeader>,
    graph_wake: Notifier<Ipc>,
    nodes: Publisher<Ipc, [GraphNode], WireHeader>,
    nodes_wake: Notifier<Ipc>,
    ready: Notifier<Ipc>,
    events: JobEventSender,
    jobs: BTreeMap<u64, (JobShards, Instant)>,
    /// Jobs whose shards are all in, merged: to build.
    merged: BTreeMap<u64, Merged>,
    /// The stored job (part, gripper) of jobs being collected, read when their first
    /// batch arrives (while the other shards still run) rather than by the build.
    stored: BTreeMap<u64, StoredJob>,
    /// Last sweep of the store for shards whose batches did not all arrive.
    swept: Instant,
    /// Jobs whose graph is published: their batches are ignored.
    finished: BTreeSet<u64>,
    /// Jobs to build or publish now.
    due: BTreeSet<u64>,
    /// The job the worker builds.
    building: Option<u64>,
    worker: Worker<Result<Built, String>>,
    /// Saves artifacts of published graphs.
    saver: Worker<(u64, Result<(), String>)>,
    /// Published graphs waiting for `saver`.
    to_save: std::collections::VecDeque<(
        u64,
        ManipulationGraph,
        pingrip_planner::artifact::ArtifactKey,
    )>,
    hook: Hook,
}

/// How often, and after how long without completion, a job's missing shards are looked
/// up in the store.
const SWEEP_PERIOD: Duration = Duration::from_secs(1);

impl Handler for GraphBuild {
    type Config = GraphBuildConfig;

    fn setup(cfg: GraphBuildConfig, setup: &mut Setup<'_>) -> HandlerResult<Self> {
        let node = setup.node();
        let store = JobStore::open(&cfg.common.data_dir)?;
        let batches = catalog::grasp_details(node)?
            .subscriber_builder()
            .create()
            .map_err(iox_err("create grasp-details subscriber"))?;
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
        setup.wake_on(GRASP_DETAILS)?;
        let config = setup.config();
        let mut me = Self {
            graph_wake: setup.notifier(names::GRAPH)?,
            nodes_wake: setup.notifier(names::GRAPH_NODES)?,
            ready: setup.notifier(names::GRAPH_READY)?,
            events: JobEventSender::create(node)?,
            hook: Hook::new(
                cfg.common.test_hook_dir.clone(),
                &config.name,
                config.instance,
            ),
            store,
            keep_jobs: cfg.keep_jobs,
            loop_merge_max: cfg.loop_merge_max,
            loop_build_max: cfg.loop_build_max,
            batches,
            graph,
            nodes,
            jobs: BTreeMap::new(),
            merged: BTreeMap::new(),
            stored: BTreeMap::new(),
            finished: BTreeSet::new(),
            due: BTreeSet::new(),
            building: None,
            worker: Worker::with_waker(setup.waker()),
            saver: Worker::with_waker(setup.waker()),
            to_save: std::collections::VecDeque::new(),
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
            if self.add_batch(&h) != Some(Added::New) {
                continue;
            }
            let job = h.job_id;
            if self.jobs.get(&job).is_some_and(|(s, _)| s.done()) {
                // The job's last batch: merged straight from shared memory, so its grasps
                // are converted once, into the merged list.
                self.merge(job, Some((h.shard, h.seq, sample.payload())));
            } else if let Some((shards, _)) = self.jobs.get_mut(&job) {
                // Only feasible grasps enter the graph: convert just those.
                let grasps = sample
                    .payload()
                    .iter()
                    .filter(|d| d.feasible != 0)
                    .map(from_detail)
                    .collect();
                shards.fill(h.shard, h.seq, grasps);
            }
        }
        if self.swept.elapsed() >= SWEEP_PERIOD {
            self.swept = Instant::now();
            self.sweep();
            self.prune_late();
        }
        if let Some(result) = self.worker.finished() {
            work = Work::Busy;
            let job = self.building.take().unwrap_or_default();
            self.built(job, result.and_then(|r| r));
        }
        if let Some(result) = self.saver.finished() {
            work = Work::Busy;
            let (job, r) = result.unwrap_or_else(|e| (0, Err(e)));
            if let Err(e) = r {
                // Not `published`: a restart rebuilds the graph from the shards.
                error!(job, error = %e, "saving the graph artifact failed");
            }
        }
        if !self.saver.is_busy()
            && let Some((job, graph, key)) = self.to_save.pop_front()
        {
            work = Work::Busy;
            let (store, keep) = (self.store.clone(), self.keep_jobs);
            if let Err(e) = self.saver.start_background("save", move || {
                let saved = save_graph(&store, job, &graph, &key);
                if saved.is_ok() {
                    prune_jobs(&store, keep);
                }
                (job, saved)
            }) {
                self.store.clear_built(job);
                error!(job, error = %e, "cannot start the artifact writer");
            }
        }
        if !self.worker.is_busy()
            && let Some(job) = self.due.pop_first()
        {
            work = Work::Busy;
            let merged = self.merged.remove(&job);
            if let Some(m) = &merged {
                self.hook.point("build");
                let mut ev = JobEvent::new(JobPhase::Building, job);
                ev.count = m.shard_count;
                ev.total = m.shard_count;
                self.events.send(ev);
            }
            let store = self.store.clone();
            self.building = Some(job);
            // A large graph's build is heavy work: at background priority, so the plan
            // path and the service loops keep their cores meanwhile (issue 16).
            if let Err(e) = self
                .worker
                .start_background("build", move || build_graph(&store, job, merged))
            {
                self.building = None;
                self.failed(job, &format!("cannot start the worker: {e}"));
            }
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
    /// A graceful stop finishes saving published graphs (else they are rebuilt after
    /// the restart).
    fn finish_saving(&mut self) {
        let deadline = Instant::now() + Duration::from_secs(5);
        while self.saver.is_busy() && self.saver.finished().is_none() && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(1));
        }
        while let Some((job, graph, key)) = self.to_save.pop_front() {
            if let Err(e) = save_graph(&self.store, job, &graph, &key) {
                error!(job, error = %e, "saving the graph artifact failed");
            }
        }
    }

    /// Picks up what a previous run left: published graphs are done, built ones are
    /// (re)published, stored shards are reloaded.
    fn recover(&mut self) {
        for job in self.store.jobs() {
            if self.store.is_published(job) {
                self.finished.insert(job);
                continue;
            }
            if !self.store.has_job(job) {
                continue;
            }
            if self.store.artifact_path(job).is_file() {
                info!(job, "graph built before a restart: publishing it");
                self.due.insert(job);
                continue;
            }
            match self.store.read_job(job) {
                Ok(stored) => {
                    let n = stored.meta.shard_count;
                    let mut shards = JobShards::new(n);
                    for s in 0..n {
                        if let Ok(Some(g)) = self.store.read_shard(job, s, n) {
                            shards.set_complete(s, g);
                        }
                    }
                    info!(
                        job,
                        shards = shards.complete(),
                        of = n,
                        "resuming a job after a restart"
                    );
                    self.jobs.insert(job, (shards, Instant::now()));
                    self.stored.insert(job, stored);
                    if self.jobs.get(&job).is_some_and(|(s, _)| s.done()) {
                        self.merge(job, None);
                    }
                }
                Err(e) => warn!(job, error = %e, "cannot resume a stored job"),
            }
        }
    }

    /// Completes, from the store, every shard of an unfinished job that its shard has
    /// finished publishing (no `pending-<i>` mark) but whose batches did not all arrive
    /// here (e.g. the last batch was discarded while this service was slow).
    fn sweep(&mut self) {
        let mut done = Vec::new();
        let mut abandoned = Vec::new();
        for (job, (shards, since)) in &mut self.jobs {
            if since.elapsed() < SWEEP_PERIOD {
                continue;
            }
            if self.store.is_abandoned(*job) {
                // Failed for good or cancelled: the missing shards never come (issue 16).
                abandoned.push(*job);
                continue;
            }
            let n = shards.shard_count;
            for s in 0..n {
                if shards.is_complete(s) || self.store.is_pending(*job, s) {
                    continue;
                }
                if let Ok(Some(g)) = self.store.read_shard(*job, s, n) {
                    warn!(
                        job,
                        shard = s,
                        "shard finished but its batches are missing here; read from the store"
                    );
                    shards.set_complete(s, g);
                }
            }
            if shards.done() {
                done.push(*job);
            }
        }
        for job in abandoned {
            info!(
                job,
                "dropping the shards held for a failed or cancelled job"
            );
            self.jobs.remove(&job);
        }
        for job in done {
            self.merge(job, None);
        }
    }

    /// Prunes the store on the save thread when it is idle and holds more than
    /// `keep_jobs` jobs (see [`prune_jobs`]).
    fn prune_late(&mut self) {
        if self.keep_jobs == 0
            || self.saver.is_busy()
            || !self.to_save.is_empty()
            || self.store.jobs().len() <= self.keep_jobs
        {
            return;
        }
        let (store, keep) = (self.store.clone(), self.keep_jobs);
        if let Err(e) = self.saver.start_background("prune", move || {
            prune_jobs(&store, keep);
            (0, Ok(()))
        }) {
            warn!(error = %e, "cannot start pruning the job store");
        }
    }

    /// Adds batch `h` of an open job with a placeholder (the caller fills it or merges
    /// it, see [`JobShards::fill`]); `None` when the job is finished, being built or
    /// merged, or the batch does not fit it.
    fn add_batch(&mut self, h: &WireHeader) -> Option<Added> {
        let job = h.job_id;
        if self.finished.contains(&job)
            || self.building == Some(job)
            || self.merged.contains_key(&job)
            || (self.due.contains(&job) && !self.jobs.contains_key(&job))
        {
            debug!(
                job,
                shard = h.shard,
                seq = h.seq,
                "batch of a finished job ignored"
            );
            return None;
        }
        if !self.jobs.contains_key(&job) {
            // Read now, off the job's critical path (the last shard is still coming).
            match self.store.read_job(job) {
                Ok(stored) => {
                    self.stored.insert(job, stored);
                }
                Err(e) => debug!(job, error = %e, "job not readable yet; the build reads it"),
            }
        }
        let (shards, _) = self
            .jobs
            .entry(job)
            .or_insert_with(|| (JobShards::new(h.shard_count), Instant::now()));
        if shards.shard_count != h.shard_count {
            warn!(
                job,
                got = h.shard_count,
                expected = shards.shard_count,
                "batch with another shard count ignored"
            );
            return None;
        }
        let added = shards.add(h.shard, h.seq, h.total, h.is_last(), Vec::new());
        match added {
            Added::Duplicate => {
                debug!(job, shard = h.shard, seq = h.seq, "duplicate batch ignored");
                return Some(added);
            }
            Added::Gap => match self.store.read_shard(job, h.shard, h.shard_count) {
                Ok(Some(g)) => {
                    warn!(
                        job,
                        shard = h.shard,
                        "batches were dropped; shard read from the store"
                    );
                    shards.set_complete(h.shard, g);
                }
                // The shard file is written after the batches: the sweep reads it later.
                Ok(None) => warn!(
                    job,
                    shard = h.shard,
                    "batches were dropped; the shard is read from the store once stored"
                ),
                other => {
                    error!(job, shard = h.shard, result = ?other.err(), "batches were dropped and the shard file is unreadable");
                }
            },
            Added::New => {}
        }
        if shards.is_complete(h.shard) {
            let mut ev = JobEvent::new(JobPhase::Collecting, job);
            ev.count = shards.complete();
            ev.total = shards.shard_count;
            self.events.send(ev);
        }
        if added == Added::Gap && shards.done() {
            self.merge(job, None);
        }
        Some(added)
    }

    /// Merges the feasible grasps of a job whose shards are all in and makes it due:
    /// here, when its pieces hold at most [`GraphBuildConfig::loop_merge_max`] grasps,
    /// else on the worker. A job merged here whose graph is small enough
    /// ([`GraphBuildConfig::loop_build_max`]) is built and published here at once, from
    /// its grasps in place ([`GraphBuild::build_here`]). `last` is the batch that
    /// completed the job, still in its sample: (shard, seq, records), in place of its
    /// placeholder.
    fn merge(&mut self, job: u64, last: Option<(u32, u32, &[GraspDetail])>) {
        let Some((shards, _)) = self.jobs.remove(&job) else {
            return;
        };
        let at = Instant::now();
        let shard_count = shards.shard_count;
        let mut owned = shards.take();
        let size = owned.iter().flatten().map(Vec::len).sum::<usize>()
            + last.map_or(0, |(_, _, r)| r.len());
        let grasps = if size <= self.loop_merge_max {
            let items = merged_items(&pieces_of(&owned, last));
            if self
                .stored
                .get(&job)
                .is_some_and(|s| self.builds_here(s, items.len()))
                && let Some(stored) = self.stored.remove(&job)
            {
                debug!(
                    job,
                    grasps = items.len(),
                    us = at.elapsed().as_micros() as u64,
                    "shards ordered"
                );
                return self.build_here(job, shard_count, &items, &stored);
            }
            let grasps = to_grasps(&items);
            debug!(
                job,
                grasps = grasps.len(),
                us = at.elapsed().as_micros() as u64,
                "shards merged"
            );
            Grasps::Merged(grasps)
        } else {
            if let Some((shard, seq, records)) = last
                && let Some(p) = owned
                    .get_mut(shard as usize)
                    .and_then(|s| s.get_mut(seq as usize))
            {
                *p = records
                    .iter()
                    .filter(|d| d.feasible != 0)
                    .map(from_detail)
                    .collect();
            }
            Grasps::Pieces(owned)
        };
        self.merged.insert(
            job,
            Merged {
                grasps,
                shard_count,
                stored: self.stored.remove(&job),
            },
        );
        self.due.insert(job);
    }

    /// Publishes a built (or loaded) graph and queues its artifact for saving, or
    /// reports the job failed.
    fn built(&mut self, job: u64, result: Result<Built, String>) {
        let built = match result {
            Ok(b) => b,
            Err(e) => return self.failed(job, &e),
        };
        match self.finish(job, &built.graph.nodes, &built.graph.edges, built.started) {
            Ok(()) => match built.unsaved {
                Some(key) => self.to_save.push_back((job, built.graph, key)),
                None => {
                    if let Err(e) = self.store.mark_published(job) {
                        warn!(job, error = %e, "cannot record the graph as published");
                    }
                }
            },
            Err(e) => {
                if built.unsaved.is_some() {
                    self.store.clear_built(job);
                }
                self.failed(job, &e);
            }
        }
    }

    fn failed(&mut self, job: u64, e: &str) {
        error!(job, error = %e, "building the graph failed");
        let mut ev = JobEvent::new(JobPhase::Failed, job);
        ev.error = ErrorResponse::new(ErrorCode::Internal, e);
        self.events.send(ev);
        self.jobs.remove(&job);
        self.stored.remove(&job);
        self.finished.insert(job);
    }

    /// Publishes the built graph of `job` (its artifact is saved afterwards).
    fn finish(
        &mut self,
        job: u64,
        nodes: &NodeSet,
        edges: &impl Edges,
        started: Instant,
    ) -> Result<(), String> {
        let t = Instant::now();
        self.publish(job, nodes, edges)?;
        let publish_us = t.elapsed().as_micros() as u64;
        self.finished.insert(job);
        let mut ev = JobEvent::new(JobPhase::Ready, job);
        ev.count = edges.offsets().len().saturating_sub(1) as u32;
        ev.total = edges.num_edges() as u32;
        ev.elapsed_us = started.elapsed().as_micros() as u64;
        self.events.send(ev);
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
