//! Zero-area slivers: a cap (a vertex on the opposite edge) is removed by flipping that
//! edge, a needle (a vertex next to another) by collapsing its short edge, a flap whose
//! surface is closed without it is dropped; each is reported, and refused under strict.
//! A sliver that no step removes without breaking the surface stays refused.

use crate::common::{Noise, check_invariants, data_dir, diagonal, face_signature_near};
use nalgebra::{Point3, Vector3};
use pingrip_geometry::Part;
use pingrip_geometry::mesh::{LoadOptions, MeshErrorKind, load_part, part_from_triangles};
use pingrip_test_fixtures::{bundled, strict};

/// `part`'s triangles with the edge from corner 0 to corner 1 of triangle `t` split on
/// one side by a vertex at `along` (0..1) of it, moved off the edge by `off` mm: that
/// triangle becomes two, and a sliver closes the other side.
fn with_sliver(part: &Part, t: usize, along: f64, off: f64) -> (Vec<Point3<f64>>, Vec<[usize; 3]>) {
    let mut v = part.vertices.clone();
    let mut tris = part.triangles.clone();
    let [a, b, c] = tris[t];
    let normal = (v[b] - v[a]).cross(&(v[c] - v[a])).normalize();
    let m = v.len();
    v.push(v[a] + (v[b] - v[a]) * along + normal * off);
    tris[t] = [a, m, c];
    tris.insert(t + 1, [m, b, c]);
    tris.push([b, m, a]);
    (v, tris)
}

#[test]
fn a_cap_sliver_is_flipped_away_and_reported() {
    let part = bundled("chamfered_block.obj");
    let off = 1e-9 * diagonal(&part);
    for t in 0..part.triangles.len() {
        let (v, tris) = with_sliver(&part, t, 0.5, off);
        let fixed = part_from_triangles("block", v.clone(), tris.clone(), &LoadOptions::default())
            .unwrap_or_else(|e| panic!("triangle {t}: {e}"));
        let r = &fixed.report.repairs;
        assert_eq!(
            (r.slivers_flipped, r.slivers()),
            (1, 1),
            "triangle {t}: {r:?}"
        );
        assert_eq!(
            face_signature_near(&fixed, &part, 1e-9),
            face_signature_near(&part, &part, 1e-9),
            "triangle {t}"
        );
        check_invariants(&fixed);
        assert!(
            fixed
                .report
                .notes
                .iter()
                .any(|n| n.starts_with("block: 1 zero-area slivers") && n.contains("1 by flipping")),
            "{:?}",
            fixed.report.notes
        );
        let err = part_from_triangles("block", v, tris, &strict()).expect_err("strict");
        assert_eq!(err.kind(), MeshErrorKind::DegenerateFace, "{err}");
        assert!(err.message().contains("has zero area (height"), "{err}");
    }
}

#[test]
fn a_needle_sliver_is_collapsed_and_reported() {
    let part = bundled("chamfered_block.obj");
    let tol = 1e-6 * diagonal(&part);
    // The new vertex lies 0.6 tolerance from an end, so no weld (here none at all)
    // merges it; the triangles at it are needles.
    let no_weld = LoadOptions {
        weld_mm: Some(0.0),
        ..LoadOptions::default()
    };
    let edge = (part.vertices[part.triangles[0][1]] - part.vertices[part.triangles[0][0]]).norm();
    let (v, tris) = with_sliver(&part, 0, 0.6 * tol / edge, 1e-9 * diagonal(&part));
    let fixed = part_from_triangles("block", v.clone(), tris.clone(), &no_weld)
        .unwrap_or_else(|e| panic!("{e}"));
    let r = &fixed.report.repairs;
    assert!(r.slivers_collapsed >= 1, "{r:?}");
    assert_eq!(fixed.vertices.len(), part.vertices.len(), "{r:?}");
    assert_eq!(
        face_signature_near(&fixed, &part, 1e-9),
        face_signature_near(&part, &part, 1e-9)
    );
    let err = part_from_triangles("block", v, tris, &strict()).expect_err("strict");
    assert_eq!(err.kind(), MeshErrorKind::DegenerateFace, "{err}");
}

