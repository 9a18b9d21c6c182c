//! Supervisor status records (`pingrip/supervisor/status`) and the heartbeat record.
use iceoryx2::prelude::ZeroCopySend;

use crate::text::{ChildName, child_name};

/// Lifecycle state of one supervised child instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::ChildState")]
pub enum ChildState {
    /// Not started yet.
    #[default]
    Pending,
    /// Spawned, no heartbeat seen yet.
    Starting,
    /// Spawned and heartbeating.
    Running,
    /// Exited; waiting for the backoff delay before the restart.
    Backoff,
    /// Exited and not restarted (policy, or stopped by the supervisor).
    Stopped,
    /// Too many restarts within the window; not restarted any more.
    GaveUp,
    /// Being stopped by the stop ladder.
    Stopping,
}

/// How the last run of a child ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::ExitKind")]
pub enum ExitKind {
    /// No run ended yet.
    #[default]
    None,
    /// Exited with a code (`last_exit_value`).
    Code,
    /// Killed by a signal (`last_exit_value` = signal number).
    Signal,
    /// Missed its heartbeat deadline; SIGKILLed by the supervisor.
    Hung,
    /// Could not be spawned (binary missing, permissions).
    SpawnFailed,
}

/// Status of one child instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::ChildStatus")]
pub struct ChildStatus {
    /// Service name from the config (e.g. `grasp-enum`).
    pub name: ChildName,
    /// Instance index, `0..instance_count`.
    pub instance: u32,
    /// Number of instances of this service.
    pub instance_count: u32,
    /// Lifecycle state.
    pub state: ChildState,
    /// Process id, 0 when not running.
    pub pid: u32,
    /// Restarts so far.
    pub restarts: u32,
    /// How the last run ended.
    pub last_exit: ExitKind,
    /// Exit code or signal number of the last run.
    pub last_exit_value: i32,
    /// Zero.
    pub reserved: u32,
    /// Milliseconds since the current run was spawned (0 when not running).
    pub uptime_ms: u64,
    /// The job the child works on now, as its job events say (0: none).
    pub job: u64,
    /// The job it was working on when its last run ended (0: none), so a kill or a
    /// hang points at the job that caused it.
    pub last_exit_job: u64,
    /// Resident memory of the child's process (KiB; 0 when not running).
    pub rss_kib: u64,
    /// Its memory limit (KiB; 0: none).
    pub memory_limit_kib: u64,
}

impl ChildStatus {
    /// A pending status for `name`/`instance`.
    pub fn new(name: &str, instance: u32, instance_count: u32) -> Self {
        Self {
            name: child_name(name),
            instance,
            instance_count,
            ..Self::default()
        }
    }
}

/// A status query; an empty `name` asks for every child.
#[derive(Debug, Clone, Copy, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::StatusQuery")]
pub struct StatusQuery {
    /// Service name to filter on; empty for all.
    pub name: ChildName,
}
