//! The job store: what the pipeline services keep on disk so a restarted service
//! resumes a job instead of losing it. One directory per job under `<data-dir>/jobs/`:
//!
//! | file | written by | meaning |
//! |---|---|---|
//! | `job.json`, `part` | grasp-enum (first shard to accept) | the validated job |
//! | `pending-<i>` | grasp-enum shard `i` | shard `i` accepted the job and has not yet published and stored its shard |
//! | `shard-<i>-of-<n>.bin` | grasp-enum shard `i` | the complete shard (postcard), written on a background thread once the job is `published`, or `--persist-after-ms` (250 ms) after publishing the shard at the latest; `pending-<i>` goes after it |
//! | `built` | graph-build | the graph is built and about to go out; its artifact follows |
//! | `graph.pgraph` | graph-build | the graph artifact (`pingrip_planner::graph::persist`), saved after publishing |
//! | `published` | graph-build | the graph went out on `pingrip/graph` and its artifact is saved |
//!
//! Every file is written to a temporary name and renamed, so a reader never sees half a
//! file, and rewriting identical content (a restarted shard) is harmless.
//!
//! Finished jobs (published, no shard pending) beyond the newest few are removed by
//! [`JobStore::prune`]: graph-build calls it after each artifact it saves and, while its
//! saver is idle, at its once-a-second sweep.
use std::path::{Path, PathBuf};

use pingrip_geometry::Part;
use pingrip_geometry::mesh::{LoadOptions, MeshFormat, parse_part};
use pingrip_planner::graph::ManipulationGraph;
use pingrip_planner::graph::persist;
use pingrip_planner::{Grasp, Gripper, PreparedPart};
use serde::{Deserialize, Serialize};

/// A store failure, naming the file.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// A file does not hold what it should.
    #[error("{path}: {message}")]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The stored part no longer parses.
    #[error("stored part of job {job}: {message}")]
    Part {
        /// The job.
        job: u64,
        /// The mesh error.
        message: String,
    },
    /// The graph artifact is missing, stale or corrupt.
    #[error("graph of job {job}: {message}")]
    Graph {
        /// The job.
        job: u64,
        /// Why it cannot be used.
        message: String,
    },
}

/// What a job is, besides the part bytes (`job.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct JobMeta {
    /// Part name (logs).
    pub name: String,
    /// `obj` or `stl`.
    pub format: String,
    /// Gripper of the job (speeds from the cell of the accepting shard).
    pub gripper: Gripper,
    /// Number of grasp-enum shards the job is split into.
    pub shard_count: u32,
}

impl JobMeta {
    /// The mesh format.
    pub fn mesh_format(&self) -> MeshFormat {
        if self.format == "stl" {
            MeshFormat::Stl
        } else {
            MeshFormat::Obj
        }
    }
}

/// A job loaded back from the store: meta and parsed part.
#[derive(Debug, Clone)]
pub struct StoredJob {
    /// Job id.
    pub job: u64,
    /// `job.json`.
    pub meta: JobMeta,
    /// The parsed part.
    pub part: Part,
}

/// The job store rooted at `<data-dir>/jobs`.
#[derive(Debug, Clone)]
pub struct JobStore {
    root: PathBuf,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> StoreError + '_ {
    move |source| StoreError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes `bytes` to `path` atomically (temporary file + rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), StoreError> {
    // Unique per process and call: writers in other processes or threads (in-process
    // tests run several shards in one process) never share a temporary file.
    static N: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let tmp = path.with_extension(format!("tmp-{}-{n}", std::process::id()));
    std::fs::write(&tmp, bytes).map_err(io(&tmp))?;
    std::fs::rename(&tmp, path).map_err(io(path))
}

/// Prefix of a job directory being deleted ([`JobStore::prune`]); not a job id.
const TRASH: &str = ".removing-";

impl JobStore {
    /// Opens (creates) the store under `data_dir`.
    pub fn open(data_dir: &Path) -> Result<Self, StoreError> {
        let root = data_dir.join("jobs");
        std::fs::create_dir_all(&root).map_err(io(&root))?;
        Ok(Self { root })
    }

