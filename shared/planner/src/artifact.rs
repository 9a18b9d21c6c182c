//! Versioned binary persistence of the grasp set and graph of one
//! (part, gripper, algorithm version), with checksums.
//!
//! An artifact is a list of named byte sections; the planner decides what goes in them
//! (see [`u32s_to_bytes`] / [`bytes_to_u32s`] and the `f64` twins for flat arrays).
//! [`read_artifact`] loads everything; [`ArtifactFile`] verifies the header and then
//! loads single sections, decoding `u32`/`f64` arrays while checksumming them. A type
//! implementing [`Payload`] (e.g. [`Csr`](crate::graph::csr::Csr)) names its own
//! sections and is saved and loaded whole with [`save_payload`] / [`load_payload`]. Every
//! byte of the file is covered by a checksum, so a damaged file is reported, never
//! returned as data, and an artifact built for another part, gripper or algorithm version
//! is reported as [`ArtifactError::StaleKey`] so the caller rebuilds.
//!
//! # Layout (format version 1, little-endian, no padding)
//!
//! | offset        | size      | field                                                  |
//! |---------------|-----------|--------------------------------------------------------|
//! | 0             | 8         | magic `b"PINGRIP\0"`                                   |
//! | 8             | 4         | format version `u32` (= [`FORMAT_VERSION`])            |
//! | 12            | 8 + 8 + 4 | key: part hash `u64`, gripper hash `u64`, algorithm `u32` |
//! | 32            | 4         | section count `k` (`u32`)                              |
//! | 36            | 40 k      | table: name `[u8; 16]` (zero padded), offset `u64`, length `u64`, xxh3 of the section `u64` |
//! | 36 + 40 k     | 8         | xxh3 of bytes `0 .. 36 + 40 k` (header checksum)       |
//! | 44 + 40 k     | …         | sections, back to back in table order, to end of file  |
//!
//! Writing is atomic: a temporary file in the destination directory is written, synced
//! and renamed over the destination, so readers see the old file or the new one.
//!
//! ```
//! use pingrip_planner::artifact::{
//!     ArtifactKey, bytes_to_u32s, hash_bytes, read_artifact, section, u32s_to_bytes,
//!     write_artifact,
//! };
//!
//! let dir = std::env::temp_dir().join(format!("pingrip-artifact-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir)?;
//! let path = dir.join("cube.pingrip-artifact");
//! let key = ArtifactKey { part_hash: hash_bytes(b"cube mesh"), gripper_hash: 7, algorithm_version: 1 };
//! let targets = u32s_to_bytes(&[1, 2, 0]);
//! write_artifact(&path, &key, &[("targets", &targets), ("note", b"hello")])?;
//!
//! let sections = read_artifact(&path, &key)?;
//! let targets = bytes_to_u32s("targets", section(&sections, "targets").unwrap())?;
//! assert_eq!(targets, vec![1, 2, 0]);
//! # std::fs::remove_dir_all(&dir)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod error;
mod key;
mod layout;
mod payload;
mod read;
mod reader;
mod slices;
#[cfg(test)]
mod tests;
mod write;

pub use error::ArtifactError;
pub use key::{ArtifactKey, hash_bytes};
pub use layout::{FORMAT_VERSION, MAGIC, MAX_SECTION_NAME};
pub use payload::{Payload, load_payload, save_payload};
pub use read::read_artifact;
pub use reader::ArtifactFile;
pub use slices::{bytes_to_f64s, bytes_to_u32s, f64s_to_bytes, section, u32s_to_bytes};
pub use write::write_artifact;
