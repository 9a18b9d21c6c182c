//! Typed payloads: a structure that knows its own sections.

use super::{ArtifactError, ArtifactFile, ArtifactKey, u32s_to_bytes, write_artifact};
use crate::graph::csr::Csr;
use std::path::Path;

/// A structure stored as named sections of one artifact, so that whole values can be
/// saved with [`save_payload`] and loaded with [`load_payload`].
///
/// Implementations pick fixed section names (at most [`super::MAX_SECTION_NAME`] bytes)
/// and check their own invariants on load, reporting a violation as
/// [`ArtifactError::Invalid`].
pub trait Payload: Sized {
    /// This value as `(name, bytes)` sections.
    fn to_sections(&self) -> Vec<(&'static str, Vec<u8>)>;

    /// Rebuilds the value from an artifact whose header has been verified.
    ///
    /// # Errors
    ///
    /// Any error of [`ArtifactFile`]'s section readers, or [`ArtifactError::Invalid`].
    fn from_artifact(file: &mut ArtifactFile) -> Result<Self, ArtifactError>;
}

/// Writes `payload` to `path` under `key` (atomically, see [`write_artifact`]).
///
/// # Errors
///
/// As [`write_artifact`].
///
/// ```
/// use pingrip_planner::artifact::{ArtifactKey, load_payload, save_payload};
/// use pingrip_planner::Csr;
///
/// let path = std::env::temp_dir().join(format!("pingrip-payload-doc-{}", std::process::id()));
/// let key = ArtifactKey { part_hash: 1, gripper_hash: 2, algorithm_version: 3 };
/// let graph = Csr::from_edges(3, &mut vec![(0, 1), (2, 0)])?;
/// save_payload(&path, &key, &graph)?;
/// assert_eq!(load_payload::<Csr>(&path, &key)?, graph);
/// # std::fs::remove_file(&path)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn save_payload<P: Payload>(
    path: &Path,
    key: &ArtifactKey,
    payload: &P,
) -> Result<(), ArtifactError> {
    let sections = payload.to_sections();
    let borrowed: Vec<(&str, &[u8])> = sections.iter().map(|(n, b)| (*n, b.as_slice())).collect();
    write_artifact(path, key, &borrowed)
}

/// Reads a `P` from the artifact at `path`, which must have been built for `key`.
///
/// # Errors
///
/// As [`ArtifactFile::open`] and [`Payload::from_artifact`].
pub fn load_payload<P: Payload>(path: &Path, key: &ArtifactKey) -> Result<P, ArtifactError> {
    P::from_artifact(&mut ArtifactFile::open(path, key)?)
}

/// The manipulation graph's adjacency: sections `csr.offsets` and `csr.targets`.
impl Payload for Csr {
    fn to_sections(&self) -> Vec<(&'static str, Vec<u8>)> {
        let (offsets, targets) = self.as_parts();
        vec![
            ("csr.offsets", u32s_to_bytes(offsets)),
            ("csr.targets", u32s_to_bytes(targets)),
        ]
    }

    fn from_artifact(file: &mut ArtifactFile) -> Result<Self, ArtifactError> {
        let offsets = file.read_u32s("csr.offsets")?;
        let targets = file.read_u32s("csr.targets")?;
        Csr::from_parts(offsets, targets).map_err(|e| ArtifactError::Invalid {
            path: file.path().to_path_buf(),
            reason: e.to_string(),
        })
    }
}