    /// Directory of `job`.
    pub fn job_dir(&self, job: u64) -> PathBuf {
        self.root.join(format!("{job:016x}"))
    }

    /// Every job id in the store.
    pub fn jobs(&self) -> Vec<u64> {
        let Ok(rd) = std::fs::read_dir(&self.root) else {
            return Vec::new();
        };
        let mut v: Vec<u64> = rd
            .flatten()
            .filter_map(|e| u64::from_str_radix(e.file_name().to_str()?, 16).ok())
            .collect();
        v.sort_unstable();
        v
    }

    /// Stores the job (idempotent: an existing job is left alone).
    pub fn write_job(&self, job: u64, meta: &JobMeta, part: &[u8]) -> Result<(), StoreError> {
        let dir = self.job_dir(job);
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        let meta_path = dir.join("job.json");
        if meta_path.is_file() {
            return Ok(());
        }
        write_atomic(&dir.join("part"), part)?;
        let json = serde_json::to_vec_pretty(meta).map_err(|e| StoreError::Corrupt {
            path: meta_path.clone(),
            message: e.to_string(),
        })?;
        write_atomic(&meta_path, &json)
    }

    /// Whether `job` is stored.
    pub fn has_job(&self, job: u64) -> bool {
        self.job_dir(job).join("job.json").is_file()
    }

    /// Loads and parses a stored job.
    pub fn read_job(&self, job: u64) -> Result<StoredJob, StoreError> {
        let dir = self.job_dir(job);
        let meta_path = dir.join("job.json");
        let text = std::fs::read(&meta_path).map_err(io(&meta_path))?;
        let meta: JobMeta = serde_json::from_slice(&text).map_err(|e| StoreError::Corrupt {
            path: meta_path.clone(),
            message: e.to_string(),
        })?;
        let part_path = dir.join("part");
        let bytes = std::fs::read(&part_path).map_err(io(&part_path))?;
        let part = parse_part(
            &meta.name,
            &bytes,
            meta.mesh_format(),
            &LoadOptions::default(),
        )
        .map_err(|e| StoreError::Part {
            job,
            message: e.to_string(),
        })?;
        Ok(StoredJob { job, meta, part })
    }

    fn pending_path(&self, job: u64, shard: u32) -> PathBuf {
        self.job_dir(job).join(format!("pending-{shard}"))
    }

    /// Records that shard `shard` owes `job` its batches.
    pub fn mark_pending(&self, job: u64, shard: u32) -> Result<(), StoreError> {
        write_atomic(&self.pending_path(job, shard), b"")
    }

    /// Shard `shard` published all of `job`.
    pub fn clear_pending(&self, job: u64, shard: u32) -> Result<(), StoreError> {
        let p = self.pending_path(job, shard);
        match std::fs::remove_file(&p) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(io(&p)(e)),
            _ => Ok(()),
        }
    }

    /// Whether shard `shard` still owes `job` batches.
    pub fn is_pending(&self, job: u64, shard: u32) -> bool {
        self.pending_path(job, shard).is_file()
    }

    /// Jobs shard `shard` has not finished (to resume after a restart), oldest first.
    pub fn pending_jobs(&self, shard: u32) -> Vec<u64> {
        self.jobs()
            .into_iter()
            .filter(|j| self.pending_path(*j, shard).is_file())
            .collect()
    }

    /// Path of the file of shard `shard` of `count` of `job`.
    pub fn shard_path(&self, job: u64, shard: u32, count: u32) -> PathBuf {
        self.job_dir(job)
            .join(format!("shard-{shard}-of-{count}.bin"))
    }

    /// Stores a complete shard.
    pub fn write_shard(
        &self,
        job: u64,
        shard: u32,
        count: u32,
        grasps: &[Grasp],
    ) -> Result<(), StoreError> {
        let path = self.shard_path(job, shard, count);
        let bytes = postcard::to_stdvec(grasps).map_err(|e| StoreError::Corrupt {
            path: path.clone(),
            message: e.to_string(),
        })?;
        write_atomic(&path, &bytes)
    }

