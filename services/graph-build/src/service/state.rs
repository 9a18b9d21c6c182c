//! Each job's state in graph-build: one map of jobs, one state each.
//!
//! ```text
//! Collecting ──all shards in──► Due ──worker──► Building ──published──► ToSave ──saver──► Saving ──► Done
//!      │                         ▲                  │                      (artifact loaded
//!      └──────── failed ─────────┼──────────────────┴─► Failed               after a restart: Done)
//!                     restart: artifact saved, not published
//! ```
use std::time::Instant;

use pingrip_planner::ManipulationGraph;
use pingrip_planner::artifact::ArtifactKey;
use pingrip_store::StoredJob;

use crate::collect::JobShards;
use crate::service::work::Merged;

/// Where a job is.
#[derive(Debug)]
pub(super) enum JobState {
    /// Its shards' batches are arriving (since the first one, or the restart).
    Collecting { shards: JobShards, since: Instant },
    /// Ready for the build thread: every shard's grasps (`None`: the artifact of a
    /// graph built before a restart, to load and republish).
    Due(Option<Merged>),
    /// On the build thread.
    Building,
    /// Published; its artifact waits for the save thread.
    ToSave {
        graph: Box<ManipulationGraph>,
        key: ArtifactKey,
    },
    /// On the save thread.
    Saving,
    /// Published (and saved): later batches are ignored.
    Done,
    /// Failed and reported: later batches are ignored.
    Failed,
}

impl JobState {
    /// A short name for logs.
    pub(super) fn name(&self) -> &'static str {
        match self {
            JobState::Collecting { .. } => "collecting",
            JobState::Due(_) => "due",
            JobState::Building => "building",
            JobState::ToSave { .. } => "to-save",
            JobState::Saving => "saving",
            JobState::Done => "done",
            JobState::Failed => "failed",
        }
    }
}

/// One job: its state and, once read, its stored part and gripper.
#[derive(Debug)]
pub(super) struct Job {
    pub(super) state: JobState,
    /// Read when the first batch arrives (while the other shards still run), so the
    /// build need not.
    pub(super) stored: Option<StoredJob>,
}

impl Job {
    pub(super) fn new(state: JobState) -> Self {
        Job {
            state,
            stored: None,
        }
    }
}
