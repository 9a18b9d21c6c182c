//! graph-build service: collects every shard of a job from `pingrip/grasp-details`
//! (deduplicated by job, shard and seq, so a restarted grasp-enum republishing a shard
//! changes nothing), merges them into the unsharded order (earlier batches are converted
//! as they arrive, while the other shards still run; the batch that completes a job of
//! up to `--loop-merge-max` grasps is merged on the loop, straight from its
//! shared-memory sample, larger jobs on the build thread), computes the ICS/δ* of every
//! feasible grasp and the dominance graph, marks the job `built` and publishes the
//! graph: CSR offsets and targets on `pingrip/graph`, node records on
//! `pingrip/graph-nodes`, then the `pingrip/graph-ready` event and a `Ready`
//! [`JobEvent`](pingrip_wire::pipeline::JobEvent). Only then does a second thread save
//! the artifact to the job store and mark the job `published`, off the job's critical
//! path (path-search, asked for a `built` graph whose artifact is not there yet, waits
//! for it).
//!
//! **Restart.** Batches live in memory only, but every shard also reaches the job store:
//! grasp-enum writes its file once the job's graph is published, or `--persist-after-ms`
//! (250 ms) after publishing the shard at the latest, and only then removes its
//! `pending-<i>` mark. A restarted graph-build reloads the stored shards of unfinished
//! jobs (a shard not yet written is picked up by the sweep below once its file is in),
//! republishes a graph whose artifact is saved but not marked published, rebuilds (and
//! republishes) one that was published but not yet saved, and ignores batches of jobs
//! marked published. Batches that never arrive (discarded
//! while this service was slow) are recovered the same way: a shard whose last batch
//! came with gaps, or that finished publishing (no `pending-<i>` mark) without all its
//! batches arriving, is read from its shard file (swept once a second).
//!
//! A small job's graph (of a job merged on the loop, with a node bound of at most
//! `--loop-build-max`) is built on the loop as soon as its last batch is in, reading
//! that batch's wire records in their sample and the earlier batches as converted on
//! arrival, and published right after: no thread to start, no wake-up to wait for, no
//! copy before the build. The grasps are copied into the graph's own list (for its
//! artifact) after the publish. A larger graph is built on a worker thread, so the loop
//! keeps heartbeating and collecting while it runs.
#![warn(missing_docs)]

pub mod collect;
mod service;

use std::process::ExitCode;

use pingrip_runtime::{CommonArgs, RuntimeError, ServiceConfig, Shutdown, StopReason};

pub use service::GraphBuild;

/// Configuration of graph-build (its command line). [`Default`] is the defaults below.
#[derive(Debug, Clone, PartialEq, Eq, clap::Args)]
pub struct GraphBuildConfig {
    /// Store and test hook.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Finished jobs (graph published, every shard stored) kept in the job store; older
    /// ones are removed after each new graph is saved ([`JobStore::prune`]). 0 keeps
    /// every job.
    ///
    /// [`JobStore::prune`]: pingrip_store::JobStore::prune
    #[arg(long, env = "PINGRIP_KEEP_JOBS", default_value_t = KEEP_JOBS)]
    pub keep_jobs: usize,
    /// The largest job (grasps, feasible or not) whose shards are merged on the service
    /// loop, the job's last batch straight from its sample; larger ones are merged on
    /// the build thread, so the loop keeps heartbeating.
    #[arg(long, env = "PINGRIP_LOOP_MERGE_MAX", default_value_t = LOOP_MERGE_MAX)]
    pub loop_merge_max: usize,
    /// The largest graph built on the service loop, right after the merge and followed
    /// at once by its publish, as a bound of its nodes: grasps × K² (each grasp has at
    /// most K² shifts). Larger ones (and jobs merged on the build thread) are built on
    /// the build thread, so the loop keeps heartbeating. 0 builds every graph on the
    /// build thread.
    #[arg(long, env = "PINGRIP_LOOP_BUILD_MAX", default_value_t = LOOP_BUILD_MAX)]
    pub loop_build_max: usize,
}

/// Default of [`GraphBuildConfig::keep_jobs`].
pub const KEEP_JOBS: usize = 32;

/// Default of [`GraphBuildConfig::loop_merge_max`]: 64 Ki grasps (20 MB, a merge of a
/// few milliseconds).
pub const LOOP_MERGE_MAX: usize = 1 << 16;

/// Default of [`GraphBuildConfig::loop_build_max`]: a bound of 1 Mi nodes. It takes in
/// the IPC bench's job (the tetrahedron's 4 244 grasps on a 4×4 plate: bound 68 Ki,
/// 35 Ki nodes) and the demo's (the deployed 8×8 plate: bound 272 Ki, 200 Ki nodes),
/// whose builds stay far inside any heartbeat deadline.
pub const LOOP_BUILD_MAX: usize = 1 << 20;

impl Default for GraphBuildConfig {
    fn default() -> Self {
        pingrip_runtime::defaults()
    }
}

impl GraphBuildConfig {
    /// The defaults, storing under `data_dir`.
    pub fn with_data_dir(data_dir: impl Into<std::path::PathBuf>) -> Self {
        Self {
            common: CommonArgs::new(data_dir),
            ..Self::default()
        }
    }
}

/// Runs the service until a stop.
pub fn run(
    service: &ServiceConfig,
    config: GraphBuildConfig,
    shutdown: &Shutdown,
) -> Result<StopReason, RuntimeError> {
    pingrip_runtime::run::<GraphBuild>(service, config, shutdown)
}

/// The whole `main` of `pingrip-graph-build`.
pub fn main() -> ExitCode {
    let (service, config) = pingrip_runtime::parse_args::<GraphBuildConfig>(
        "pingrip-graph-build",
        "pingrip manipulation-graph builder",
    );
    pingrip_runtime::keep_freed_memory();
    pingrip_runtime::serve(|shutdown| run(&service, config, shutdown))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_are_the_command_lines() {
        let cfg = GraphBuildConfig::default();
        assert_eq!(
            (cfg.keep_jobs, cfg.loop_merge_max, cfg.loop_build_max),
            (KEEP_JOBS, LOOP_MERGE_MAX, LOOP_BUILD_MAX)
        );
    }
}
