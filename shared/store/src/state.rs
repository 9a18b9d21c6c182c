//! What became of a job: the attempts of each shard, the `failed` and `cancelled`
//! marks, and the one-line summary `pingrip jobs` prints ([`JobSummary`]).
//!
//! An **attempt** is one run of a shard's work on a job. It begins when the shard's
//! worker starts the job ([`JobStore::begin_attempt`]: the count goes up and the
//! attempt is marked running) and ends when the shard is done, refused, cancelled or
//! stopped gracefully ([`JobStore::end_attempt`]). An attempt still marked running when
//! the shard starts again did not end: its process was killed (SIGKILL, the kernel's
//! OOM killer, an abort on a failed allocation) or hung and was killed by the
//! supervisor. [`JobStore::reap_attempt`] counts it as a death; a job whose work killed
//! its shard `max-attempts` times is marked failed and never resumed.
use std::path::PathBuf;
use std::time::SystemTime;

use serde::{Deserialize, Serialize};

use crate::atomic::write_atomic;
use crate::error::{StoreError, io};
use crate::job_store::JobStore;

/// The attempts of one shard at one job (`attempts-<i>.json`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct Attempts {
    /// Attempts begun.
    pub started: u32,
    /// Attempts that did not end: the process died (killed or hung) during them.
    pub died: u32,
    /// An attempt is running (or its process died during it, if nobody runs it).
    pub running: bool,
}

/// Where a stored job is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JobState {
    /// Accepted, some shard still owes its part.
    Pending,
    /// Every shard is done; the graph is not published yet.
    Enumerated,
    /// The graph is built (its artifact being saved).
    Built,
    /// The graph is published and saved.
    Published,
    /// Failed for good (the reason is in [`JobSummary::reason`]).
    Failed,
    /// Cancelled by an operator.
    Cancelled,
}

impl JobState {
    /// The word `pingrip jobs` prints.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Pending => "pending",
            Self::Enumerated => "enumerated",
            Self::Built => "built",
            Self::Published => "published",
            Self::Failed => "failed",
            Self::Cancelled => "cancelled",
        }
    }

    /// Whether the job is finished one way or another (nothing will run for it).
    pub fn is_final(&self) -> bool {
        matches!(self, Self::Published | Self::Failed | Self::Cancelled)
    }
}

impl std::fmt::Display for JobState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One stored job as `pingrip jobs` lists it.
#[derive(Debug, Clone, PartialEq)]
pub struct JobSummary {
    /// Job id.
    pub job: u64,
    /// Part name (`?` when `job.json` cannot be read).
    pub name: String,
    /// Where it is.
    pub state: JobState,
    /// Attempts begun, summed over the shards.
    pub attempts: u32,
    /// Attempts during which a shard's process died, summed over the shards.
    pub died: u32,
    /// Shards the job is split into (0 when unknown).
    pub shards: u32,
    /// Bytes of the stored part.
    pub part_bytes: u64,
    /// Bytes of the stored shard files and graph artifact.
    pub result_bytes: u64,
    /// When the job was stored.
    pub stored_at: Option<SystemTime>,
    /// Why it failed or who cancelled it (empty otherwise).
    pub reason: String,
}

impl JobStore {
    fn attempts_path(&self, job: u64, shard: u32) -> PathBuf {
        self.job_dir(job).join(format!("attempts-{shard}.json"))
    }

    /// The attempts of shard `shard` at `job` (none recorded: all zero).
    pub fn attempts(&self, job: u64, shard: u32) -> Result<Attempts, StoreError> {
        let path = self.attempts_path(job, shard);
        match std::fs::read(&path) {
            Ok(b) => serde_json::from_slice(&b).map_err(|e| StoreError::Corrupt {
                path,
                message: e.to_string(),
            }),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(Attempts::default()),
            Err(e) => Err(io(&path)(e)),
        }
    }

    fn write_attempts(&self, job: u64, shard: u32, a: &Attempts) -> Result<(), StoreError> {
        // A new job's first attempt may begin before the job is stored.
        let dir = self.job_dir(job);
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        let path = self.attempts_path(job, shard);
        let json = serde_json::to_vec(a).map_err(|e| StoreError::Corrupt {
            path: path.clone(),
            message: e.to_string(),
        })?;
        write_atomic(&path, &json)
    }

    /// Shard `shard` starts working on `job`: one more attempt, marked running.
    /// Returns the attempts after the call.
    pub fn begin_attempt(&self, job: u64, shard: u32) -> Result<Attempts, StoreError> {
        let mut a = self.attempts(job, shard)?;
        a.started += 1;
        a.running = true;
        self.write_attempts(job, shard, &a)?;
        Ok(a)
    }

