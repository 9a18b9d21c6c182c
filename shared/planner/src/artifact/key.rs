//! What an artifact was built from.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Identity of the inputs an artifact was computed from. A reader asks for the key it
/// needs; any difference makes the artifact stale.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub struct ArtifactKey {
    /// Hash of the part (e.g. [`hash_bytes`] of its canonical mesh bytes).
    pub part_hash: u64,
    /// Hash of the gripper description.
    pub gripper_hash: u64,
    /// Version of the algorithm that produced the payload; bump it when results change.
    pub algorithm_version: u32,
}

impl fmt::Display for ArtifactKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "part {:016x}, gripper {:016x}, algorithm v{}",
            self.part_hash, self.gripper_hash, self.algorithm_version
        )
    }
}

/// The 64-bit xxh3 hash of `bytes` (seed 0), as used for every artifact checksum.
///
/// ```
/// use pingrip_planner::artifact::hash_bytes;
///
/// assert_eq!(hash_bytes(b""), 0x2d06_8005_38d3_94c2);
/// assert_ne!(hash_bytes(b"a"), hash_bytes(b"b"));
/// ```
pub fn hash_bytes(bytes: &[u8]) -> u64 {
    xxhash_rust::xxh3::xxh3_64(bytes)
}
