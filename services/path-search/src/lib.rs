//! path-search service: answers plan requests (`pingrip/plan`, request-response) on
//! the graphs of the job store. One or more replicas; each loads a graph from its
//! artifact on first use and keeps it with a goal-tree cache, so a repeated goal is a
//! walk down a cached tree. `fastest = 1` runs Dijkstra on the actuation time.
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

use clap::Parser;
use pingrip_runtime::{CommonArgs, RuntimeError, ServiceArgs, ServiceConfig, Shutdown, StopReason};

pub use service::PathSearch;

/// Steps per reply slice, by default.
pub const STEPS_PER_REPLY: usize = 64;

/// Configuration of a path-search replica.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PathSearchConfig {
    /// Runtime configuration (its `spin_budget` is the spin-then-block budget).
    pub service: ServiceConfig,
    /// Store and test hook.
    pub common: CommonArgs,
    /// Graphs held in memory.
    pub max_graphs: usize,
    /// Most steps in one reply slice (longer plans stream several; at least 1).
    pub steps_per_reply: usize,
}

/// Command line of `pingrip-path-search`.
#[derive(Debug, Parser)]
#[command(name = "pingrip-path-search", about = "pingrip plan queries")]
pub struct Cli {
    #[command(flatten)]
    service: ServiceArgs,
    #[command(flatten)]
    common: CommonArgs,
    /// Graphs held in memory.
    #[arg(long, default_value_t = 8)]
    max_graphs: usize,
    /// Most plan steps in one reply slice; longer plans stream several slices.
    #[arg(long, default_value_t = STEPS_PER_REPLY as u32, value_parser = clap::value_parser!(u32).range(1..))]
    steps_per_reply: u32,
}

/// Runs the service until a stop.
pub fn run(config: &PathSearchConfig, shutdown: &Shutdown) -> Result<StopReason, RuntimeError> {
    pingrip_runtime::run_with::<PathSearch, _>(config.clone(), &config.service, shutdown)
}

/// The whole `main` of `pingrip-path-search`.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let config = PathSearchConfig {
        service: cli.service.into(),
        common: cli.common,
        max_graphs: cli.max_graphs,
        steps_per_reply: cli.steps_per_reply as usize,
    };
    pingrip_runtime::serve(|shutdown| run(&config, shutdown))
}

#[cfg(test)]
mod tests {
    use super::*;

    const ARGV0: &str = "pingrip-path-search";

    #[test]
    fn steps_per_reply_defaults_to_the_constant_and_refuses_zero() {
        let parse = |extra: &[&str]| {
            Cli::try_parse_from([ARGV0, "--service-name", "ps"].iter().chain(extra))
        };
        let cli = parse(&[]).expect("defaults");
        assert_eq!(cli.steps_per_reply as usize, STEPS_PER_REPLY);
        let cli = parse(&["--steps-per-reply", "4"]).expect("4 steps");
        assert_eq!(cli.steps_per_reply, 4);
        let err = parse(&["--steps-per-reply", "0"]).expect_err("0 steps");
        assert!(err.to_string().contains("steps-per-reply"), "{err}");
    }
}
