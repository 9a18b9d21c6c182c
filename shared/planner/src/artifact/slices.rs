//! Flat `u32` / `f64` arrays as section bytes: little-endian, no per-element overhead.
//!
//! The conversions are plain `to_le_bytes` / `from_le_bytes` loops over exact chunks,
//! which the optimiser turns into straight copies on little-endian targets (a 10 M
//! element `u32` section converts in a few milliseconds), without `unsafe` or bytemuck.

use super::ArtifactError;

/// `values` as little-endian bytes, 4 per element.
pub fn u32s_to_bytes(values: &[u32]) -> Vec<u8> {
    let mut out = vec![0u8; values.len() * 4];
    for (chunk, v) in out.chunks_exact_mut(4).zip(values) {
        chunk.copy_from_slice(&v.to_le_bytes());
    }
    out
}

/// `values` as little-endian bytes, 8 per element (bit exact: NaN payloads and `-0.0`
/// survive).
pub fn f64s_to_bytes(values: &[f64]) -> Vec<u8> {
    let mut out = vec![0u8; values.len() * 8];
    for (chunk, v) in out.chunks_exact_mut(8).zip(values) {
        chunk.copy_from_slice(&v.to_le_bytes());
    }
    out
}

/// The inverse of [`u32s_to_bytes`] for the section called `section` (the name is only
/// used in the error).
///
/// # Errors
///
/// [`ArtifactError::BadElementSize`] if `bytes.len()` is not a multiple of 4.
///
/// ```
/// use pingrip_planner::artifact::{bytes_to_u32s, u32s_to_bytes};
///
/// let bytes = u32s_to_bytes(&[7, u32::MAX]);
/// assert_eq!(bytes_to_u32s("ids", &bytes)?, vec![7, u32::MAX]);
/// assert!(bytes_to_u32s("ids", &bytes[1..]).is_err());
/// # Ok::<(), pingrip_planner::artifact::ArtifactError>(())
/// ```
pub fn bytes_to_u32s(section: &str, bytes: &[u8]) -> Result<Vec<u32>, ArtifactError> {
    check_len(section, bytes.len(), 4)?;
    Ok(bytes
        .chunks_exact(4)
        .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect())
}

/// The inverse of [`f64s_to_bytes`] for the section called `section`.
///
/// # Errors
///
/// [`ArtifactError::BadElementSize`] if `bytes.len()` is not a multiple of 8.
pub fn bytes_to_f64s(section: &str, bytes: &[u8]) -> Result<Vec<f64>, ArtifactError> {
    check_len(section, bytes.len(), 8)?;
    Ok(bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
        .collect())
}

/// The bytes of the section called `name` in the result of [`super::read_artifact`].
pub fn section<'a>(sections: &'a [(String, Vec<u8>)], name: &str) -> Option<&'a [u8]> {
    sections
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, bytes)| bytes.as_slice())
}

/// `Ok` if `len` bytes are whole `element`-byte elements.
pub(super) fn check_len(section: &str, len: usize, element: usize) -> Result<(), ArtifactError> {
    if len.is_multiple_of(element) {
        Ok(())
    } else {
        Err(ArtifactError::BadElementSize {
            section: section.to_owned(),
            len,
            element,
        })
    }
}
