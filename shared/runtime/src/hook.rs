//! **Test hook** (fault-injection tests only): makes a service stall at a named point
//! in the middle of a job, so a test can SIGKILL it there or watch the supervisor find
//! it hung.
//!
//! Enabled only with `--test-hook-dir DIR` (env `PINGRIP_TEST_HOOK_DIR`). At point
//! `P`, a service `S` checks for the trigger file `DIR/S.P`; if it can remove it (so
//! exactly one instance takes a trigger), it writes its pid to `DIR/S-<instance>.stalled`
//! and then sleeps forever: no work, no heartbeat. Points: grasp-enum `batch` (after
//! the first batch of a shard), graph-build `build` (all shards held, before the
//! build), path-search `request` (a plan request received), actuator `step` (after the
//! first executed step).
use std::path::PathBuf;
use std::time::Duration;

use tracing::warn;

/// The hook of one service instance (inert without a directory).
#[derive(Debug, Clone, Default)]
pub struct Hook {
    dir: Option<PathBuf>,
    service: String,
    instance: u32,
}

impl Hook {
    /// The hook of `service` instance `instance`, triggered by files in `dir`.
    pub fn new(dir: Option<PathBuf>, service: &str, instance: u32) -> Self {
        Self {
            dir,
            service: service.to_string(),
            instance,
        }
    }

    /// Stalls forever if the trigger of `point` is present.
    pub fn point(&self, point: &str) {
        let Some(dir) = &self.dir else { return };
        let trigger = dir.join(format!("{}.{point}", self.service));
        if std::fs::remove_file(&trigger).is_err() {
            return;
        }
        let marker = dir.join(format!("{}-{}.stalled", self.service, self.instance));
        let _ = std::fs::write(&marker, std::process::id().to_string());
        warn!(point, "test hook: stalling forever (no work, no heartbeat)");
        loop {
            std::thread::sleep(Duration::from_secs(3600));
        }
    }
}
