//! The job store: what the pipeline services keep on disk so a restarted service
//! resumes a job instead of losing it. One directory per job under `<data-dir>/jobs/`:
//!
//! | file | written by | meaning |
//! |---|---|---|
//! | `job.json`, `part` | grasp-enum (first shard to accept) | the validated job |
//! | `pending-<i>` | grasp-enum shard `i` | shard `i` accepted the job and has not yet published and stored its shard |
//! | `shard-<i>-of-<n>.bin` | grasp-enum shard `i` | the complete shard (postcard), written on a background thread once the job is `published`, or `--persist-after-ms` (250 ms) after publishing the shard at the latest; `pending-<i>` goes after it |
//! | `built` | graph-build | the graph is built and about to go out; its artifact follows |
//! | `graph.pgraph` | graph-build | the graph artifact (`pingrip_planner::persist`), saved after publishing |
//! | `published` | graph-build | the graph went out on `pingrip/graph` and its artifact is saved |
//! | `claims-<n>x<c>` | grasp-enum shards | one byte per chunk of the job's work units: which shard took it ([`Claims`]: own chunks first, then other shards' free ones) |
//! | `attempts-<i>.json` | grasp-enum shard `i` | its attempts at the job: begun, died during (killed or hung), one running now |
//! | `failed` | grasp-enum | the job failed for good (the reason): never resumed |
//! | `cancelled` | grasp-enum | an operator cancelled the job: never resumed |
//!
//! Every file but the claims is written to a temporary name and renamed, so a reader
//! never sees half a file, and rewriting identical content (a restarted shard) is
//! harmless. The claims are written in place, one byte at a time, under `flock`.
//!
//! Finished jobs (published, no shard pending) beyond the newest few are removed by
//! [`JobStore::prune`]: graph-build calls it after each artifact it saves and, while its
//! saver is idle, at its once-a-second sweep.
//!
//! ```
//! use pingrip_store::{JobMeta, JobStore};
//!
//! let dir = tempfile::tempdir()?;
//! let store = JobStore::open(dir.path())?;
//! let meta = JobMeta {
//!     name: "cube".into(),
//!     format: "obj".into(),
//!     gripper: pingrip_planner::Gripper::default(),
//!     shard_count: 2,
//! };
//! store.write_job(7, &meta, b"v 0 0 0\n")?;
//! store.mark_pending(7, 1)?;
//! assert_eq!(store.pending_jobs(1), [7]);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod atomic;
mod claims;
mod error;
mod job;
mod job_store;
mod prune;
mod state;

pub use atomic::write_atomic;
pub use claims::Claims;
pub use error::StoreError;
pub use job::{JobMeta, StoredJob};
pub use job_store::JobStore;
pub use state::{Attempts, JobState, JobSummary};