#[test]
fn a_zero_area_flap_on_a_closed_surface_is_dropped() {
    // Face 1 (1 5 2) lies along the edge 1-2 of an otherwise closed tetrahedron; strict
    // loading refuses it (tests/malformed_meshes.rs).
    let part = load_part(
        &data_dir().join("degenerate_zero_area.obj"),
        &LoadOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let r = &part.report.repairs;
    assert_eq!((r.slivers_removed, r.slivers()), (1, 1), "{r:?}");
    assert_eq!(r.unused_vertices, 0, "{r:?}");
    assert_eq!(part.faces.len(), 4);
    assert_eq!(part.vertices.len(), 4);
}

#[test]
fn a_sliver_no_step_can_remove_stays_refused() {
    // A cap on a tetrahedron's edge with its mirror image: two zero-area triangles
    // back to back, closed between themselves. Dropping either opens the surface, and
    // the neighbour across the long edge is the other sliver.
    let v = vec![
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(10.0, 0.0, 0.0),
        Point3::new(0.0, 10.0, 0.0),
        Point3::new(0.0, 0.0, 10.0),
        Point3::new(5.0, 1e-9, 20.0),
        Point3::new(15.0, 1e-9, 20.0),
        Point3::new(10.0, 0.0, 20.0),
    ];
    let t = vec![
        [0, 2, 1],
        [0, 1, 3],
        [1, 2, 3],
        [0, 3, 2],
        [4, 5, 6],
        [5, 4, 6],
    ];
    let err = part_from_triangles("pillow", v, t, &LoadOptions::default()).expect_err("sliver");
    assert_eq!(err.kind(), MeshErrorKind::DegenerateFace, "{err}");
    assert!(
        err.message().starts_with("face 5 has zero area (height"),
        "{err}"
    );
}

#[test]
fn slivers_in_a_soup_are_removed_after_welding() {
    // The cap of the first test, as an STL-like soup with 1e-12 relative noise.
    let part = bundled("chamfered_block.obj");
    let (v, tris) = with_sliver(&part, 3, 0.3, 1e-9 * diagonal(&part));
    let mut noise = Noise(11);
    let mut soup = Vec::new();
    for t in &tris {
        for &k in t {
            let shift = Vector3::new(noise.next(), noise.next(), noise.next());
            soup.push(v[k] + shift * 1e-12 * v[k].coords.norm());
        }
    }
    let soup_tris = (0..tris.len())
        .map(|i| [3 * i, 3 * i + 1, 3 * i + 2])
        .collect();
    let fixed = part_from_triangles("soup", soup, soup_tris, &LoadOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(fixed.report.repairs.slivers(), 1);
    assert!(fixed.report.repairs.vertices_welded > 0);
    assert_eq!(fixed.faces.len(), part.faces.len());
}

#[test]
fn a_fan_of_slivers_along_one_edge_is_removed() {
    // The edge a b of triangle 0 split on its side at three points, closed on the other
    // side by a fan of three slivers from a (as tessellators leave at T-junctions).
    let part = bundled("chamfered_block.obj");
    let off = 1e-9 * diagonal(&part);
    for t in [0, 5, 11] {
        let mut v = part.vertices.clone();
        let mut tris = part.triangles.clone();
        let [a, b, c] = tris[t];
        let normal = (v[b] - v[a]).cross(&(v[c] - v[a])).normalize();
        let m: Vec<usize> = [0.2, 0.5, 0.7]
            .iter()
            .map(|&s| {
                v.push(v[a] + (v[b] - v[a]) * s + normal * off);
                v.len() - 1
            })
            .collect();
        tris[t] = [a, m[0], c];
        tris.extend([[m[0], m[1], c], [m[1], m[2], c], [m[2], b, c]]);
        tris.extend([[a, b, m[2]], [a, m[2], m[1]], [a, m[1], m[0]]]);
        let fixed = part_from_triangles("fan", v, tris, &LoadOptions::default())
            .unwrap_or_else(|e| panic!("triangle {t}: {e}"));
        assert_eq!(
            fixed.report.repairs.slivers(),
            3,
            "{:?}",
            fixed.report.repairs
        );
        assert_eq!(
            face_signature_near(&fixed, &part, 1e-9),
            face_signature_near(&part, &part, 1e-9),
            "triangle {t}"
        );
        check_invariants(&fixed);
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(96))]

    /// A cap anywhere on any edge of the block, off the edge by less than half the
    /// tolerance either way, is removed and the faces are the block's.
    #[test]
    fn any_cap_within_the_tolerance_is_removed(
        t in 0usize..28,
        along in 0.05..0.95f64,
        off in -0.5..0.5f64,
    ) {
        let part = bundled("chamfered_block.obj");
        let t = t % part.triangles.len();
        let tol = 1e-6 * diagonal(&part);
        let (v, tris) = with_sliver(&part, t, along, off * tol);
        let fixed = part_from_triangles("cap", v, tris, &LoadOptions::default());
        proptest::prop_assert!(fixed.is_ok(), "{:?}", fixed.err().map(|e| e.to_string()));
        let fixed = fixed.unwrap();
        proptest::prop_assert_eq!(fixed.report.repairs.slivers(), 1);
        proptest::prop_assert_eq!(
            face_signature_near(&fixed, &part, tol),
            face_signature_near(&part, &part, tol)
        );
    }
}

#[test]
fn two_hundred_caps_on_a_cad_part_are_all_removed() {
    let path = pingrip_test_fixtures::cad_dir().join("turned_shaft.stl");
    let part = load_part(&path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let off = 1e-9 * diagonal(&part);
    let mut v = part.vertices.clone();
    let mut tris = part.triangles.clone();
    let mut used = std::collections::HashSet::new();
    let mut caps = 0;
    for t in (0..part.triangles.len()).step_by(37) {
        let [a, b, c] = part.triangles[t];
        // One cap per edge, and none on the triangle across an edge already split.
        if [a, b, c].iter().any(|x| used.contains(x)) {
            continue;
        }
        used.extend([a, b, c]);
        let normal = (v[b] - v[a]).cross(&(v[c] - v[a])).normalize();
        let m = v.len();
        v.push(v[a] + (v[b] - v[a]) * 0.4 + normal * off);
        tris[t] = [a, m, c];
        tris.extend([[m, b, c], [b, m, a]]);
        caps += 1;
    }
    assert!(caps > 150, "{caps}");
    let fixed = part_from_triangles("shaft", v, tris, &LoadOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        fixed.report.repairs.slivers(),
        caps,
        "{:?}",
        fixed.report.repairs
    );
    assert_eq!(fixed.report.planar_faces, part.report.planar_faces);
    assert_eq!(fixed.faces.len(), part.faces.len());
}
