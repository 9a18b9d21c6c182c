//! Opening an artifact: verify the header once, then load sections on demand.

use super::layout::{
    Entry, FORMAT_VERSION, PREFIX_LEN, PrefixProblem, header_len, parse_prefix, parse_table,
};
use super::{ArtifactError, ArtifactKey};
use std::fs::File;
use std::io::{ErrorKind, Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};
use xxhash_rust::xxh3::Xxh3;

/// Bytes read per step when decoding a section; a multiple of every element size.
const CHUNK: usize = 1 << 16;

/// An artifact whose header has been verified (magic, version, header checksum, key and
/// exact file length); sections are read and checksummed only when asked for.
///
/// ```
/// use pingrip_planner::artifact::{ArtifactFile, ArtifactKey, u32s_to_bytes, write_artifact};
///
/// let path = std::env::temp_dir().join(format!("pingrip-reader-doc-{}", std::process::id()));
/// let key = ArtifactKey { part_hash: 1, gripper_hash: 2, algorithm_version: 3 };
/// write_artifact(&path, &key, &[("offsets", &u32s_to_bytes(&[0, 2, 3]))])?;
///
/// let mut file = ArtifactFile::open(&path, &key)?;
/// assert_eq!(file.section_names().collect::<Vec<_>>(), ["offsets"]);
/// assert_eq!(file.read_u32s("offsets")?, vec![0, 2, 3]);
/// assert!(file.read_u32s("targets").is_err());
/// # std::fs::remove_file(&path)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct ArtifactFile {
    path: PathBuf,
    file: File,
    key: ArtifactKey,
    entries: Vec<Entry>,
}

impl ArtifactFile {
    /// Opens `path` and checks its header against `expected`.
    ///
    /// # Errors
    ///
    /// In the order checked: [`ArtifactError::Io`], [`ArtifactError::BadMagic`],
    /// [`ArtifactError::UnsupportedFormatVersion`], [`ArtifactError::Corrupt`] for the
    /// header, [`ArtifactError::StaleKey`], then [`ArtifactError::Corrupt`] for the first
    /// section that extends past the end of the file, or for trailing bytes.
    pub fn open(path: &Path, expected: &ArtifactKey) -> Result<Self, ArtifactError> {
        let mut file = File::open(path).map_err(|e| io_error(path, e))?;
        let file_len = file.metadata().map_err(|e| io_error(path, e))?.len();
        let mut header = vec![0u8; PREFIX_LEN.min(file_len as usize)];
        read_exact(&mut file, &mut header, path, "header")?;
        let prefix = parse_prefix(&header).map_err(|problem| match problem {
            PrefixProblem::BadMagic => ArtifactError::BadMagic {
                path: path.to_path_buf(),
            },
            PrefixProblem::Truncated => corrupt(path, "header"),
            PrefixProblem::Version(found) => ArtifactError::UnsupportedFormatVersion {
                path: path.to_path_buf(),
                found,
                supported: FORMAT_VERSION,
            },
        })?;
        let full_header = header_len(prefix.count);
        if full_header > file_len {
            return Err(corrupt(path, "header"));
        }
        header.resize(full_header as usize, 0);
        read_exact(&mut file, &mut header[PREFIX_LEN..], path, "header")?;
        let entries = parse_table(&header, prefix.count).ok_or_else(|| corrupt(path, "header"))?;
        if prefix.key != *expected {
            return Err(ArtifactError::StaleKey {
                path: path.to_path_buf(),
                expected: *expected,
                found: prefix.key,
            });
        }
        if let Some(cut) = entries.iter().find(|e| e.offset + e.len > file_len) {
            return Err(corrupt(path, &cut.name));
        }
        if entries.last().map_or(full_header, |e| e.offset + e.len) != file_len {
            return Err(corrupt(path, "trailing bytes"));
        }
        tracing::debug!(path = %path.display(), sections = entries.len(), bytes = file_len, "artifact opened");
        Ok(Self {
            path: path.to_path_buf(),
            file,
            key: prefix.key,
            entries,
        })
    }

    /// The file this was opened from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The key stored in (and verified against) the file.
    pub fn key(&self) -> ArtifactKey {
        self.key
    }

