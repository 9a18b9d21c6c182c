//! Removing finished jobs beyond the newest few ([`JobStore::prune`]).
use crate::error::{StoreError, io};
use crate::job_store::JobStore;

/// Prefix of a job directory being deleted ([`JobStore::prune`]); not a job id.
const TRASH: &str = ".removing-";

impl JobStore {
    /// Removes the finished jobs older than the newest `keep` finished ones (0: keeps
    /// every job). A job is finished when its graph is published, or it failed for good
    /// or was cancelled, and no shard still owes it (no `pending-<i>`); others are never
    /// removed. Age is the time of `published` (or `failed`, `cancelled`). A job directory is renamed away before it is deleted, so no reader
    /// sees half a job; what a crash left half deleted goes on the next call. Returns
    /// the jobs removed, oldest first.
    pub fn prune(&self, keep: usize) -> Result<Vec<u64>, StoreError> {
        let rd = std::fs::read_dir(&self.root).map_err(io(&self.root))?;
        for e in rd.flatten() {
            if e.file_name().to_string_lossy().starts_with(TRASH) {
                let path = e.path();
                std::fs::remove_dir_all(&path).map_err(io(&path))?;
            }
        }
        if keep == 0 {
            return Ok(Vec::new());
        }
        let mut finished: Vec<(std::time::SystemTime, u64)> = self
            .jobs()
            .into_iter()
            .filter(|&j| !self.owes_a_shard(j))
            .filter_map(|j| {
                let dir = self.job_dir(j);
                let t = ["published", "failed", "cancelled"].iter().find_map(|m| {
                    std::fs::metadata(dir.join(m))
                        .and_then(|m| m.modified())
                        .ok()
                });
                Some((t?, j))
            })
            .collect();
        finished.sort_unstable();
        let excess = finished.len().saturating_sub(keep);
        let mut removed = Vec::with_capacity(excess);
        for (_, job) in finished.into_iter().take(excess) {
            self.remove_job_dir(job)?;
            removed.push(job);
        }
        Ok(removed)
    }

    /// Renames the directory of `job` away, then deletes it.
    pub(crate) fn remove_job_dir(&self, job: u64) -> Result<(), StoreError> {
        let (dir, trash) = (
            self.job_dir(job),
            self.root.join(format!("{TRASH}{job:016x}")),
        );
        std::fs::rename(&dir, &trash).map_err(io(&dir))?;
        std::fs::remove_dir_all(&trash).map_err(io(&trash))
    }

    /// Whether some shard still owes `job` its batches (a `pending-<i>` mark).
    fn owes_a_shard(&self, job: u64) -> bool {
        std::fs::read_dir(self.job_dir(job)).is_ok_and(|rd| {
            rd.flatten()
                .any(|e| e.file_name().to_string_lossy().starts_with("pending-"))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::JobMeta;
    use pingrip_planner::Gripper;
    use std::time::{Duration, SystemTime};

    fn meta() -> JobMeta {
        JobMeta {
            name: "part".into(),
            format: "obj".into(),
            gripper: Gripper::default(),
            shard_count: 2,
        }
    }

    type TestResult = Result<(), Box<dyn std::error::Error>>;

    /// A job published at `t` seconds, with its shards stored.
    fn published(store: &JobStore, job: u64, t: u64) -> TestResult {
        store.write_job(job, &meta(), b"v 0 0 0\n")?;
        store.mark_published(job)?;
        let f = std::fs::File::options()
            .write(true)
            .open(store.job_dir(job).join("published"))?;
        f.set_modified(SystemTime::UNIX_EPOCH + Duration::from_secs(1_000_000 + t))?;
        Ok(())
    }

    #[test]
    fn prune_keeps_the_newest_finished_jobs_and_every_unfinished_one() -> TestResult {
        let dir = tempfile::tempdir()?;
        let store = JobStore::open(dir.path())?;
        // Published out of id order: age is the publication, not the id.
        for (job, t) in [(1, 50), (2, 10), (3, 40), (4, 20), (5, 30)] {
            published(&store, job, t)?;
        }
        // Unpublished, and published with a shard still owed: never removed.
        store.write_job(6, &meta(), b"")?;
        published(&store, 7, 0)?;
        store.mark_pending(7, 1)?;
        // What a crash left half deleted.
        std::fs::create_dir_all(dir.path().join("jobs").join(format!("{TRASH}09")))?;

        assert_eq!(store.prune(0)?, Vec::<u64>::new(), "0 keeps all");
        assert_eq!(store.jobs(), [1, 2, 3, 4, 5, 6, 7]);
        assert!(!dir.path().join("jobs").join(format!("{TRASH}09")).exists());

        assert_eq!(store.prune(2)?, [2, 4, 5], "oldest first");
        assert_eq!(store.jobs(), [1, 3, 6, 7]);
        assert!(store.is_published(1) && store.is_published(3));
        assert_eq!(store.prune(2)?, Vec::<u64>::new(), "nothing left to prune");

        store.clear_pending(7, 1)?;
        assert_eq!(store.prune(2)?, [7], "finished now, and the oldest");
        assert_eq!(store.jobs(), [1, 3, 6]);

        // A job that failed for good or was cancelled is finished too, aged by its mark.
        store.mark_failed(6, "over the job budget")?;
        let f = std::fs::File::options()
            .write(true)
            .open(store.job_dir(6).join("failed"))?;
        f.set_modified(SystemTime::UNIX_EPOCH + Duration::from_secs(1_000_000))?;
        assert_eq!(store.prune(2)?, [6], "the failed job is the oldest");
        assert_eq!(store.jobs(), [1, 3]);
        Ok(())
    }
}
