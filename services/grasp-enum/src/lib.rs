//! grasp-enum service: one shard of the grasp enumeration of each job.
//!
//! Instance `i` of `N` (from the supervisor, `PINGRIP_INSTANCE`/`PINGRIP_INSTANCE_COUNT`)
//! takes every job from `pingrip/jobs`, validates it (schema version, size limit,
//! gripper, mesh; a rejection goes back as a `Failed`
//! [`JobEvent`](pingrip_wire::pipeline::JobEvent)), stores it in the job store
//! (`pingrip_store`), enumerates its share of the work units (a bottom and the first pin
//! face of its triples, dealt out to the shards by estimated cost:
//! `pingrip_planner::WorkPlan::shard`, cut into [`CHUNKS_PER_SHARD`] chunks that an
//! instance out of work takes from another's end, see `service/handout.rs`; on a
//! worker: started as soon as the job is validated, overlapping the store writes; on the
//! loop: once stored), publishes
//! the feasible ones as zero-copy `[Grasp]` batches on `pingrip/grasps` (the
//! `ShardDone` event counts every grasp and the infeasible ones by reason; header: job,
//! shard, seq/total, `LAST` on the last batch; a shard without grasps sends one empty
//! batch),
//! and then writes the shard file on a second thread: once the job's graph is
//! published (the store's `published` mark: its artifact is saved, so graph-build and
//! the clients are done with the job), or [`GraspEnumConfig::persist_after`] after
//! publishing at the latest. Written at once, the file took the cores that the rest of
//! the job needed (graph-build's loop, its merge, the client's copy of the graph), even
//! at `SCHED_IDLE`.
//!
//! **Admission** ([`admission`]). A new job's share is estimated before it starts (the
//! planner's estimate over a sample of its units, at most
//! [`GraspEnumConfig::admission_sample_ms`]) and refused, with the limit and the
//! estimate, when it is over the cell's budget ([`GraspEnumConfig::budget`], the
//! deployment's `[jobs]`); the refused job is marked failed in the store so that no other
//! shard works on it. A small share is sampled whole and those grasps are published as
//! its result. The enumeration runs under the same budget and fails the job past it.
//!
//! **Attempts.** Each start of a share is an attempt in the store
//! (`pingrip_store::Attempts`); an attempt found still running at the next start ended
//! in a kill, a crash or a hang. At `--max-attempts` such deaths, or at one refused
//! allocation (the process's memory limit, noted by `pingrip_runtime::NotingAlloc`),
//! the job is marked failed with the reason and never resumed. A job header with
//! `flags::CANCELLED` stops the share (the enumeration checks a stop flag), marks the job
//! cancelled and answers `Cancelled`.
//!
//! **Restart.** Before acknowledging a job, the shard records `pending-<i>` in the job
//! store; the mark goes only once the shard is published *and* its file written. A
//! restarted instance resumes those jobs (republishing the stored shard, or recomputing
//! it when the file was not written yet), which graph-build deduplicates by (job,
//! shard, seq). A shard that was down when a job was
//! published gets it again from the client, which repeats a job until every shard
//! accepted it; a shard that already holds the job only acknowledges the repeat.
//!
//! A small job is enumerated whole by its admission (its estimate is then exact, see
//! [`admission`]); any other job goes to a worker thread ([`pingrip_runtime::Worker`])
//! at background priority, as do the enumeration pool's threads. The loop keeps
//! heartbeating and accepting jobs meanwhile. Publishing waits for a full subscriber queue for at
//! most [`pingrip_runtime::BACKPRESSURE_WAIT`].
//!
//! What every pipeline service shares is not here: the job store is `pingrip_store`,
//! the planner ↔ wire conversions `pingrip_wire_convert`, and the common options,
//! worker, test hook and ports `pingrip_runtime`.
#![warn(missing_docs)]

pub mod admission;
mod service;

use std::process::ExitCode;
use std::time::Duration;

use pingrip_planner::Budget;
use pingrip_runtime::{CommonArgs, RuntimeError, ServiceConfig, Shutdown, StopReason};

pub use service::GraspEnum;

/// Chunks each shard's work units are cut into, to be handed out on demand between the
/// instances: a chunk is the most work an instance can be left alone with at the end of
/// a job (1/64 of a share: 0.1 s of a 6 s CAD share).
pub const CHUNKS_PER_SHARD: usize = 64;

