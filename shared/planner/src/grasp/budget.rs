//! Limits of one enumeration: wall time, grasps kept and the memory they take. Past a
//! limit the enumeration stops at the next check and its result says it is partial and
//! why; it never aborts or allocates past the limit.

use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Bytes one stored grasp takes, its reason text included (for the memory limit).
pub const GRASP_BYTES: u64 = std::mem::size_of::<super::Grasp>() as u64 + 48;

/// The limits of one enumeration (`None`: no limit).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Budget {
    /// Wall time.
    pub max_seconds: Option<f64>,
    /// Grasps kept.
    pub max_grasps: Option<u64>,
    /// Bytes of the kept grasps plus the prepared part.
    pub max_memory: Option<u64>,
}

impl Budget {
    /// No limit at all (tests, benches).
    pub const UNLIMITED: Budget = Budget {
        max_seconds: None,
        max_grasps: None,
        max_memory: None,
    };

    /// The defaults of the command line: 10 minutes, 20 M grasps, 8 GiB. They keep a
    /// 24 GiB machine with other work on it safe.
    pub const DEFAULT: Budget = Budget {
        max_seconds: Some(600.0),
        max_grasps: Some(20_000_000),
        max_memory: Some(8 << 30),
    };
}

impl Default for Budget {
    fn default() -> Self {
        Budget::DEFAULT
    }
}

/// Which limit ended an enumeration early.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Limit {
    /// `max_seconds`.
    Time,
    /// `max_grasps`.
    Grasps,
    /// `max_memory`.
    Memory,
    /// The caller asked to stop (a cancelled job).
    Cancelled,
}

impl std::fmt::Display for Limit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Limit::Time => "time limit (--max-seconds)",
            Limit::Grasps => "grasp limit (--max-grasps)",
            Limit::Memory => "memory limit (--max-memory)",
            Limit::Cancelled => "cancelled",
        })
    }
}

/// An enumeration that stopped early: why, and how much of it was done.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Partial {
    /// The limit reached.
    pub limit: Limit,
    /// Work units finished (their grasps are all in the result).
    pub units_done: u64,
    /// Work units of the run.
    pub units_total: u64,
    /// Wall time when it stopped (s).
    pub seconds: f64,
}

/// The running account of one enumeration against its budget, shared by its threads.
#[derive(Debug)]
pub struct Meter<'a> {
    budget: Budget,
    start: Instant,
    base_bytes: u64,
    grasps: AtomicU64,
    stopped: AtomicU64,
    cancel: Option<&'a AtomicBool>,
}

const RUNNING: u64 = 0;

impl<'a> Meter<'a> {
    /// Starts the clock; `base_bytes` is what the run holds besides its grasps.
    pub fn new(budget: Budget, base_bytes: u64, cancel: Option<&'a AtomicBool>) -> Self {
        Meter {
            budget,
            start: Instant::now(),
            base_bytes,
            grasps: AtomicU64::new(0),
            stopped: AtomicU64::new(RUNNING),
            cancel,
        }
    }

    /// Counts `n` more grasps kept; false when a limit is now exceeded.
    pub fn add_grasps(&self, n: u64) -> bool {
        let total = self.grasps.fetch_add(n, Ordering::Relaxed) + n;
        if self.budget.max_grasps.is_some_and(|m| total > m) {
            self.stop(Limit::Grasps);
        }
        let bytes = self.base_bytes + total * GRASP_BYTES;
        if self.budget.max_memory.is_some_and(|m| bytes > m) {
            self.stop(Limit::Memory);
        }
        !self.should_stop()
    }

    /// True once a limit is reached (checks the clock and the cancel flag too).
    pub fn should_stop(&self) -> bool {
        if self.stopped.load(Ordering::Relaxed) != RUNNING {
            return true;
        }
        if self.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            self.stop(Limit::Cancelled);
            return true;
        }
        if self
            .budget
            .max_seconds
            .is_some_and(|s| self.start.elapsed() > Duration::from_secs_f64(s.max(0.0)))
        {
            self.stop(Limit::Time);
            return true;
        }
        false
    }

    /// The first limit reached, if any.
    pub fn limit(&self) -> Option<Limit> {
        match self.stopped.load(Ordering::Relaxed) {
            1 => Some(Limit::Time),
            2 => Some(Limit::Grasps),
            3 => Some(Limit::Memory),
            4 => Some(Limit::Cancelled),
            _ => None,
        }
    }

    /// Seconds since the start.
    pub fn seconds(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    fn stop(&self, limit: Limit) {
        let code = match limit {
            Limit::Time => 1,
            Limit::Grasps => 2,
            Limit::Memory => 3,
            Limit::Cancelled => 4,
        };
        let _ = self
            .stopped
            .compare_exchange(RUNNING, code, Ordering::Relaxed, Ordering::Relaxed);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_limit_stops_the_meter_and_the_first_one_is_kept() {
        let m = Meter::new(
            Budget {
                max_grasps: Some(10),
                ..Budget::UNLIMITED
            },
            0,
            None,
        );
        assert!(m.add_grasps(10));
        assert!(!m.add_grasps(1));
        assert_eq!(m.limit(), Some(Limit::Grasps));
        let m = Meter::new(
            Budget {
                max_memory: Some(1000 + 3 * GRASP_BYTES),
                ..Budget::UNLIMITED
            },
            1000,
            None,
        );
        assert!(m.add_grasps(3));
        assert!(!m.add_grasps(1));
        assert_eq!(m.limit(), Some(Limit::Memory));
        let m = Meter::new(
            Budget {
                max_seconds: Some(0.0),
                ..Budget::UNLIMITED
            },
            0,
            None,
        );
        std::thread::sleep(Duration::from_millis(2));
        assert!(m.should_stop());
        assert!(!m.add_grasps(1));
        assert_eq!(m.limit(), Some(Limit::Time));
        let flag = AtomicBool::new(false);
        let m = Meter::new(Budget::UNLIMITED, 0, Some(&flag));
        assert!(!m.should_stop());
        flag.store(true, Ordering::Relaxed);
        assert!(m.should_stop());
        assert_eq!(m.limit(), Some(Limit::Cancelled));
    }
}