    /// The running attempt of shard `shard` at `job` ended (done, refused, cancelled,
    /// or stopped gracefully): it is not a death.
    pub fn end_attempt(&self, job: u64, shard: u32) -> Result<(), StoreError> {
        let mut a = self.attempts(job, shard)?;
        if a.running {
            a.running = false;
            self.write_attempts(job, shard, &a)?;
        }
        Ok(())
    }

    /// At the start of shard `shard`: an attempt at `job` left running by the previous
    /// process is counted as a death (that process was killed or hung). Returns the
    /// attempts after the call.
    pub fn reap_attempt(&self, job: u64, shard: u32) -> Result<Attempts, StoreError> {
        let mut a = self.attempts(job, shard)?;
        if a.running {
            a.running = false;
            a.died += 1;
            self.write_attempts(job, shard, &a)?;
        }
        Ok(a)
    }

    /// Marks `job` failed for good with `reason`; no shard resumes it.
    pub fn mark_failed(&self, job: u64, reason: &str) -> Result<(), StoreError> {
        let dir = self.job_dir(job);
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        write_atomic(&self.job_dir(job).join("failed"), reason.as_bytes())
    }

    /// Why `job` failed, if it is marked failed.
    pub fn failure(&self, job: u64) -> Option<String> {
        std::fs::read_to_string(self.job_dir(job).join("failed")).ok()
    }

    /// Marks `job` cancelled (`reason`: by whom or why); no shard resumes it.
    pub fn mark_cancelled(&self, job: u64, reason: &str) -> Result<(), StoreError> {
        let dir = self.job_dir(job);
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        write_atomic(&self.job_dir(job).join("cancelled"), reason.as_bytes())
    }

    /// Whether `job` was cancelled.
    pub fn is_cancelled(&self, job: u64) -> bool {
        self.job_dir(job).join("cancelled").is_file()
    }

    /// Whether `job` failed for good or was cancelled: nothing may run for it.
    pub fn is_abandoned(&self, job: u64) -> bool {
        self.failure(job).is_some() || self.is_cancelled(job)
    }

    /// Removes `job` and everything stored for it (renamed away first, so no reader
    /// sees half a job). An unknown job is an error naming it.
    pub fn forget(&self, job: u64) -> Result<(), StoreError> {
        let dir = self.job_dir(job);
        if !dir.is_dir() {
            return Err(StoreError::NoSuchJob { job });
        }
        self.remove_job_dir(job)
    }

