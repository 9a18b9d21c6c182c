//! **Test hook** (fault-injection tests only): makes a service misbehave at a named
//! point in the middle of a job, so a test can SIGKILL it there, watch the supervisor
//! find it hung, or see what a crash or a memory limit does to the job.
//!
//! Enabled only with `--test-hook-dir DIR` (env `PINGRIP_TEST_HOOK_DIR`). At point
//! `P`, a service `S` looks for a trigger file:
//!
//! - `DIR/S.P`: taken once. The first instance that removes it acts (so exactly one
//!   instance takes a trigger);
//! - `DIR/S.P.every`: kept. Every instance acts every time it passes the point, until
//!   the test removes the file.
//!
//! What it does is the file's content ([`Action`]): empty or `stall`, it writes its
//! pid to `DIR/S-<instance>.stalled` and then sleeps forever (no work, no heartbeat);
//! `abort`, it aborts the process (SIGABRT, as a crash); `alloc`, it reserves address
//! space until an allocation fails (as a job that outgrows its memory limit; the
//! failed allocation aborts the process), stalling if none failed after 64 GiB.
//!
//! Points: grasp-enum `batch` (after the first batch of a shard), `enumerate` (an
//! attempt at a job begins) and `chunk` (a chunk of a job's work taken, on the worker), graph-build `build` (all shards held, before the build)
//! and `save` (on the save thread, before a published graph's artifact is saved),
//! path-search `request` (a plan request received), actuator `step` (after the first
//! executed step).
use std::path::{Path, PathBuf};
use std::time::Duration;

use tracing::warn;

/// The hook of one service instance (inert without a directory).
#[derive(Debug, Clone, Default)]
pub struct Hook {
    dir: Option<PathBuf>,
    service: String,
    instance: u32,
}

/// What a triggered hook does (the trigger file's content).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// Sleep forever, heartbeats included (empty file, or `stall`).
    Stall,
    /// Abort the process (`abort`).
    Abort,
    /// Reserve memory until an allocation fails (`alloc`).
    Alloc,
}

impl Action {
    /// The action a trigger file's content names (unknown words stall, as before).
    pub fn parse(content: &str) -> Self {
        match content.trim() {
            "abort" => Self::Abort,
            "alloc" => Self::Alloc,
            _ => Self::Stall,
        }
    }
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

    /// Acts if a trigger of `point` is present; returns only if none is.
    pub fn point(&self, point: &str) {
        let Some(dir) = &self.dir else { return };
        let Some(action) = self.triggered(dir, point) else {
            return;
        };
        match action {
            Action::Abort => {
                warn!(point, "test hook: aborting the process");
                std::process::abort();
            }
            Action::Alloc => {
                warn!(point, "test hook: allocating until an allocation fails");
                reserve_until_refused();
                warn!(
                    point,
                    "test hook: 64 GiB reserved and no limit hit; stalling"
                );
            }
            Action::Stall => {}
        }
        let marker = dir.join(format!("{}-{}.stalled", self.service, self.instance));
        let _ = std::fs::write(&marker, std::process::id().to_string());
        warn!(point, "test hook: stalling forever (no work, no heartbeat)");
        loop {
            std::thread::sleep(Duration::from_secs(3600));
        }
    }

    /// The action of `point`'s trigger, taking a one-shot trigger.
    fn triggered(&self, dir: &Path, point: &str) -> Option<Action> {
        let every = dir.join(format!("{}.{point}.every", self.service));
        if let Ok(content) = std::fs::read_to_string(&every) {
            return Some(Action::parse(&content));
        }
        let once = dir.join(format!("{}.{point}", self.service));
        let content = std::fs::read_to_string(&once).ok()?;
        std::fs::remove_file(&once).ok()?;
        Some(Action::parse(&content))
    }
}

/// Reserves 256 MiB blocks (untouched: address space, not resident memory) until one
/// is refused, which aborts the process; returns after 64 GiB without a refusal.
fn reserve_until_refused() {
    let mut kept: Vec<Vec<u8>> = Vec::new();
    for _ in 0..256 {
        kept.push(Vec::with_capacity(256 << 20));
    }
    std::hint::black_box(&kept);
    std::mem::forget(kept);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trigger_contents_name_the_action() {
        assert_eq!(Action::parse(""), Action::Stall);
        assert_eq!(Action::parse("abort\n"), Action::Abort);
        assert_eq!(Action::parse("alloc"), Action::Alloc);
    }

    #[test]
    fn a_one_shot_trigger_is_taken_and_a_sticky_one_stays() {
        let dir = std::env::temp_dir().join(format!("pingrip-hook-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let hook = Hook::new(Some(dir.clone()), "svc", 0);
        assert_eq!(hook.triggered(&dir, "p"), None);
        std::fs::write(dir.join("svc.p"), "abort").unwrap();
        assert_eq!(hook.triggered(&dir, "p"), Some(Action::Abort));
        assert_eq!(hook.triggered(&dir, "p"), None, "taken once");
        std::fs::write(dir.join("svc.p.every"), "").unwrap();
        assert_eq!(hook.triggered(&dir, "p"), Some(Action::Stall));
        assert_eq!(hook.triggered(&dir, "p"), Some(Action::Stall), "kept");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
