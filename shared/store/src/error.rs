//! Store errors, each naming the file or the job.
use std::path::{Path, PathBuf};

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
    /// The job is not in the store.
    #[error("job {job} is not in the store")]
    NoSuchJob {
        /// The job.
        job: u64,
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

/// The [`StoreError::Io`] of `path`.
pub(crate) fn io(path: &Path) -> impl FnOnce(std::io::Error) -> StoreError + '_ {
    move |source| StoreError::Io {
        path: path.to_path_buf(),
        source,
    }
}
