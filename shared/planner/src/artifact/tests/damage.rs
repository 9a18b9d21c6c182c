//! Damage detection: every single-byte flip, every truncation, foreign files, stale keys.
//! A damaged artifact must be reported, never returned as data.

use super::super::*;
use super::{KEY, TempDir, small_artifact};
use proptest::prelude::*;

#[test]
fn every_single_byte_flip_is_detected() {
    let dir = TempDir::new("flip");
    let path = dir.file("good");
    small_artifact(&path);
    let good = std::fs::read(&path).unwrap();
    let damaged = dir.file("damaged");
    for offset in 0..good.len() {
        for mask in [0x01u8, 0x80, 0xff] {
            let mut bytes = good.clone();
            bytes[offset] ^= mask;
            std::fs::write(&damaged, &bytes).unwrap();
            match read_artifact(&damaged, &KEY) {
                Err(
                    ArtifactError::Corrupt { .. }
                    | ArtifactError::BadMagic { .. }
                    | ArtifactError::StaleKey { .. }
                    | ArtifactError::UnsupportedFormatVersion { .. },
                ) => {}
                other => panic!("flip {mask:#04x} at byte {offset} gave {other:?}"),
            }
        }
    }
}

#[test]
fn every_truncation_and_any_extension_is_detected() {
    let dir = TempDir::new("truncate");
    let path = dir.file("good");
    small_artifact(&path);
    let good = std::fs::read(&path).unwrap();
    let short = dir.file("short");
    for len in 0..good.len() {
        std::fs::write(&short, &good[..len]).unwrap();
        match read_artifact(&short, &KEY) {
            Err(ArtifactError::Corrupt { .. }) => {}
            other => panic!("truncation to {len} bytes gave {other:?}"),
        }
    }
    let mut long = good.clone();
    long.push(0);
    std::fs::write(&short, &long).unwrap();
    assert!(
        matches!(read_artifact(&short, &KEY), Err(ArtifactError::Corrupt { section, .. }) if section == "trailing bytes")
    );
}

#[test]
fn a_damaged_section_is_named() {
    let dir = TempDir::new("named");
    let path = dir.file("a");
    small_artifact(&path);
    let mut bytes = std::fs::read(&path).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 1;
    std::fs::write(&path, &bytes).unwrap();
    let err = read_artifact(&path, &KEY).unwrap_err();
    assert!(
        matches!(&err, ArtifactError::Corrupt { section, .. } if section == "graph"),
        "{err}"
    );
    assert!(err.to_string().contains(&path.display().to_string()));
}

#[test]
fn a_different_key_is_stale() {
    let dir = TempDir::new("stale");
    let path = dir.file("a");
    small_artifact(&path);
    let others = [
        ArtifactKey {
            part_hash: KEY.part_hash ^ 1,
            ..KEY
        },
        ArtifactKey {
            gripper_hash: 0,
            ..KEY
        },
        ArtifactKey {
            algorithm_version: KEY.algorithm_version + 1,
            ..KEY
        },
    ];
    for other in others {
        match read_artifact(&path, &other) {
            Err(ArtifactError::StaleKey {
                expected, found, ..
            }) => {
                assert_eq!((expected, found), (other, KEY));
            }
            result => panic!("{other} gave {result:?}"),
        }
    }
}

#[test]
fn foreign_and_future_files_are_recognised() {
    let dir = TempDir::new("foreign");
    let path = dir.file("a");
    std::fs::write(&path, b"\x7fELF and the rest of a binary").unwrap();
    assert!(matches!(
        read_artifact(&path, &KEY),
        Err(ArtifactError::BadMagic { .. })
    ));
    let mut future = b"PINGRIP\0".to_vec();
    future.extend(2u32.to_le_bytes());
    future.extend([0; 64]);
    std::fs::write(&path, &future).unwrap();
    assert!(matches!(
        read_artifact(&path, &KEY),
        Err(ArtifactError::UnsupportedFormatVersion {
            found: 2,
            supported: 1,
            ..
        })
    ));
    let missing = dir.file("missing");
    assert!(
        matches!(read_artifact(&missing, &KEY), Err(ArtifactError::Io { path, .. }) if path == missing)
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Random contents, one random byte damaged: reported, never returned.
    #[test]
    fn random_artifacts_reject_any_flip(
        payloads in prop::collection::vec(prop::collection::vec(any::<u8>(), 0..40), 0..5),
        at in any::<prop::sample::Index>(),
        mask in 1u8..,
    ) {
        let dir = TempDir::new("random-flip");
        let path = dir.file("a");
        let names = ["a", "bb", "grasps", "csr.targets", "0123456789abcdef"];
        let sections: Vec<(&str, &[u8])> =
            names.iter().zip(&payloads).map(|(n, p)| (*n, p.as_slice())).collect();
        write_artifact(&path, &KEY, &sections).unwrap();
        let expected: Vec<(String, Vec<u8>)> =
            sections.iter().map(|(n, b)| (n.to_string(), b.to_vec())).collect();
        prop_assert_eq!(read_artifact(&path, &KEY).unwrap(), expected);
        let mut bytes = std::fs::read(&path).unwrap();
        let offset = at.index(bytes.len());
        bytes[offset] ^= mask;
        std::fs::write(&path, &bytes).unwrap();
        prop_assert!(read_artifact(&path, &KEY).is_err(), "flip at {} accepted", offset);
    }
}
