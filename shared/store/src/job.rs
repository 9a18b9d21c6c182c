//! A job as stored: its `job.json` and its parsed part.
use pingrip_geometry::Part;
use pingrip_geometry::mesh::MeshFormat;
use pingrip_planner::Gripper;
use serde::{Deserialize, Serialize};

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
