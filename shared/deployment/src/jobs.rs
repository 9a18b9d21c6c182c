//! The `[jobs]` section: what one job may cost the cell, and how often its work may
//! kill a worker before the job is failed for good. The supervisor hands it to every
//! child as environment ([`JobsSection::env`]); grasp-enum reads it as its
//! `--max-attempts`, `--job-max-seconds`, `--job-max-grasps`, `--job-max-memory-mib` and
//! `--job-max-faces`.
use serde::Deserialize;

use crate::error::{InvalidValue, invalid};

/// Environment variable of [`JobsSection::max_attempts`].
pub const MAX_ATTEMPTS_ENV: &str = "PINGRIP_MAX_ATTEMPTS";
/// Environment variable of [`JobsSection::max_seconds`].
pub const MAX_SECONDS_ENV: &str = "PINGRIP_JOB_MAX_SECONDS";
/// Environment variable of [`JobsSection::max_grasps`].
pub const MAX_GRASPS_ENV: &str = "PINGRIP_JOB_MAX_GRASPS";
/// Environment variable of [`JobsSection::max_memory_mib`].
pub const MAX_MEMORY_ENV: &str = "PINGRIP_JOB_MAX_MEMORY_MIB";
/// Environment variable of [`JobsSection::max_faces`].
pub const MAX_FACES_ENV: &str = "PINGRIP_JOB_MAX_FACES";

/// `[jobs]`: the budget of one job's share on one grasp-enum instance, and its attempts.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case", default)]
pub struct JobsSection {
    /// A job whose work killed or hung a grasp-enum instance this many times is marked
    /// failed and never resumed. Default 2.
    pub max_attempts: u32,
    /// Enumeration time of one shard (s); a job estimated over it is refused, one that
    /// runs over it fails. Default 300.
    pub max_seconds: f64,
    /// Grasps of one shard. Default 5 000 000.
    pub max_grasps: u64,
    /// Memory of one shard's grasps and prepared part (MiB). Default 2048.
    pub max_memory_mib: u64,
    /// Convex faces of the part: a part with more is refused at once, before the
    /// estimate (preparing such a part alone takes seconds). Default 2000.
    pub max_faces: u64,
}

impl Default for JobsSection {
    fn default() -> Self {
        Self {
            max_attempts: 2,
            max_seconds: 300.0,
            max_grasps: 5_000_000,
            max_memory_mib: 2048,
            max_faces: 2000,
        }
    }
}

impl JobsSection {
    pub(crate) fn validate(&self) -> Result<(), InvalidValue> {
        if self.max_attempts == 0 {
            return invalid("jobs.max-attempts", 0, "must be >= 1");
        }
        if !(self.max_seconds.is_finite() && self.max_seconds > 0.0) {
            return invalid(
                "jobs.max-seconds",
                self.max_seconds,
                "must be a positive number",
            );
        }
        for (key, value) in [
            ("jobs.max-grasps", self.max_grasps),
            ("jobs.max-memory-mib", self.max_memory_mib),
            ("jobs.max-faces", self.max_faces),
        ] {
            if value == 0 {
                return invalid(key, 0, "must be >= 1");
            }
        }
        Ok(())
    }

    /// The environment every child gets.
    pub fn env(&self) -> Vec<(String, String)> {
        vec![
            (MAX_ATTEMPTS_ENV.into(), self.max_attempts.to_string()),
            (MAX_SECONDS_ENV.into(), self.max_seconds.to_string()),
            (MAX_GRASPS_ENV.into(), self.max_grasps.to_string()),
            (MAX_MEMORY_ENV.into(), self.max_memory_mib.to_string()),
            (MAX_FACES_ENV.into(), self.max_faces.to_string()),
        ]
    }
}