    /// A complete shard, if stored (`None` when missing).
    pub fn read_shard(
        &self,
        job: u64,
        shard: u32,
        count: u32,
    ) -> Result<Option<Vec<Grasp>>, StoreError> {
        let path = self.shard_path(job, shard, count);
        let bytes = match std::fs::read(&path) {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(io(&path)(e)),
        };
        postcard::from_bytes(&bytes)
            .map(Some)
            .map_err(|e| StoreError::Corrupt {
                path,
                message: e.to_string(),
            })
    }

    /// Path of the graph artifact of `job`.
    pub fn artifact_path(&self, job: u64) -> PathBuf {
        self.job_dir(job).join("graph.pgraph")
    }

    /// Records that the graph of `job` is built and goes out now; its artifact follows
    /// (path-search waits for it instead of answering "not built yet").
    pub fn mark_built(&self, job: u64) -> Result<(), StoreError> {
        write_atomic(&self.job_dir(job).join("built"), b"")
    }

    /// Withdraws [`JobStore::mark_built`] (the artifact could not be saved).
    pub fn clear_built(&self, job: u64) {
        let _ = std::fs::remove_file(self.job_dir(job).join("built"));
    }

    /// Whether the graph of `job` is built (its artifact is saved or being saved).
    pub fn is_built(&self, job: u64) -> bool {
        self.job_dir(job).join("built").is_file()
    }

    /// Records that the graph of `job` was published.
    pub fn mark_published(&self, job: u64) -> Result<(), StoreError> {
        write_atomic(&self.job_dir(job).join("published"), b"")
    }

    /// Whether the graph of `job` was published.
    pub fn is_published(&self, job: u64) -> bool {
        self.job_dir(job).join("published").is_file()
    }

    /// Removes the finished jobs older than the newest `keep` finished ones (0: keeps
    /// every job). A job is finished when its graph is published and no shard still
    /// owes it (no `pending-<i>`); others are never removed. Age is the time of
    /// `published`. A job directory is renamed away before it is deleted, so no reader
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
                let published = self.job_dir(j).join("published");
                let t = std::fs::metadata(published).and_then(|m| m.modified());
                Some((t.ok()?, j))
            })
            .collect();
        finished.sort_unstable();
        let excess = finished.len().saturating_sub(keep);
        let mut removed = Vec::with_capacity(excess);
        for (_, job) in finished.into_iter().take(excess) {
            let (dir, trash) = (
                self.job_dir(job),
                self.root.join(format!("{TRASH}{job:016x}")),
            );
            std::fs::rename(&dir, &trash).map_err(io(&dir))?;
            std::fs::remove_dir_all(&trash).map_err(io(&trash))?;
            removed.push(job);
        }
        Ok(removed)
    }

    /// Whether some shard still owes `job` its batches (a `pending-<i>` mark).
    fn owes_a_shard(&self, job: u64) -> bool {
        std::fs::read_dir(self.job_dir(job)).is_ok_and(|rd| {
            rd.flatten()
                .any(|e| e.file_name().to_string_lossy().starts_with("pending-"))
        })
    }

    /// Loads the graph artifact of a stored job (stale or corrupt: an error).
    pub fn load_graph(
        &self,
        job: &StoredJob,
    ) -> Result<(PreparedPart, ManipulationGraph), StoreError> {
        let prep = PreparedPart::new(&job.part, &job.meta.gripper);
        let key = persist::artifact_key(&job.part, &job.meta.gripper, false);
        let graph = persist::load(&self.artifact_path(job.job), &key, &prep, &job.meta.gripper)
            .map_err(|e| StoreError::Graph {
                job: job.job,
                message: e.to_string(),
            })?;
        Ok((prep, graph))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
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
        Ok(())
    }
}
