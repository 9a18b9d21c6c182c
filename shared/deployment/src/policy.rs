//! The restart, heartbeat and stop policy of a service ([`Policy`]), its restart rule
//! ([`RestartPolicy`]) and delay ([`Backoff`]).
use std::time::Duration;

use serde::Deserialize;

use crate::error::{InvalidValue, invalid};

/// Restart, heartbeat and stop policy of a service.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case", default)]
pub struct Policy {
    /// `never | on-failure | always`. Default `on-failure`.
    pub restart: RestartPolicy,
    /// Restarts allowed within `restart-window-ms`; one more exit gives up. Default 5.
    pub max_restarts: u32,
    /// Crash-loop window. A run longer than this also resets the backoff. Default 60 s.
    pub restart_window_ms: u64,
    /// Delay before a restart. Default 200 ms ×2 up to 10 s.
    pub backoff: Backoff,
    /// Stop ladder: stop event at 0, SIGTERM at `term-after-ms`, SIGKILL at
    /// `stop-timeout-ms`. Defaults 1500 ms and 3000 ms.
    pub term_after_ms: u64,
    /// See `term-after-ms`.
    pub stop_timeout_ms: u64,
    /// Heartbeat period of the child. Default 200 ms.
    pub heartbeat_period_ms: u64,
    /// Silence after which a running child counts as hung (SIGKILL, restart). Default 2 s.
    pub heartbeat_deadline_ms: u64,
    /// Silence allowed before the first heartbeat. Default 10 s.
    pub startup_timeout_ms: u64,
    /// Spin budget of the child's loop before it blocks. Default 0 µs.
    pub spin_budget_us: u64,
    /// Memory limit of each instance (MiB; 0: none): a cgroup v2 `memory.max` where the
    /// supervisor may create one, else `RLIMIT_AS`. Default 0.
    pub memory_max_mib: u64,
    /// Nice value of each instance (-20..=19; raising it needs no privilege). Default 0.
    pub nice: i32,
}

impl Default for Policy {
    fn default() -> Self {
        Self {
            restart: RestartPolicy::OnFailure,
            max_restarts: 5,
            restart_window_ms: 60_000,
            backoff: Backoff::default(),
            term_after_ms: 1_500,
            stop_timeout_ms: 3_000,
            heartbeat_period_ms: 200,
            heartbeat_deadline_ms: 2_000,
            startup_timeout_ms: 10_000,
            spin_budget_us: 0,
            memory_max_mib: 0,
            nice: 0,
        }
    }
}

impl Policy {
    /// Crash-loop window.
    pub fn restart_window(&self) -> Duration {
        Duration::from_millis(self.restart_window_ms)
    }
    /// When SIGTERM follows the stop event.
    pub fn term_after(&self) -> Duration {
        Duration::from_millis(self.term_after_ms)
    }
    /// When SIGKILL follows.
    pub fn stop_timeout(&self) -> Duration {
        Duration::from_millis(self.stop_timeout_ms)
    }
    /// Child heartbeat period.
    pub fn heartbeat_period(&self) -> Duration {
        Duration::from_millis(self.heartbeat_period_ms)
    }
    /// Heartbeat deadline.
    pub fn heartbeat_deadline(&self) -> Duration {
        Duration::from_millis(self.heartbeat_deadline_ms)
    }
    /// Startup timeout.
    pub fn startup_timeout(&self) -> Duration {
        Duration::from_millis(self.startup_timeout_ms)
    }
}

/// When a child that exited is restarted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RestartPolicy {
    /// Never.
    Never,
    /// After a non-zero exit, a signal, a missed heartbeat deadline or a failed spawn.
    OnFailure,
    /// After every exit.
    Always,
}

/// Exponential restart delay: `initial × factor^n`, capped at `max`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case", default)]
pub struct Backoff {
    /// First delay. Default 200 ms.
    pub initial_ms: u64,
    /// Cap. Default 10 000 ms.
    pub max_ms: u64,
    /// Growth factor, ≥ 1. Default 2.
    pub factor: f64,
}

impl Default for Backoff {
    fn default() -> Self {
        Self {
            initial_ms: 200,
            max_ms: 10_000,
            factor: 2.0,
        }
    }
}

impl Backoff {
    /// Delay before the restart after `consecutive` previous quick failures.
    pub fn delay(&self, consecutive: u32) -> Duration {
        let ms = self.initial_ms as f64 * self.factor.powi(consecutive.min(64) as i32);
        Duration::from_millis(ms.min(self.max_ms as f64) as u64)
    }

    pub(crate) fn validate(&self) -> Result<(), InvalidValue> {
        if !(self.factor.is_finite() && self.factor >= 1.0) {
            return invalid("backoff.factor", self.factor, "must be >= 1");
        }
        if self.initial_ms > self.max_ms {
            return invalid(
                "backoff.initial-ms",
                self.initial_ms,
                format!("must not exceed backoff.max-ms ({})", self.max_ms),
            );
        }
        Ok(())
    }
}

/// Checks a policy; `scope` (`defaults`, `service \`x\``) prefixes the key.
pub(crate) fn check_policy(scope: &str, p: &Policy) -> Result<(), InvalidValue> {
    let rule = || -> Result<(), InvalidValue> {
        if p.heartbeat_period_ms == 0 {
            return invalid("heartbeat-period-ms", 0, "must be > 0");
        }
        if p.heartbeat_deadline_ms <= p.heartbeat_period_ms {
            return invalid(
                "heartbeat-deadline-ms",
                p.heartbeat_deadline_ms,
                format!(
                    "must exceed heartbeat-period-ms ({})",
                    p.heartbeat_period_ms
                ),
            );
        }
        if p.term_after_ms > p.stop_timeout_ms {
            return invalid(
                "term-after-ms",
                p.term_after_ms,
                format!("must not exceed stop-timeout-ms ({})", p.stop_timeout_ms),
            );
        }
        if !(-20..=19).contains(&p.nice) {
            return invalid("nice", p.nice, "must be in -20..=19");
        }
        if p.restart_window_ms == 0 {
            return invalid("restart-window-ms", 0, "must be > 0");
        }
        p.backoff.validate()
    };
    rule().map_err(|e| e.within(scope))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn b() -> Backoff {
        Backoff {
            initial_ms: 100,
            max_ms: 1000,
            factor: 2.0,
        }
    }

    #[test]
    fn backoff_grows_and_caps() {
        let d: Vec<u64> = (0..6).map(|n| b().delay(n).as_millis() as u64).collect();
        assert_eq!(d, [100, 200, 400, 800, 1000, 1000]);
    }
}
