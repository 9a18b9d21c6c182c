//! Welding: a triangle soup whose copies of one vertex differ by far less than the weld
//! length loads to the same faces as the clean part and reports the weld; strict loading
//! refuses it as open; a copy moved far beyond the weld length leaves a hole.

use crate::common::{Noise, corners, diagonal, face_signature_near};
use nalgebra::Point3;
use pingrip_geometry::Part;
use pingrip_geometry::mesh::{LoadOptions, MeshError, MeshErrorKind, part_from_triangles};
use pingrip_test_fixtures::{BUNDLED, bundled, strict};
use proptest::prelude::*;

/// The part as a soup (three vertices of its own per triangle), each coordinate moved by
/// `jitter(p, axis)`.
fn soup(
    part: &Part,
    mut jitter: impl FnMut(usize, usize) -> f64,
) -> (Vec<Point3<f64>>, Vec<[usize; 3]>) {
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for t in corners(part) {
        let first = vertices.len();
        for p in t {
            let k = vertices.len();
            vertices.push(Point3::new(
                p.x + jitter(k, 0),
                p.y + jitter(k, 1),
                p.z + jitter(k, 2),
            ));
        }
        triangles.push([first, first + 1, first + 2]);
    }
    (vertices, triangles)
}

fn load(
    name: &str,
    (v, t): (Vec<Point3<f64>>, Vec<[usize; 3]>),
    opts: &LoadOptions,
) -> Result<Part, MeshError> {
    part_from_triangles(name, v, t, opts)
}

#[test]
fn a_soup_with_relative_noise_loads_to_the_same_faces_and_reports_the_weld() {
    for name in BUNDLED {
        let part = bundled(name);
        let mut noise = Noise(7);
        let mesh = soup(&part, |_, _| 0.0);
        let copies = mesh.0.len();
        // ±1e-12 relative noise on every coordinate, as CAD exporters leave.
        let jittered = {
            let (v, t) = mesh;
            let v = v
                .into_iter()
                .map(|p| p.map(|c| c * (1.0 + 1e-12 * noise.next())))
                .collect();
            (v, t)
        };
        let welded = load(name, jittered.clone(), &LoadOptions::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(
            face_signature_near(&welded, &part, 1e-9),
            face_signature_near(&part, &part, 1e-9),
            "{name}"
        );
        let r = &welded.report.repairs;
        assert_eq!(
            r.vertices_merged + r.vertices_welded,
            copies - part.vertices.len(),
            "{name}: {r:?}"
        );
        assert!(r.vertices_welded > 0, "{name}: {r:?}");
        assert!(
            (r.weld_mm - 1e-6 * diagonal(&part)).abs() < 1e-12,
            "{name}: {r:?}"
        );
        let note = format!("{name}: {} vertices within", r.vertices_welded);
        assert!(
            welded
                .report
                .notes
                .iter()
                .any(|n| n.starts_with(&note) && n.ends_with("mm welded")),
            "{name}: {:?}",
            welded.report.notes
        );
        // Strict merges only equal positions: the jittered copies leave the surface open.
        let err = load(name, jittered, &strict()).expect_err(name);
        assert_eq!(err.kind(), MeshErrorKind::OpenSurface, "{name}: {err}");
    }
}

#[test]
fn an_absolute_weld_length_overrides_the_relative_one() {
    let part = bundled("chamfered_block.obj");
    // Copies up to 1.7e-4 mm apart: beyond the default weld (1e-6 × 54 mm), within
    // 1e-3 mm. The coplanarity tolerance (5.4e-4 mm) is raised above the noise so that
    // the faces still merge.
    let mut noise = Noise(3);
    let mesh = soup(&part, |_, _| 0.5e-4 * noise.next());
    let coarse = LoadOptions {
        coplanar_tolerance: 1e-5,
        ..LoadOptions::default()
    };
    let err = load("block", mesh.clone(), &coarse).expect_err("open");
    assert_eq!(err.kind(), MeshErrorKind::OpenSurface, "{err}");
    let opts = LoadOptions {
        weld_mm: Some(1e-3),
        ..coarse
    };
    let welded = load("block", mesh.clone(), &opts).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(welded.report.repairs.weld_mm, 1e-3);
    assert_eq!(
        face_signature_near(&welded, &part, 1e-3),
        face_signature_near(&part, &part, 1e-3)
    );
    let relative = LoadOptions {
        weld_tolerance: 1e-3 / diagonal(&part),
        ..coarse
    };
    assert!(load("block", mesh, &relative).is_ok());
}

#[test]
fn a_face_the_weld_collapses_is_dropped_and_counted() {
    let part = bundled("tetrahedron.obj");
    let (mut v, mut t) = soup(&part, |_, _| 0.0);
    // A needle-thin extra triangle whose corners all weld onto one edge's ends.
    let (a, b) = (v[t[0][0]], v[t[0][1]]);
    let first = v.len();
    v.extend([a, b, a + nalgebra::Vector3::new(1e-9, 0.0, 0.0)]);
    t.push([first, first + 1, first + 2]);
    let loaded = load("tetra", (v, t), &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(loaded.report.repairs.degenerate_dropped, 1);
    assert_eq!(loaded.faces.len(), 4);
    assert!(
        loaded
            .report
            .notes
            .iter()
            .any(|n| n.contains("1 faces reduced to an edge or a point")),
        "{:?}",
        loaded.report.notes
    );
}

/// Triangles and which vertex copy to move for the proptests: the tetrahedron and the
/// chamfered block (small, with coplanar triangles to merge).
fn small_part() -> impl Strategy<Value = &'static str> {
    prop_oneof![Just("tetrahedron.obj"), Just("chamfered_block.obj")]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Jitter below the weld length never changes the faces.
    #[test]
    fn jitter_below_the_weld_length_keeps_the_faces(
        name in small_part(),
        seed in any::<u64>(),
        amplitude in 0.0..0.25f64,
    ) {
        let part = bundled(name);
        let weld = 1e-6 * diagonal(&part);
        let mut noise = Noise(seed);
        // Each coordinate within ±0.25 weld: two copies are < 0.87 weld apart.
        let mesh = soup(&part, |_, _| amplitude * weld * noise.next());
        let welded = load(name, mesh, &LoadOptions::default());
        prop_assert!(welded.is_ok(), "{:?}", welded.err().map(|e| e.to_string()));
        let welded = welded.unwrap();
        prop_assert_eq!(
            face_signature_near(&welded, &part, weld),
            face_signature_near(&part, &part, weld)
        );
    }

    /// One copy moved far beyond the weld length leaves the surface open.
    #[test]
    fn one_copy_moved_beyond_the_weld_length_is_open(
        name in small_part(),
        which in any::<prop::sample::Index>(),
        direction in prop::array::uniform3(-1.0..1.0f64),
    ) {
        let part = bundled(name);
        let weld = 1e-6 * diagonal(&part);
        let n = 3 * part.triangles.len();
        let moved = which.index(n);
        let len = direction.iter().map(|c| c * c).sum::<f64>().sqrt().max(1e-3);
        let mesh = soup(&part, |k, axis| if k == moved { 100.0 * weld * direction[axis] / len } else { 0.0 });
        let err = load(name, mesh, &LoadOptions::default());
        prop_assert!(err.is_err());
        let err = err.err().unwrap();
        prop_assert_eq!(err.kind(), MeshErrorKind::OpenSurface, "{}", err);
    }
}