/// Configuration of a grasp-enum instance (its command line; the shard is the
/// runtime's instance). [`Default`] is the defaults below.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct GraspEnumConfig {
    /// Store and test hook.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Grasps per published batch, 320 bytes each (fewer, larger batches wake the
    /// receivers less; each batch is one shared-memory sample).
    #[arg(long, env = "PINGRIP_BATCH_SIZE", default_value_t = BATCH_SIZE)]
    pub batch_size: usize,
    /// Largest part file accepted (bytes).
    #[arg(long, default_value_t = 16 << 20)]
    pub max_part_bytes: usize,
    /// Enumeration threads of this instance; 0 shares the machine's cores evenly among
    /// the instances ([`GraspEnumConfig::enumeration_threads`]).
    #[arg(long, env = "PINGRIP_GRASP_THREADS", default_value_t = 0)]
    pub threads: usize,
    /// Write a published shard's file once its graph is out, or after this long at the
    /// latest (ms; 0: at once). The loop checks at least once a heartbeat period; until
    /// the file is written, a restarted graph-build waits for it (its sweep reads it
    /// then).
    #[arg(long, env = "PINGRIP_PERSIST_AFTER_MS", default_value_t = PERSIST_AFTER_MS)]
    pub persist_after_ms: u64,
    /// A job whose work killed or hung this instance this many times is marked failed
    /// and never resumed (the deployment's `jobs.max-attempts`).
    #[arg(long, env = "PINGRIP_MAX_ATTEMPTS", default_value_t = 2)]
    pub max_attempts: u32,
    /// Enumeration time of this instance's share of a job (s): a job estimated over it
    /// is refused, one that runs over it fails (`jobs.max-seconds`).
    #[arg(long, env = "PINGRIP_JOB_MAX_SECONDS", default_value_t = 300.0)]
    pub job_max_seconds: f64,
    /// Grasps of this instance's share of a job (`jobs.max-grasps`).
    #[arg(long, env = "PINGRIP_JOB_MAX_GRASPS", default_value_t = 5_000_000)]
    pub job_max_grasps: u64,
    /// Memory of this instance's share of a job: its grasps and prepared part (MiB,
    /// `jobs.max-memory-mib`).
    #[arg(long, env = "PINGRIP_JOB_MAX_MEMORY_MIB", default_value_t = 2048)]
    pub job_max_memory_mib: u64,
    /// Convex faces of a job's part: more is refused at once, before the estimate
    /// (`jobs.max-faces`).
    #[arg(long, env = "PINGRIP_JOB_MAX_FACES", default_value_t = 2000)]
    pub job_max_faces: u64,
    /// How long admission samples a job's work for its estimate (ms) at most.
    #[arg(long, default_value_t = ADMISSION_SAMPLE_MS)]
    pub admission_sample_ms: u64,
    /// How often a running share reports its progress to the job's submitter (ms): a
    /// `Progress` job event, then one more when the share is done. The loop sends it at
    /// its next wake-up after that time (at most a heartbeat period later).
    #[arg(long, default_value_t = PROGRESS_MS)]
    pub progress_ms: u64,
}

/// Default of [`GraspEnumConfig::progress_ms`].
pub const PROGRESS_MS: u64 = 500;

/// Default of [`GraspEnumConfig::admission_sample_ms`].
pub const ADMISSION_SAMPLE_MS: u64 = 200;

/// Default of [`GraspEnumConfig::batch_size`]: 4 096 grasps, 1.2 MB, so that a shard of
/// the demo's job is one batch: one loan, send and wake-up, and graph-build converts it
/// in one go (BENCHMARKS.md, "The demo job: what each design choice bought"). The
/// publisher's pool reserves the space for every queued batch, but iceoryx2 reuses freed
/// samples first, so only the batches in flight occupy memory.
pub const BATCH_SIZE: usize = 4096;

/// Default of [`GraspEnumConfig::persist_after_ms`].
pub const PERSIST_AFTER_MS: u64 = 250;

impl Default for GraspEnumConfig {
    fn default() -> Self {
        pingrip_runtime::defaults()
    }
}

impl GraspEnumConfig {
    /// The defaults, storing under `data_dir`.
    pub fn with_data_dir(data_dir: impl Into<std::path::PathBuf>) -> Self {
        Self {
            common: CommonArgs::new(data_dir),
            ..Self::default()
        }
    }

    /// The cell's budget for this instance's share of one job.
    pub fn budget(&self) -> Budget {
        Budget {
            max_seconds: Some(self.job_max_seconds),
            max_grasps: Some(self.job_max_grasps),
            max_memory: Some(self.job_max_memory_mib.saturating_mul(1 << 20)),
        }
    }

    /// The longest wait for a shard's graph before its file is written anyway.
    pub fn persist_after(&self) -> Duration {
        Duration::from_millis(self.persist_after_ms)
    }

    /// [`Self::progress_ms`] as a duration.
    pub fn progress_every(&self) -> Duration {
        Duration::from_millis(self.progress_ms)
    }

    /// The enumeration threads: `threads`, or for 0 the available cores divided by the
    /// `instances` (at least one). N instances on one machine then use its cores
    /// once, instead of N thread pools of every core competing for them.
    pub fn enumeration_threads(&self, instances: u32) -> usize {
        if self.threads > 0 {
            return self.threads;
        }
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        (cores / instances.max(1) as usize).max(1)
    }
}

/// Runs shard `service.instance` until a stop (signal, stop event,
/// `shutdown.request()`).
pub fn run(
    service: &ServiceConfig,
    config: GraspEnumConfig,
    shutdown: &Shutdown,
) -> Result<StopReason, RuntimeError> {
    pingrip_runtime::run::<GraspEnum>(service, config, shutdown)
}

/// The whole `main` of `pingrip-grasp-enum`.
pub fn main() -> ExitCode {
    let (service, config) = pingrip_runtime::parse_args::<GraspEnumConfig>(
        "pingrip-grasp-enum",
        "pingrip grasp enumeration shard",
    );
    pingrip_runtime::keep_freed_memory();
    pingrip_runtime::serve(|shutdown| run(&service, config, shutdown))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn instances_share_the_cores_and_an_explicit_count_wins() {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let mut cfg = GraspEnumConfig::with_data_dir("/nonexistent");
        assert_eq!(cfg.enumeration_threads(2), (cores / 2).max(1));
        assert_eq!(cfg.enumeration_threads(64), 1, "never zero threads");
        assert_eq!(cfg.enumeration_threads(1), cores);
        cfg.threads = 3;
        assert_eq!(cfg.enumeration_threads(1), 3);
    }

    #[test]
    fn the_defaults_are_the_command_lines() {
        let cfg = GraspEnumConfig::default();
        assert_eq!(cfg.batch_size, BATCH_SIZE);
        assert_eq!(cfg.persist_after(), Duration::from_millis(PERSIST_AFTER_MS));
        assert_eq!(
            cfg.common.data_dir,
            std::path::Path::new("/var/tmp/pingrip")
        );
    }
}
