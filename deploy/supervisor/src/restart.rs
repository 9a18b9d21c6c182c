//! Restart bookkeeping and crash-loop detection (pure logic, no processes); the policy
//! it follows is the deployment file's ([`Policy`]).
use std::collections::VecDeque;
use std::time::{Duration, Instant};

use pingrip_deployment::{Policy, RestartPolicy};

/// What to do after an exit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Decision {
    /// Restart after the delay.
    Restart(Duration),
    /// The policy says no restart.
    Stay,
    /// More than `max_restarts` within the window: give up.
    GiveUp,
}

/// Per-child restart bookkeeping.
#[derive(Debug, Clone)]
pub struct RestartTracker {
    history: VecDeque<Instant>,
    consecutive: u32,
}

impl Default for RestartTracker {
    fn default() -> Self {
        Self::new()
    }
}

impl RestartTracker {
    /// No restarts yet.
    pub fn new() -> Self {
        Self {
            history: VecDeque::new(),
            consecutive: 0,
        }
    }

    /// Decides after an exit at `now` of a run that lasted `ran_for`.
    pub fn on_exit(
        &mut self,
        now: Instant,
        failed: bool,
        ran_for: Duration,
        policy: &Policy,
    ) -> Decision {
        let (window, backoff) = (policy.restart_window(), &policy.backoff);
        let wanted = match policy.restart {
            RestartPolicy::Never => false,
            RestartPolicy::OnFailure => failed,
            RestartPolicy::Always => true,
        };
        if !wanted {
            return Decision::Stay;
        }
        while self
            .history
            .front()
            .is_some_and(|t| now.saturating_duration_since(*t) > window)
        {
            self.history.pop_front();
        }
        if self.history.len() >= policy.max_restarts as usize {
            return Decision::GiveUp;
        }
        if ran_for >= window {
            self.consecutive = 0;
        }
        let delay = backoff.delay(self.consecutive);
        self.consecutive = self.consecutive.saturating_add(1);
        self.history.push_back(now);
        Decision::Restart(delay)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pingrip_deployment::Backoff;

    fn b() -> Backoff {
        Backoff {
            initial_ms: 100,
            max_ms: 1000,
            factor: 2.0,
        }
    }

    fn p(restart: RestartPolicy, max_restarts: u32, window: Duration) -> Policy {
        Policy {
            restart,
            max_restarts,
            restart_window_ms: window.as_millis() as u64,
            backoff: b(),
            ..Policy::default()
        }
    }

    #[test]
    fn crash_loop_gives_up_after_max_restarts_in_window() {
        let mut t = RestartTracker::new();
        let t0 = Instant::now();
        let w = Duration::from_secs(10);
        let quick = Duration::from_millis(5);
        let mut decisions = Vec::new();
        for i in 0..4 {
            let now = t0 + Duration::from_millis(i * 100);
            decisions.push(t.on_exit(now, true, quick, &p(RestartPolicy::OnFailure, 3, w)));
        }
        assert_eq!(
            decisions,
            [
                Decision::Restart(Duration::from_millis(100)),
                Decision::Restart(Duration::from_millis(200)),
                Decision::Restart(Duration::from_millis(400)),
                Decision::GiveUp
            ]
        );
    }

    #[test]
    fn restarts_outside_the_window_do_not_count_and_long_runs_reset_backoff() {
        let mut t = RestartTracker::new();
        let t0 = Instant::now();
        let w = Duration::from_secs(1);
        for i in 0..10 {
            let now = t0 + Duration::from_secs(2 * i);
            let d = t.on_exit(
                now,
                true,
                Duration::from_secs(2),
                &p(RestartPolicy::Always, 1, w),
            );
            assert_eq!(d, Decision::Restart(Duration::from_millis(100)));
        }
    }

    #[test]
    fn policy_decides_whether_to_restart() {
        let mut t = RestartTracker::new();
        let now = Instant::now();
        let w = Duration::from_secs(1);
        let z = Duration::ZERO;
        assert_eq!(
            t.on_exit(now, true, z, &p(RestartPolicy::Never, 3, w)),
            Decision::Stay
        );
        assert_eq!(
            t.on_exit(now, false, z, &p(RestartPolicy::OnFailure, 3, w)),
            Decision::Stay
        );
        assert!(matches!(
            t.on_exit(now, false, z, &p(RestartPolicy::Always, 3, w)),
            Decision::Restart(_)
        ));
    }
}
