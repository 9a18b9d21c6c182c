//! The job store's files: jobs, pending marks, shards, the graph artifact and its marks.
use std::path::{Path, PathBuf};

use pingrip_geometry::mesh::{LoadOptions, parse_part};
use pingrip_planner::ManipulationGraph;
use pingrip_planner::persist;
use pingrip_planner::{Grasp, PreparedPart};

use crate::atomic::write_atomic;
use crate::error::{StoreError, io};
use crate::job::{JobMeta, StoredJob};

/// The job store rooted at `<data-dir>/jobs`.
#[derive(Debug, Clone)]
pub struct JobStore {
    pub(crate) root: PathBuf,
}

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

    /// The `job.json` of a stored job.
    pub fn read_meta(&self, job: u64) -> Result<JobMeta, StoreError> {
        let meta_path = self.job_dir(job).join("job.json");
        let text = std::fs::read(&meta_path).map_err(io(&meta_path))?;
        serde_json::from_slice(&text).map_err(|e| StoreError::Corrupt {
            path: meta_path.clone(),
            message: e.to_string(),
        })
    }

    /// Loads and parses a stored job.
    pub fn read_job(&self, job: u64) -> Result<StoredJob, StoreError> {
        let dir = self.job_dir(job);
        let meta = self.read_meta(job)?;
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
    /// (a reader that needs the artifact waits for it, [`JobStore::await_artifact`],
    /// instead of answering "not built yet").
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

    /// Whether the artifact of `job` is there, waiting up to `timeout` while the graph
    /// is built and its artifact still being saved (graph-build publishes a graph
    /// first and saves it right after). False at once for a graph not built.
    pub fn await_artifact(&self, job: u64, timeout: std::time::Duration) -> bool {
        let since = std::time::Instant::now();
        let path = self.artifact_path(job);
        while !path.is_file() {
            if !self.is_built(job) || since.elapsed() > timeout {
                return false;
            }
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        true
    }

    /// Records that the graph of `job` was published.
    pub fn mark_published(&self, job: u64) -> Result<(), StoreError> {
        write_atomic(&self.job_dir(job).join("published"), b"")
    }

    /// Whether the graph of `job` was published.
    pub fn is_published(&self, job: u64) -> bool {
        self.job_dir(job).join("published").is_file()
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
