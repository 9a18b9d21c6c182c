//! Everything that can go wrong writing or reading an artifact.

use super::ArtifactKey;
use std::path::PathBuf;

/// Why an artifact could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum ArtifactError {
    /// The file system refused an operation on `path`.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file (or directory) being accessed.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file does not start with [`super::MAGIC`]: not an artifact at all.
    #[error("{}: not a pingrip artifact (bad magic)", path.display())]
    BadMagic {
        /// The file read.
        path: PathBuf,
    },
    /// The file was written by a different (usually newer) format version.
    #[error("{}: artifact format version {found}, this build reads version {supported}", path.display())]
    UnsupportedFormatVersion {
        /// The file read.
        path: PathBuf,
        /// Format version stored in the file.
        found: u32,
        /// The only version this build reads ([`super::FORMAT_VERSION`]).
        supported: u32,
    },
    /// Intact artifact of another part, gripper or algorithm version: rebuild it.
    #[error("{}: stale artifact, built for {found}, wanted {expected}", path.display())]
    StaleKey {
        /// The file read.
        path: PathBuf,
        /// The key the caller asked for.
        expected: ArtifactKey,
        /// The key stored in the file.
        found: ArtifactKey,
    },
    /// A checksum mismatch, a truncated file or trailing bytes.
    #[error("{}: corrupt artifact, {section} fails its check (checksum or length)", path.display())]
    Corrupt {
        /// The file read.
        path: PathBuf,
        /// `header`, `trailing bytes`, or the name of the damaged section.
        section: String,
    },
    /// Intact sections whose content breaks the payload's invariants (see
    /// [`super::Payload`]).
    #[error("{}: invalid payload: {reason}", path.display())]
    Invalid {
        /// The file read.
        path: PathBuf,
        /// What the payload found wrong.
        reason: String,
    },
    /// The artifact has no section of this name.
    #[error("{}: no section {section:?}", path.display())]
    MissingSection {
        /// The file read.
        path: PathBuf,
        /// The name asked for.
        section: String,
    },
    /// A section name given to [`super::write_artifact`] cannot be stored.
    #[error("section name {name:?}: {reason}")]
    InvalidSectionName {
        /// The rejected name.
        name: String,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// A section's byte length is not a whole number of elements.
    #[error("section {section:?}: {len} bytes is not a multiple of {element}-byte elements")]
    BadElementSize {
        /// The section being decoded.
        section: String,
        /// Its length in bytes.
        len: usize,
        /// Size of one element in bytes.
        element: usize,
    },
}