    /// The summary of one stored job (`None` if it is not in the store).
    pub fn summary(&self, job: u64) -> Option<JobSummary> {
        let dir = self.job_dir(job);
        let rd = std::fs::read_dir(&dir).ok()?;
        let meta = self.read_meta(job).ok();
        let (mut attempts, mut died, mut pending, mut result_bytes) = (0, 0, false, 0);
        for e in rd.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with("pending-") {
                pending = true;
            } else if name.starts_with("shard-") || name == "graph.pgraph" {
                result_bytes += e.metadata().map_or(0, |m| m.len());
            } else if let Some(i) = name
                .strip_prefix("attempts-")
                .and_then(|r| r.strip_suffix(".json"))
                .and_then(|i| i.parse::<u32>().ok())
                && let Ok(a) = self.attempts(job, i)
            {
                attempts += a.started;
                died += a.died;
            }
        }
        let (failed, cancelled) = (self.failure(job), self.is_cancelled(job));
        let state = if failed.is_some() {
            JobState::Failed
        } else if cancelled {
            JobState::Cancelled
        } else if self.is_published(job) {
            JobState::Published
        } else if self.is_built(job) {
            JobState::Built
        } else if pending {
            JobState::Pending
        } else {
            JobState::Enumerated
        };
        let reason = failed
            .or_else(|| {
                std::fs::read_to_string(dir.join("cancelled"))
                    .ok()
                    .filter(|_| cancelled)
            })
            .unwrap_or_default();
        let meta_file = dir.join("job.json");
        Some(JobSummary {
            job,
            name: meta.as_ref().map_or_else(|| "?".into(), |m| m.name.clone()),
            state,
            attempts,
            died,
            shards: meta.as_ref().map_or(0, |m| m.shard_count),
            part_bytes: std::fs::metadata(dir.join("part")).map_or(0, |m| m.len()),
            result_bytes,
            stored_at: std::fs::metadata(meta_file).and_then(|m| m.modified()).ok(),
            reason: reason.trim().to_string(),
        })
    }

    /// Every stored job's summary, oldest first.
    pub fn summaries(&self) -> Vec<JobSummary> {
        let mut v: Vec<JobSummary> = self
            .jobs()
            .into_iter()
            .filter_map(|j| self.summary(j))
            .collect();
        v.sort_by_key(|s| (s.stored_at, s.job));
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::JobMeta;
    use pingrip_planner::Gripper;

    type TestResult = Result<(), Box<dyn std::error::Error>>;

    fn store() -> Result<(tempfile::TempDir, JobStore), StoreError> {
        let dir = tempfile::tempdir().map_err(|e| StoreError::Io {
            path: "tempdir".into(),
            source: e,
        })?;
        let store = JobStore::open(dir.path())?;
        let meta = JobMeta {
            name: "cube".into(),
            format: "obj".into(),
            gripper: Gripper::default(),
            shard_count: 2,
        };
        store.write_job(7, &meta, b"v 0 0 0\n")?;
        store.mark_pending(7, 0)?;
        store.mark_pending(7, 1)?;
        Ok((dir, store))
    }

    #[test]
    fn awaiting_an_artifact_waits_only_while_the_graph_is_built() -> TestResult {
        use std::time::{Duration, Instant};
        let (_d, s) = store()?;
        // Not built: no wait at all.
        let t = Instant::now();
        assert!(!s.await_artifact(7, Duration::from_secs(5)));
        assert!(t.elapsed() < Duration::from_secs(1));
        // Built and saved a little later (graph-build publishes, then saves).
        s.mark_built(7)?;
        let path = s.artifact_path(7);
        let writer = {
            let path = path.clone();
            std::thread::spawn(move || {
                std::thread::sleep(Duration::from_millis(30));
                std::fs::write(path, b"artifact")
            })
        };
        assert!(s.await_artifact(7, Duration::from_secs(5)));
        writer.join().expect("the writer")?;
        // Built but never saved: the wait ends at its timeout.
        std::fs::remove_file(&path)?;
        let t = Instant::now();
        assert!(!s.await_artifact(7, Duration::from_millis(40)));
        assert!(t.elapsed() >= Duration::from_millis(40));
        Ok(())
    }

    #[test]
    fn an_attempt_left_running_counts_as_a_death_and_an_ended_one_does_not() -> TestResult {
        let (_d, s) = store()?;
        assert_eq!(s.attempts(7, 0)?, Attempts::default());
        assert_eq!(s.begin_attempt(7, 0)?.started, 1);
        // The process dies here: the next start finds the attempt running.
        let a = s.reap_attempt(7, 0)?;
        assert_eq!((a.started, a.died, a.running), (1, 1, false));
        assert_eq!(s.reap_attempt(7, 0)?.died, 1, "reaped once only");
        s.begin_attempt(7, 0)?;
        s.end_attempt(7, 0)?; // a graceful stop
        let a = s.reap_attempt(7, 0)?;
        assert_eq!((a.started, a.died), (2, 1));
        assert_eq!(s.attempts(7, 1)?, Attempts::default(), "per shard");
        Ok(())
    }

    #[test]
    fn summaries_show_state_attempts_sizes_and_reason() -> TestResult {
        let (_d, s) = store()?;
        let j = s.summary(7).ok_or("job 7")?;
        assert_eq!((j.state, j.attempts, j.shards), (JobState::Pending, 0, 2));
        assert_eq!(j.part_bytes, 8);
        s.begin_attempt(7, 0)?;
        s.reap_attempt(7, 0)?;
        s.begin_attempt(7, 1)?;
        s.mark_failed(7, "grasp-enum/0 died 2 times on this job")?;
        let j = s.summary(7).ok_or("job 7")?;
        assert_eq!((j.state, j.attempts, j.died), (JobState::Failed, 2, 1));
        assert_eq!(j.reason, "grasp-enum/0 died 2 times on this job");
        assert!(s.is_abandoned(7));
        assert_eq!(s.summaries().len(), 1);
        assert!(s.summary(8).is_none());
        Ok(())
    }

    #[test]
    fn forget_removes_the_job_and_names_an_unknown_one() -> TestResult {
        let (_d, s) = store()?;
        s.mark_cancelled(7, "cancelled by the operator")?;
        assert_eq!(s.summary(7).ok_or("job 7")?.state, JobState::Cancelled);
        s.forget(7)?;
        assert!(s.jobs().is_empty());
        let e = s.forget(7).expect_err("gone").to_string();
        assert!(e.contains("job 7") && e.contains("not in the store"), "{e}");
        Ok(())
    }
}
