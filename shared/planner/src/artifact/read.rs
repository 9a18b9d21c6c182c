//! Reading a whole artifact at once.

use super::{ArtifactError, ArtifactFile, ArtifactKey};
use std::path::Path;

/// Reads the artifact at `path`, checks that it was built for `expected`, and returns its
/// sections `(name, bytes)` in stored order.
///
/// Nothing is returned unless every byte checks out: magic, format version, header
/// checksum, key, exact file length and each section's checksum. Each section is read
/// straight into its own buffer (no whole-file copy). To load only some sections, or to
/// decode `u32`/`f64` arrays in the same pass, use [`ArtifactFile`].
///
/// # Errors
///
/// As [`ArtifactFile::open`], then [`ArtifactError::Corrupt`] naming the first section
/// whose checksum fails, or [`ArtifactError::Io`].
pub fn read_artifact(
    path: &Path,
    expected: &ArtifactKey,
) -> Result<Vec<(String, Vec<u8>)>, ArtifactError> {
    let mut file = ArtifactFile::open(path, expected)?;
    let names: Vec<String> = file.section_names().map(str::to_owned).collect();
    names
        .into_iter()
        .map(|name| {
            let bytes = file.read_bytes(&name)?;
            Ok((name, bytes))
        })
        .collect()
}
