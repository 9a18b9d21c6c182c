//! One `[[service]]`: as written ([`ServiceSpec`]), and with defaults applied and its
//! binary resolved ([`ResolvedService`]).
use std::path::PathBuf;

use serde::Deserialize;

use crate::policy::{Backoff, Policy, RestartPolicy};

/// One `[[service]]`. Policy fields left out come from `[defaults]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct ServiceSpec {
    /// Unique name, 1..=32 of `[a-z0-9-]` (used in service names and logs).
    pub name: String,
    /// Executable: a bare name resolves in `bin-dir` (default: next to the
    /// supervisor), a relative path against this file, an absolute path as is.
    pub binary: PathBuf,
    /// Arguments.
    #[serde(default)]
    pub args: Vec<String>,
    /// Number of instances (each gets `PINGRIP_INSTANCE=i`, `PINGRIP_INSTANCE_COUNT=n`).
    #[serde(default = "one")]
    pub instances: u32,
    /// Override of `defaults.restart`.
    pub restart: Option<RestartPolicy>,
    /// Override of `defaults.max-restarts`.
    pub max_restarts: Option<u32>,
    /// Override of `defaults.restart-window-ms`.
    pub restart_window_ms: Option<u64>,
    /// Override of `defaults.backoff`.
    pub backoff: Option<Backoff>,
    /// Override of `defaults.term-after-ms`.
    pub term_after_ms: Option<u64>,
    /// Override of `defaults.stop-timeout-ms`.
    pub stop_timeout_ms: Option<u64>,
    /// Override of `defaults.heartbeat-period-ms`.
    pub heartbeat_period_ms: Option<u64>,
    /// Override of `defaults.heartbeat-deadline-ms`.
    pub heartbeat_deadline_ms: Option<u64>,
    /// Override of `defaults.startup-timeout-ms`.
    pub startup_timeout_ms: Option<u64>,
    /// Override of `defaults.spin-budget-us`.
    pub spin_budget_us: Option<u64>,
    /// Override of `defaults.memory-max-mib`.
    pub memory_max_mib: Option<u64>,
    /// Override of `defaults.nice`.
    pub nice: Option<i32>,
}

fn one() -> u32 {
    1
}

/// A service after defaults and path resolution.
#[derive(Debug, Clone, PartialEq)]
pub struct ResolvedService {
    /// Name.
    pub name: String,
    /// Absolute (or as-given) executable path.
    pub binary: PathBuf,
    /// Arguments.
    pub args: Vec<String>,
    /// Environment besides the runtime's: `$PINGRIP_CELL` when the deployment names a
    /// cell, `$PINGRIP_DATA_DIR` when it names a data directory, and the `[jobs]`
    /// budget.
    pub env: Vec<(String, String)>,
    /// Instances.
    pub instances: u32,
    /// Effective policy.
    pub policy: Policy,
}

impl ServiceSpec {
    pub(crate) fn policy(&self, d: &Policy) -> Policy {
        Policy {
            restart: self.restart.unwrap_or(d.restart),
            max_restarts: self.max_restarts.unwrap_or(d.max_restarts),
            restart_window_ms: self.restart_window_ms.unwrap_or(d.restart_window_ms),
            backoff: self.backoff.clone().unwrap_or_else(|| d.backoff.clone()),
            term_after_ms: self.term_after_ms.unwrap_or(d.term_after_ms),
            stop_timeout_ms: self.stop_timeout_ms.unwrap_or(d.stop_timeout_ms),
            heartbeat_period_ms: self.heartbeat_period_ms.unwrap_or(d.heartbeat_period_ms),
            heartbeat_deadline_ms: self
                .heartbeat_deadline_ms
                .unwrap_or(d.heartbeat_deadline_ms),
            startup_timeout_ms: self.startup_timeout_ms.unwrap_or(d.startup_timeout_ms),
            spin_budget_us: self.spin_budget_us.unwrap_or(d.spin_budget_us),
            memory_max_mib: self.memory_max_mib.unwrap_or(d.memory_max_mib),
            nice: self.nice.unwrap_or(d.nice),
        }
    }
}
