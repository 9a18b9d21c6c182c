//! path-search service: answers plan requests (`pingrip/plan`, request-response) on
//! the graphs graph-build publishes. One or more replicas; each subscribes to
//! `pingrip/graph` (the CSR), `pingrip/graph-nodes` and `pingrip/graph-grasps` (what a
//! plan needs of each node, and the gripper), keeps the node and grasp samples and
//! plans on them in place ([`pingrip_graph_feed::Table`]), and builds a search index of the edges
//! with a goal-tree cache, so a repeated goal is a walk down a cached tree. A replica
//! that missed a graph's samples (it restarted since) reads the graph back from its
//! artifact in the job store, the crash cache. `fastest = 1` runs Dijkstra on the
//! actuation time.
//!
//! Replies stream the steps in slices of up to [`STEPS_PER_REPLY`] steps by default
//! (`--steps-per-reply`; header seq/total,
//! `LAST` on the last); an unknown graph or node, or no path, is an error reply with an
//! empty payload. The loop polls for `spin-budget-us` after the last request before it
//! blocks (low latency while busy, no CPU while idle).
#![warn(missing_docs)]

pub mod graphs;
mod service;

use std::process::ExitCode;

use pingrip_runtime::{CommonArgs, RuntimeError, ServiceConfig, Shutdown, StopReason};

pub use service::PathSearch;

/// Steps per reply slice, by default.
pub const STEPS_PER_REPLY: usize = 64;

/// Configuration of a path-search replica (its command line; the spin-then-block
/// budget is the runtime's `spin_budget`). [`Default`] is the defaults below.
#[derive(Debug, Clone, PartialEq, Eq, clap::Args)]
pub struct PathSearchConfig {
    /// Store and test hook.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Graphs held in memory.
    #[arg(long, default_value_t = 8)]
    pub max_graphs: usize,
    /// Most plan steps in one reply slice; longer plans stream several slices.
    #[arg(long, default_value_t = STEPS_PER_REPLY,
          value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..))]
    pub steps_per_reply: usize,
}

impl Default for PathSearchConfig {
    fn default() -> Self {
        pingrip_runtime::defaults()
    }
}

/// Runs the service until a stop.
pub fn run(
    service: &ServiceConfig,
    config: PathSearchConfig,
    shutdown: &Shutdown,
) -> Result<StopReason, RuntimeError> {
    pingrip_runtime::run::<PathSearch>(service, config, shutdown)
}

/// The whole `main` of `pingrip-path-search`.
pub fn main() -> ExitCode {
    pingrip_runtime::service_main::<PathSearch>("pingrip-path-search", "pingrip plan queries")
}

#[cfg(test)]
mod tests {
    use super::*;

    use clap::{Args, FromArgMatches};

    #[test]
    fn steps_per_reply_defaults_to_the_constant_and_refuses_zero() {
        let parse = |extra: &[&str]| {
            let cmd = PathSearchConfig::augment_args(clap::Command::new("pingrip-path-search"));
            cmd.try_get_matches_from(["pingrip-path-search"].iter().chain(extra))
                .and_then(|m| PathSearchConfig::from_arg_matches(&m))
        };
        let cfg = parse(&[]).expect("defaults");
        assert_eq!(cfg.steps_per_reply, STEPS_PER_REPLY);
        assert_eq!(PathSearchConfig::default(), cfg);
        let cfg = parse(&["--steps-per-reply", "4"]).expect("4 steps");
        assert_eq!(cfg.steps_per_reply, 4);
        let err = parse(&["--steps-per-reply", "0"]).expect_err("0 steps");
        assert!(err.to_string().contains("steps-per-reply"), "{err}");
    }
}
