//! Atomic writing: temporary file, fsync, rename.

use super::layout::{MAX_SECTION_NAME, encode_header, encode_name};
use super::{ArtifactError, ArtifactKey, hash_bytes};
use std::collections::HashSet;
use std::fs::{self, File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Distinguishes temporary files of concurrent writers in one process.
static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes an artifact with `key` and the named `sections` (in this order) to `path`.
///
/// Atomic: the bytes go to a temporary file in the same directory, which is synced and
/// renamed over `path` (and, on Unix, the directory is synced), so a concurrent or later
/// reader sees either the previous file or the complete new one. On error the temporary
/// file is removed.
///
/// # Errors
///
/// [`ArtifactError::InvalidSectionName`] for an empty, over-long (more than
/// [`MAX_SECTION_NAME`] bytes), NUL-containing or repeated name (nothing is written);
/// [`ArtifactError::Io`] naming the file or directory that failed.
pub fn write_artifact(
    path: &Path,
    key: &ArtifactKey,
    sections: &[(&str, &[u8])],
) -> Result<(), ArtifactError> {
    let table = table(sections)?;
    let header = encode_header(key, &table);
    let io = |at: &Path| {
        let at = at.to_path_buf();
        move |source| ArtifactError::Io { path: at, source }
    };
    let file_name = path.file_name().ok_or_else(|| {
        io(path)(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a file path",
        ))
    })?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let temp = dir.join(format!(
        ".{}.{}.{}.tmp",
        file_name.to_string_lossy(),
        std::process::id(),
        TEMP_COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let file = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&temp)
        .map_err(io(&temp))?;
    let written = fill(file, &header, sections)
        .map_err(io(&temp))
        .and_then(|()| fs::rename(&temp, path).map_err(io(path)));
    if written.is_err() {
        // Best effort: the temporary name is ours alone, nobody else will clean it up.
        let _ = fs::remove_file(&temp);
    }
    written?;
    sync_dir(&dir).map_err(io(&dir))?;
    tracing::debug!(
        path = %path.display(),
        sections = sections.len(),
        bytes = header.len() + sections.iter().map(|(_, b)| b.len()).sum::<usize>(),
        "artifact written"
    );
    Ok(())
}

/// Validated names with each section's length and checksum.
fn table(
    sections: &[(&str, &[u8])],
) -> Result<Vec<([u8; MAX_SECTION_NAME], u64, u64)>, ArtifactError> {
    let mut seen = HashSet::new();
    sections
        .iter()
        .map(|&(name, bytes)| {
            let invalid = |reason| ArtifactError::InvalidSectionName {
                name: name.to_owned(),
                reason,
            };
            let raw = encode_name(name).map_err(invalid)?;
            if !seen.insert(name) {
                return Err(invalid("repeated"));
            }
            Ok((raw, bytes.len() as u64, hash_bytes(bytes)))
        })
        .collect()
}

/// Writes header and sections, then syncs the file to disk.
fn fill(file: File, header: &[u8], sections: &[(&str, &[u8])]) -> std::io::Result<()> {
    let mut out = BufWriter::new(file);
    out.write_all(header)?;
    for (_, bytes) in sections {
        out.write_all(bytes)?;
    }
    let file = out.into_inner().map_err(|e| e.into_error())?;
    file.sync_all()
}

/// Makes the rename durable.
#[cfg(unix)]
fn sync_dir(dir: &Path) -> std::io::Result<()> {
    File::open(dir)?.sync_all()
}

/// Directories cannot be opened for syncing here; the rename is still atomic.
#[cfg(not(unix))]
fn sync_dir(_dir: &Path) -> std::io::Result<()> {
    Ok(())
}
