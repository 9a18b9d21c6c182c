//! Byte layout of the header (see the table in [`super`]): encoding and decoding, no I/O.

use super::ArtifactKey;
use std::collections::HashSet;

/// First eight bytes of every artifact.
pub const MAGIC: [u8; 8] = *b"PINGRIP\0";
/// The format version written, and the only one read, by this build.
pub const FORMAT_VERSION: u32 = 1;
/// Longest section name in bytes (UTF-8, no NUL).
pub const MAX_SECTION_NAME: usize = 16;

/// Magic, version, key and section count.
pub(super) const PREFIX_LEN: usize = 36;
/// One section table entry: name, offset, length, checksum.
const ENTRY_LEN: usize = MAX_SECTION_NAME + 24;
/// The header checksum after the table.
const CHECKSUM_LEN: usize = 8;

/// One section as described by the table.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Entry {
    pub name: String,
    pub offset: u64,
    pub len: u64,
    pub checksum: u64,
}

/// What the fixed-size prefix says.
#[derive(Debug, Clone, Copy)]
pub(super) struct Prefix {
    pub key: ArtifactKey,
    pub count: u32,
}

/// Why a prefix cannot be used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum PrefixProblem {
    /// The bytes present do not match [`MAGIC`].
    BadMagic,
    /// The file ends inside the prefix.
    Truncated,
    /// Another format version.
    Version(u32),
}

/// Total header length (prefix, table and checksum) for `count` sections.
pub(super) fn header_len(count: u32) -> u64 {
    (PREFIX_LEN + CHECKSUM_LEN) as u64 + u64::from(count) * ENTRY_LEN as u64
}

/// `name` zero padded, or why it cannot be stored.
pub(super) fn encode_name(name: &str) -> Result<[u8; MAX_SECTION_NAME], &'static str> {
    if name.is_empty() {
        return Err("empty");
    }
    if name.len() > MAX_SECTION_NAME {
        return Err("longer than 16 bytes");
    }
    if name.contains('\0') {
        return Err("contains a NUL byte");
    }
    let mut raw = [0u8; MAX_SECTION_NAME];
    raw[..name.len()].copy_from_slice(name.as_bytes());
    Ok(raw)
}

/// The inverse of [`encode_name`]; `None` for anything it cannot have produced.
fn decode_name(raw: &[u8]) -> Option<String> {
    let len = raw.iter().position(|&b| b == 0).unwrap_or(raw.len());
    if len == 0 || raw[len..].iter().any(|&b| b != 0) {
        return None;
    }
    String::from_utf8(raw[..len].to_vec()).ok()
}

/// The complete header for sections with the given names, lengths and checksums, which
/// follow it back to back.
pub(super) fn encode_header(
    key: &ArtifactKey,
    sections: &[([u8; MAX_SECTION_NAME], u64, u64)],
) -> Vec<u8> {
    let count = sections.len() as u32;
    let mut out = Vec::with_capacity(header_len(count) as usize);
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&key.part_hash.to_le_bytes());
    out.extend_from_slice(&key.gripper_hash.to_le_bytes());
    out.extend_from_slice(&key.algorithm_version.to_le_bytes());
    out.extend_from_slice(&count.to_le_bytes());
    let mut offset = header_len(count);
    for (name, len, checksum) in sections {
        out.extend_from_slice(name);
        out.extend_from_slice(&offset.to_le_bytes());
        out.extend_from_slice(&len.to_le_bytes());
        out.extend_from_slice(&checksum.to_le_bytes());
        offset += len;
    }
    let checksum = super::hash_bytes(&out);
    out.extend_from_slice(&checksum.to_le_bytes());
    out
}

/// Decodes the first [`PREFIX_LEN`] bytes (fewer if the file is shorter). The magic is
/// checked first, then the version, then the length.
pub(super) fn parse_prefix(bytes: &[u8]) -> Result<Prefix, PrefixProblem> {
    let magic_seen = bytes.len().min(MAGIC.len());
    if bytes[..magic_seen] != MAGIC[..magic_seen] {
        return Err(PrefixProblem::BadMagic);
    }
    if bytes.len() < 12 {
        return Err(PrefixProblem::Truncated);
    }
    let version = le_u32(bytes, 8);
    if version != FORMAT_VERSION {
        return Err(PrefixProblem::Version(version));
    }
    if bytes.len() < PREFIX_LEN {
        return Err(PrefixProblem::Truncated);
    }
    Ok(Prefix {
        key: ArtifactKey {
            part_hash: le_u64(bytes, 12),
            gripper_hash: le_u64(bytes, 20),
            algorithm_version: le_u32(bytes, 28),
        },
        count: le_u32(bytes, 32),
    })
}

/// Checks the header checksum of a complete header (`header_len(count)` bytes) and
/// decodes its table; `None` if the checksum fails or the table is not one that
/// [`encode_header`] writes (bad names, offsets not back to back).
pub(super) fn parse_table(header: &[u8], count: u32) -> Option<Vec<Entry>> {
    let body = header.len().checked_sub(CHECKSUM_LEN)?;
    if super::hash_bytes(&header[..body]) != le_u64(header, body) {
        return None;
    }
    let mut expected_offset = header_len(count);
    let mut entries: Vec<Entry> = Vec::with_capacity(count as usize);
    let mut names = HashSet::new();
    for raw in header[PREFIX_LEN..body].chunks_exact(ENTRY_LEN) {
        let name = decode_name(&raw[..MAX_SECTION_NAME])?;
        let entry = Entry {
            name,
            offset: le_u64(raw, 16),
            len: le_u64(raw, 24),
            checksum: le_u64(raw, 32),
        };
        if entry.offset != expected_offset || !names.insert(entry.name.clone()) {
            return None;
        }
        expected_offset = entry.offset.checked_add(entry.len)?;
        entries.push(entry);
    }
    Some(entries)
}

fn le_u32(bytes: &[u8], at: usize) -> u32 {
    let mut raw = [0u8; 4];
    raw.copy_from_slice(&bytes[at..at + 4]);
    u32::from_le_bytes(raw)
}

fn le_u64(bytes: &[u8], at: usize) -> u64 {
    let mut raw = [0u8; 8];
    raw.copy_from_slice(&bytes[at..at + 8]);
    u64::from_le_bytes(raw)
}
