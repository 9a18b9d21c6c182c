//! Errors of the deployment file.
use std::path::PathBuf;

/// A configuration error: the file and what is wrong with it.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct ConfigError {
    /// The config file.
    pub path: PathBuf,
    /// What is wrong (TOML errors include line, column and field).
    pub message: String,
}
