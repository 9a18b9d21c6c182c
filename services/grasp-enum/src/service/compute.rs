//! The shard's work on its worker and persist threads: enumerating (or reloading) a
//! shard under the cell's budget, and writing a published one.
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

use pingrip_planner::Enumeration;
use pingrip_planner::Grasp;
use pingrip_planner::WorkPlan;
use pingrip_planner::{Budget, Limit, Partial};
use pingrip_runtime::{Hook, RuntimeError, WorkerPanic};
use pingrip_store::{JobStore, StoreError, StoredJob};
use tracing::{debug, info};

use super::handout::Handout;
use crate::admission::{Admitted, Sample, options};

/// Why a shard's work failed.
#[derive(Debug, thiserror::Error)]
pub(super) enum ShardError {
    /// The enumeration stopped at a limit of the job's budget, or at a cancel.
    #[error("stopped at the {} after {:.1} s ({} of {} work units)",
            limit_words(.0.limit), .0.seconds, .0.units_done, .0.units_total)]
    Stopped(Partial),
    /// The job store failed.
    #[error(transparent)]
    Store(#[from] StoreError),
    /// Publishing the batches failed.
    #[error(transparent)]
    Publish(#[from] RuntimeError),
    /// The worker thread panicked.
    #[error(transparent)]
    Panic(#[from] WorkerPanic),
}

impl ShardError {
    /// Whether the same work would fail again (a budget, a cancel): the job then fails
    /// for good. The others (a store or publish error, a panic) leave it pending, and a
    /// restart tries again.
    pub(super) fn for_good(&self) -> bool {
        matches!(self, ShardError::Stopped(_))
    }
}

/// The words of the limit an enumeration stopped at.
fn limit_words(limit: Limit) -> &'static str {
    match limit {
        Limit::Time => "time budget (jobs.max-seconds)",
        Limit::Grasps => "grasp budget (jobs.max-grasps)",
        Limit::Memory => "memory budget (jobs.max-memory-mib)",
        Limit::Cancelled => "cancel",
    }
}

/// What watches a share's run on the worker: its budget, its stop flag (a cancelled or
/// abandoned job), the test hook, and the counters the loop reports as progress.
#[derive(Debug, Clone)]
pub(super) struct Watch {
    pub(super) budget: Budget,
    pub(super) stop: Arc<AtomicBool>,
    pub(super) hook: Hook,
    pub(super) progress: Arc<ShareProgress>,
}

/// A running share's progress, in the work plan's estimated cost: the units it has
/// finished (its own and those it took from others; a unit its admission ran counts
/// once its result is taken) of the whole job's. The shards' parts add up to the job.
#[derive(Debug, Default)]
pub(super) struct ShareProgress {
    pub(super) done: AtomicU64,
    pub(super) total: AtomicU64,
}

impl ShareProgress {
    /// This share's progress in parts per million of the job (`None` before the work
    /// plan is known).
    pub(super) fn parts_per_million(&self) -> Option<u32> {
        let total = self.total.load(Ordering::Relaxed);
        let done = self.done.load(Ordering::Relaxed).min(total);
        let whole = u128::from(pingrip_wire::pipeline::PROGRESS_WHOLE);
        (total > 0).then(|| (u128::from(done) * whole / u128::from(total)) as u32)
    }
}

/// A published shard to write: job, shard count, grasps.
pub(super) type ShardWrite = (u64, u32, Vec<Grasp>);

/// A shard computed (or reloaded) by the worker.
#[derive(Debug)]
pub(super) struct Computed {
    pub(super) job: u64,
    pub(super) shards: u32,
    pub(super) grasps: Vec<Grasp>,
    /// Read back from the store (nothing to write after publishing).
    pub(super) stored: bool,
    pub(super) started: Instant,
}

/// Enumerates shard `shard` of `job` (or reloads the stored shard); runs on the worker
/// thread. `accepted` is the job as just accepted and admitted (else it is read from
/// the store). The enumeration stops at the cell's `budget` or once `stop` is set.
/// The shard file is written after publishing ([`GraspEnum::poll`]), off the job's
/// critical path; until then `pending-<i>` keeps the shard owed.
pub(super) fn compute_shard(
    store: &JobStore,
    pool: &rayon::ThreadPool,
    (job, shard): (u64, u32),
    accepted: Option<(StoredJob, Box<Admitted>)>,
    watch: &Watch,
) -> Result<Computed, ShardError> {
    let started = Instant::now();
    // A first attempt (the job as just admitted) may take other shards' chunks.
    let steal = accepted.is_some();
    let (stored, prepared) = match accepted {
        Some((s, a)) => (s, Some(a)),
        None => (store.read_job(job)?, None),
    };
    let shards = stored.meta.shard_count;
    if let Some(g) = store.read_shard(job, shard, shards)? {
        info!(job, grasps = g.len(), "republishing the stored shard");
        return Ok(Computed {
            job,
            shards,
            grasps: g,
            stored: true,
            started,
        });
    }
    let gripper = &stored.meta.gripper;
    // An admitted job hands on the units its admission sampled: they are not run again.
    let (prep, plan, known) = match prepared {
        Some(a) => {
            let known = match a.sample {
                Sample::Part(known) => known,
                Sample::Whole(_) => Vec::new(),
            };
            (a.prep, a.plan, known)
        }
        None => {
            let prep = pingrip_planner::PreparedPart::new(&stored.part, gripper);
            let plan = WorkPlan::new(&prep, gripper.grid);
            (prep, plan, Vec::new())
        }
    };
    let opts = options(shard, shards, watch.budget);
    let progress = &watch.progress;
    progress.total.store(plan.total_cost(), Ordering::Relaxed);
    let run = Enumeration::new(&prep, gripper, &plan, &opts)
        .cancel(Some(&watch.stop))
        .progress(Some(&progress.done));
    // One thread: enumerate on this (new) worker thread, which the scheduler places on
    // the idlest core, rather than wake the pool's thread wherever it last ran.
    // With several instances, the work is handed out on demand between them
    // ([`super::handout`]).
    let handout = (shards > 1)
        .then(|| Handout::open(store, &plan, (job, shard, shards)))
        .transpose()?;
    let enumerate = |parallel: bool| match &handout {
        Some(h) => h.run(&run, (parallel, steal), run.by_unit(known), &watch.hook),
        None => Ok(run.run_with_known(parallel, known)),
    };
    let set = if pool.current_num_threads() > 1 {
        pool.install(|| enumerate(true))
    } else {
        enumerate(false)
    }?;
    if let Some(p) = set.partial {
        // Part of a shard's grasps would make a graph with missing edges: fail the job.
        return Err(ShardError::Stopped(p));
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
pub(super) fn persist_shard(
    store: &JobStore,
    job: u64,
    shard: u32,
    shards: u32,
    grasps: &[Grasp],
) -> Result<(), StoreError> {
    let t = Instant::now();
    store.write_shard(job, shard, shards, grasps)?;
    store.clear_pending(job, shard)?;
    debug!(job, us = t.elapsed().as_micros() as u64, "shard stored");
    Ok(())
}
