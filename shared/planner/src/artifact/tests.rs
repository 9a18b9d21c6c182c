//! Round trips, the pinned format, names and element sizes; damage in [`damage`].

use super::*;
use proptest::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU32, Ordering};

mod damage;

/// A fresh directory under the system temp dir, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        static NEXT: AtomicU32 = AtomicU32::new(0);
        let n = NEXT.fetch_add(1, Ordering::Relaxed);
        let dir =
            std::env::temp_dir().join(format!("pingrip-artifact-{tag}-{}-{n}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }

    fn file(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    fn entries(&self) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(&self.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

const KEY: ArtifactKey = ArtifactKey {
    part_hash: 0x1122_3344_5566_7788,
    gripper_hash: 0x99aa_bbcc_ddee_ff00,
    algorithm_version: 3,
};

fn small_artifact(path: &Path) {
    write_artifact(
        path,
        &KEY,
        &[
            ("grasps", &[1, 2, 3, 4, 5]),
            ("empty", &[]),
            ("graph", b"xyz"),
        ],
    )
    .unwrap();
}

fn owned(sections: &[(&str, &[u8])]) -> Vec<(String, Vec<u8>)> {
    sections
        .iter()
        .map(|(n, b)| (n.to_string(), b.to_vec()))
        .collect()
}

#[test]
fn round_trip_keeps_names_order_and_bytes() {
    let dir = TempDir::new("round-trip");
    let path = dir.file("a.pingrip-artifact");
    let big: Vec<u8> = (0..100_000u32).map(|i| (i * 7) as u8).collect();
    let sections: [(&str, &[u8]); 4] = [
        ("z", b"last?"),
        ("sixteen-bytes-ok", &big),
        ("e", &[]),
        ("a", b"1"),
    ];
    write_artifact(&path, &KEY, &sections).unwrap();
    assert_eq!(read_artifact(&path, &KEY).unwrap(), owned(&sections));
    write_artifact(&path, &KEY, &[]).unwrap();
    assert!(read_artifact(&path, &KEY).unwrap().is_empty());
    assert_eq!(
        dir.entries(),
        vec!["a.pingrip-artifact"],
        "no temporary file left behind"
    );
}

#[test]
fn the_format_is_pinned() {
    let dir = TempDir::new("pinned");
    let path = dir.file("p");
    let key = ArtifactKey {
        part_hash: 1,
        gripper_hash: 2,
        algorithm_version: 3,
    };
    write_artifact(&path, &key, &[("ab", b"xyz")]).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let mut expected = b"PINGRIP\0".to_vec();
    expected.extend([1, 0, 0, 0]); // format version 1
    expected.extend([1, 0, 0, 0, 0, 0, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 3, 0, 0, 0]);
    expected.extend([1, 0, 0, 0]); // one section
    expected.extend(b"ab\0\0\0\0\0\0\0\0\0\0\0\0\0\0");
    expected.extend(84u64.to_le_bytes()); // offset = 36 + 40 + 8
    expected.extend(3u64.to_le_bytes());
    expected.extend(hash_bytes(b"xyz").to_le_bytes());
    let header_checksum = hash_bytes(&expected);
    expected.extend(header_checksum.to_le_bytes());
    expected.extend(b"xyz");
    assert_eq!(bytes, expected);
    assert_eq!(FORMAT_VERSION, 1);
    assert_eq!(MAGIC, *b"PINGRIP\0");
}

#[test]
fn invalid_names_write_nothing() {
    let dir = TempDir::new("names");
    let path = dir.file("a");
    for names in [
        vec![""],
        vec!["seventeen-bytes!!"],
        vec!["nul\0"],
        vec!["x", "x"],
    ] {
        let sections: Vec<(&str, &[u8])> = names.iter().map(|&n| (n, &b"1"[..])).collect();
        assert!(matches!(
            write_artifact(&path, &KEY, &sections),
            Err(ArtifactError::InvalidSectionName { .. })
        ));
    }
    assert!(dir.entries().is_empty());
    let unwritable = dir.file("no-such-dir").join("a");
    assert!(matches!(
        write_artifact(&unwritable, &KEY, &[]),
        Err(ArtifactError::Io { .. })
    ));
}

#[test]
fn overwriting_replaces_the_file() {
    let dir = TempDir::new("overwrite");
    let path = dir.file("a");
    small_artifact(&path);
    let newer = ArtifactKey {
        algorithm_version: 4,
        ..KEY
    };
    write_artifact(&path, &newer, &[("v", b"4")]).unwrap();
    assert_eq!(read_artifact(&path, &newer).unwrap(), owned(&[("v", b"4")]));
    assert!(matches!(
        read_artifact(&path, &KEY),
        Err(ArtifactError::StaleKey { .. })
    ));
    assert_eq!(dir.entries(), vec!["a"]);
}

#[test]
fn section_lookup_and_element_sizes() {
    let sections = owned(&[("a", b"12345678"), ("b", b"123")]);
    assert_eq!(section(&sections, "b"), Some(&b"123"[..]));
    assert_eq!(section(&sections, "c"), None);
    assert!(matches!(
        bytes_to_u32s("b", b"123"),
        Err(ArtifactError::BadElementSize {
            len: 3,
            element: 4,
            ..
        })
    ));
    assert!(bytes_to_f64s("a", b"1234").is_err());
    assert_eq!(bytes_to_f64s("a", &[]).unwrap(), Vec::<f64>::new());
}

#[test]
fn artifact_file_decodes_sections_in_one_pass() {
    let dir = TempDir::new("file");
    let path = dir.file("a");
    // Longer than one 64 KiB read chunk, and not a multiple of it.
    let ids: Vec<u32> = (0..40_001u32)
        .map(|i| i.wrapping_mul(0x9e37_79b9))
        .collect();
    let xs: Vec<f64> = (0..20_003).map(|i| f64::from(i) * -0.25).collect();
    write_artifact(
        &path,
        &KEY,
        &[
            ("ids", &u32s_to_bytes(&ids)),
            ("xs", &f64s_to_bytes(&xs)),
            ("odd", b"12345"),
        ],
    )
    .unwrap();
    let mut file = ArtifactFile::open(&path, &KEY).unwrap();
    assert_eq!(file.key(), KEY);
    assert_eq!(file.section_len("xs"), Some(20_003 * 8));
    assert_eq!(file.read_f64s("xs").unwrap(), xs);
    assert_eq!(file.read_u32s("ids").unwrap(), ids);
    assert_eq!(file.read_bytes("odd").unwrap(), b"12345");
    assert!(matches!(
        file.read_u32s("odd"),
        Err(ArtifactError::BadElementSize { .. })
    ));
    assert!(matches!(
        file.read_u32s("nope"),
        Err(ArtifactError::MissingSection { .. })
    ));

    let mut bytes = std::fs::read(&path).unwrap();
    let inside_ids = bytes.len() - 5 - 20_003 * 8 - 100;
    bytes[inside_ids] ^= 4;
    std::fs::write(&path, &bytes).unwrap();
    let mut file = ArtifactFile::open(&path, &KEY).unwrap();
    assert_eq!(
        file.read_f64s("xs").unwrap(),
        xs,
        "an intact section still loads"
    );
    assert!(
        matches!(file.read_u32s("ids"), Err(ArtifactError::Corrupt { section, .. }) if section == "ids")
    );
}

#[test]
fn a_graph_payload_round_trips_and_is_validated() {
    let dir = TempDir::new("payload");
    let path = dir.file("graph");
    let graph =
        crate::graph::csr::Csr::from_edges(4, &mut [(0, 1), (0, 3), (3, 2), (2, 2)]).unwrap();
    save_payload(&path, &KEY, &graph).unwrap();
    assert_eq!(
        load_payload::<crate::graph::csr::Csr>(&path, &KEY).unwrap(),
        graph
    );
    // Checksums intact but the arrays are not a graph: target 9 on 4 nodes.
    let bad = [
        ("csr.offsets", u32s_to_bytes(&[0, 1, 1, 1, 1])),
        ("csr.targets", u32s_to_bytes(&[9])),
    ];
    let bad: Vec<(&str, &[u8])> = bad.iter().map(|(n, b)| (*n, b.as_slice())).collect();
    write_artifact(&path, &KEY, &bad).unwrap();
    let err = load_payload::<crate::graph::csr::Csr>(&path, &KEY).unwrap_err();
    assert!(matches!(err, ArtifactError::Invalid { .. }), "{err}");
    write_artifact(&path, &KEY, &bad[..1]).unwrap();
    let err = load_payload::<crate::graph::csr::Csr>(&path, &KEY).unwrap_err();
    assert!(
        matches!(err, ArtifactError::MissingSection { ref section, .. } if section == "csr.targets"),
        "{err}"
    );
}

proptest! {
    #[test]
    fn u32_sections_round_trip(values in prop::collection::vec(any::<u32>(), 0..300)) {
        let bytes = u32s_to_bytes(&values);
        prop_assert_eq!(bytes.len(), values.len() * 4);
        prop_assert_eq!(bytes_to_u32s("s", &bytes).unwrap(), values);
    }

    #[test]
    fn f64_sections_round_trip_bit_exactly(bits in prop::collection::vec(any::<u64>(), 0..300)) {
        let values: Vec<f64> = bits.iter().map(|&b| f64::from_bits(b)).collect();
        let back = bytes_to_f64s("s", &f64s_to_bytes(&values)).unwrap();
        prop_assert_eq!(back.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), bits);
    }
}
