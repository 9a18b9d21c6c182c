//! graph-build service: collects every shard of a job from `pingrip/grasps`
//! (deduplicated by job, shard and seq, so a restarted grasp-enum republishing a shard
//! changes nothing), copying each batch's feasible grasps out of its sample as it
//! arrives, while the other shards still run. Once every shard is in, the build thread
//! merges them into the unsharded order, computes the ICS/δ* of every grasp and the
//! dominance graph, and marks the job `built`; the loop publishes the graph: CSR offsets
//! and targets on `pingrip/graph`, node records on `pingrip/graph-nodes`, what plans
//! need of the grasps with the gripper on `pingrip/graph-grasps` (path-search plans on
//! these three), then the `pingrip/graph-ready` event and a `Ready`
//! [`JobEvent`](pingrip_wire::pipeline::JobEvent). Only then does a second thread save
//! the artifact to the job store and mark the job `published`, off the job's critical
//! path: the artifact is the crash cache, read by a path-search replica that restarted
//! since the graph went out and by the actuator's plan check. The loop itself never
//! builds, so it keeps heartbeating and collecting.
//!
//! **Restart.** Batches live in memory only, but every shard also reaches the job store:
//! grasp-enum writes its file once the job's graph is published, or `--persist-after-ms`
//! (250 ms) after publishing the shard at the latest, and only then removes its
//! `pending-<i>` mark. A restarted graph-build reloads the stored shards of unfinished
//! jobs (a shard not yet written is picked up by the sweep below once its file is in),
//! republishes a graph whose artifact is saved but not marked published, rebuilds (and
//! republishes) one that was published but not yet saved, and ignores batches of jobs
//! marked published. Batches that never arrive (discarded while this service was slow)
//! are recovered the same way: a shard whose last batch came with gaps, or that
//! finished publishing (no `pending-<i>` mark) without all its batches arriving, is read
//! from its shard file (swept once a second).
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
}

/// Default of [`GraphBuildConfig::keep_jobs`].
pub const KEEP_JOBS: usize = 32;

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
        assert_eq!(cfg.keep_jobs, KEEP_JOBS);
    }
}
