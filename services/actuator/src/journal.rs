//! The actuator's journal: which plan it is executing and how far it got, so a
//! restarted actuator resumes a re-sent plan instead of repeating executed steps.
use std::hash::{Hash, Hasher};
use std::path::{Path, PathBuf};

use pingrip_store::{StoreError, write_atomic};
use pingrip_wire::PlanStep;
use serde::{Deserialize, Serialize};

use crate::sim::SimGripper;

/// Progress of the current plan.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Progress {
    /// Job of the plan.
    pub job: u64,
    /// Hash of the plan's steps.
    pub plan_hash: u64,
    /// Steps completed.
    pub done: u32,
    /// Steps in the plan.
    pub steps: u32,
    /// Gripper state after the completed steps.
    pub gripper: SimGripper,
}

/// A stable hash of a wire plan (every field, floats by their bits).
pub fn plan_hash(steps: &[PlanStep]) -> u64 {
    let mut h = std::hash::DefaultHasher::new();
    for s in steps {
        (s.retract_count, s.set_count).hash(&mut h);
        for p in s.retracted() {
            (p.q, p.r).hash(&mut h);
        }
        for p in s.settings() {
            (p.q, p.r, p.h).hash(&mut h);
        }
        for f in [
            s.open_to,
            s.close_to,
            s.pose_after.x,
            s.pose_after.y,
            s.pose_after.theta,
        ] {
            f.to_bits().hash(&mut h);
        }
    }
    h.finish()
}

/// The journal file of one actuator instance.
#[derive(Debug, Clone)]
pub struct Journal {
    path: PathBuf,
}

impl Journal {
    /// The journal of `instance` under `data_dir`.
    pub fn open(data_dir: &Path, instance: u32) -> Result<Self, StoreError> {
        let dir = data_dir.join("actuator");
        std::fs::create_dir_all(&dir).map_err(|source| StoreError::Io {
            path: dir.clone(),
            source,
        })?;
        Ok(Self {
            path: dir.join(format!("progress-{instance}.json")),
        })
    }

    /// The recorded progress (none, or unreadable: a fresh gripper).
    pub fn read(&self) -> Option<Progress> {
        serde_json::from_slice(&std::fs::read(&self.path).ok()?).ok()
    }

    /// Records `p`.
    pub fn write(&self, p: &Progress) -> Result<(), StoreError> {
        let bytes = serde_json::to_vec(p).map_err(|e| StoreError::Corrupt {
            path: self.path.clone(),
            message: e.to_string(),
        })?;
        write_atomic(&self.path, &bytes)
    }
}
