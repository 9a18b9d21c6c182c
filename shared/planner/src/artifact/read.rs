//! Reading and verifying an artifact.

use super::layout::{
    FORMAT_VERSION, PREFIX_LEN, PrefixProblem, header_len, parse_prefix, parse_table,
};
use super::{ArtifactError, ArtifactKey, hash_bytes};
use std::fs::File;
use std::io::{ErrorKind, Read};
use std::path::Path;

/// Reads the artifact at `path`, checks that it was built for `expected`, and returns its
/// sections `(name, bytes)` in stored order.
///
/// Nothing is returned unless every byte checks out: magic, format version, header
/// checksum, key, each section's checksum and the exact file length. Each section is read
/// straight into its own buffer (no whole-file copy), so loading is bounded by disk or
/// page-cache bandwidth plus one xxh3 pass.
///
/// # Errors
///
/// In the order checked: [`ArtifactError::Io`], [`ArtifactError::BadMagic`],
/// [`ArtifactError::UnsupportedFormatVersion`], [`ArtifactError::Corrupt`] for the header,
/// [`ArtifactError::StaleKey`], then [`ArtifactError::Corrupt`] for a section or for
/// trailing bytes.
pub fn read_artifact(
    path: &Path,
    expected: &ArtifactKey,
) -> Result<Vec<(String, Vec<u8>)>, ArtifactError> {
    let io = |source| ArtifactError::Io {
        path: path.to_path_buf(),
        source,
    };
    let corrupt = |section: &str| ArtifactError::Corrupt {
        path: path.to_path_buf(),
        section: section.to_owned(),
    };
    let mut file = File::open(path).map_err(io)?;
    let file_len = file.metadata().map_err(io)?.len();

    let mut header = vec![0u8; PREFIX_LEN.min(file_len as usize)];
    read_exact(&mut file, &mut header).map_err(|e| e.map_or_else(|| corrupt("header"), io))?;
    let prefix = parse_prefix(&header).map_err(|problem| match problem {
        PrefixProblem::BadMagic => ArtifactError::BadMagic {
            path: path.to_path_buf(),
        },
        PrefixProblem::Truncated => corrupt("header"),
        PrefixProblem::Version(found) => ArtifactError::UnsupportedFormatVersion {
            path: path.to_path_buf(),
            found,
            supported: FORMAT_VERSION,
        },
    })?;
    let full_header = header_len(prefix.count);
    if full_header > file_len {
        return Err(corrupt("header"));
    }
    header.resize(full_header as usize, 0);
    read_exact(&mut file, &mut header[PREFIX_LEN..])
        .map_err(|e| e.map_or_else(|| corrupt("header"), io))?;
    let entries = parse_table(&header, prefix.count).ok_or_else(|| corrupt("header"))?;
    if prefix.key != *expected {
        return Err(ArtifactError::StaleKey {
            path: path.to_path_buf(),
            expected: *expected,
            found: prefix.key,
        });
    }

    let mut sections = Vec::with_capacity(entries.len());
    let mut end = full_header;
    for entry in entries {
        end = entry.offset + entry.len;
        if end > file_len {
            return Err(corrupt(&entry.name));
        }
        let mut bytes = vec![0u8; entry.len as usize];
        read_exact(&mut file, &mut bytes)
            .map_err(|e| e.map_or_else(|| corrupt(&entry.name), io))?;
        if hash_bytes(&bytes) != entry.checksum {
            return Err(corrupt(&entry.name));
        }
        sections.push((entry.name, bytes));
    }
    if end != file_len {
        return Err(corrupt("trailing bytes"));
    }
    Ok(sections)
}

/// `read_exact`, with a short read (the file shrank under us) as `Err(None)`.
fn read_exact(file: &mut File, buf: &mut [u8]) -> Result<(), Option<std::io::Error>> {
    file.read_exact(buf)
        .map_err(|e| (e.kind() != ErrorKind::UnexpectedEof).then_some(e))
}