    /// Section names in stored order.
    pub fn section_names(&self) -> impl Iterator<Item = &str> {
        self.entries.iter().map(|e| e.name.as_str())
    }

    /// Length in bytes of section `name`, if present.
    pub fn section_len(&self, name: &str) -> Option<u64> {
        self.entries.iter().find(|e| e.name == name).map(|e| e.len)
    }

    /// The verified bytes of section `name`.
    ///
    /// # Errors
    ///
    /// [`ArtifactError::MissingSection`], [`ArtifactError::Io`], or
    /// [`ArtifactError::Corrupt`] if its checksum fails (the data is dropped).
    pub fn read_bytes(&mut self, name: &str) -> Result<Vec<u8>, ArtifactError> {
        let (offset, len, checksum) = self.locate(name, 1)?;
        let mut bytes = vec![0u8; len];
        self.seek(offset)?;
        read_exact(&mut self.file, &mut bytes, &self.path, name)?;
        if super::hash_bytes(&bytes) != checksum {
            return Err(corrupt(&self.path, name));
        }
        Ok(bytes)
    }

    /// Section `name` decoded as little-endian `u32`s, streamed (one pass, no byte copy
    /// of the whole section) and verified.
    ///
    /// # Errors
    ///
    /// As [`ArtifactFile::read_bytes`], and [`ArtifactError::BadElementSize`].
    pub fn read_u32s(&mut self, name: &str) -> Result<Vec<u32>, ArtifactError> {
        self.read_decoded(name, 4, |c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
    }

    /// Section `name` decoded as little-endian `f64`s, streamed and verified.
    ///
    /// # Errors
    ///
    /// As [`ArtifactFile::read_u32s`].
    pub fn read_f64s(&mut self, name: &str) -> Result<Vec<f64>, ArtifactError> {
        self.read_decoded(name, 8, |c| {
            f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]])
        })
    }

    fn read_decoded<T>(
        &mut self,
        name: &str,
        element: usize,
        decode: impl Fn(&[u8]) -> T,
    ) -> Result<Vec<T>, ArtifactError> {
        let (offset, len, checksum) = self.locate(name, element)?;
        self.seek(offset)?;
        let mut out = Vec::with_capacity(len / element);
        let mut hasher = Xxh3::new();
        let mut buf = vec![0u8; CHUNK.min(len)];
        let mut remaining = len;
        while remaining > 0 {
            let chunk = &mut buf[..CHUNK.min(remaining)];
            read_exact(&mut self.file, chunk, &self.path, name)?;
            hasher.update(chunk);
            out.extend(chunk.chunks_exact(element).map(&decode));
            remaining -= chunk.len();
        }
        if hasher.digest() != checksum {
            return Err(corrupt(&self.path, name));
        }
        Ok(out)
    }

    /// Offset, length and checksum of `name`, whose length must be a multiple of
    /// `element`.
    fn locate(&self, name: &str, element: usize) -> Result<(u64, usize, u64), ArtifactError> {
        let entry = self
            .entries
            .iter()
            .find(|e| e.name == name)
            .ok_or_else(|| ArtifactError::MissingSection {
                path: self.path.clone(),
                section: name.to_owned(),
            })?;
        // Lengths are bounded by the file length, checked at open.
        let len = entry.len as usize;
        super::slices::check_len(name, len, element)?;
        Ok((entry.offset, len, entry.checksum))
    }

    fn seek(&mut self, offset: u64) -> Result<(), ArtifactError> {
        self.file
            .seek(SeekFrom::Start(offset))
            .map(drop)
            .map_err(|e| io_error(&self.path, e))
    }
}

fn io_error(path: &Path, source: std::io::Error) -> ArtifactError {
    ArtifactError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn corrupt(path: &Path, section: &str) -> ArtifactError {
    ArtifactError::Corrupt {
        path: path.to_path_buf(),
        section: section.to_owned(),
    }
}

/// `read_exact`, with a short read (the file shrank under us) as corruption of `section`.
fn read_exact(
    file: &mut File,
    buf: &mut [u8],
    path: &Path,
    section: &str,
) -> Result<(), ArtifactError> {
    file.read_exact(buf).map_err(|e| match e.kind() {
        ErrorKind::UnexpectedEof => corrupt(path, section),
        _ => io_error(path, e),
    })
}
