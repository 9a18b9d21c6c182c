//! The OpenSCAD exports in deploy/parts/cad load with the default options, and each says
//! what it repaired; a copy broken beyond the tolerances (a triangle removed, one
//! triangle's winding flipped, an extra triangle on an existing edge) is refused with
//! the right kind and a message naming the file.

use crate::common::{Noise, corners, polygon_area};
use pingrip_geometry::Part;
use pingrip_geometry::mesh::part_from_triangles;
use pingrip_geometry::mesh::{LoadOptions, MeshErrorKind, MeshFormat, load_part, parse_part};
use pingrip_test_fixtures::{cad_dir, strict};

/// The STL files of deploy/parts/cad, by name, sorted.
fn cad_files() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(cad_dir())
        .expect("deploy/parts/cad exists")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".stl"))
        .collect();
    names.sort();
    assert!(names.len() >= 7, "the seven CAD parts are there: {names:?}");
    names
}

/// The 50-byte records of a binary STL.
fn records(bytes: &[u8]) -> Vec<[u8; 50]> {
    bytes[84..]
        .chunks_exact(50)
        .map(|r| r.try_into().expect("50 bytes"))
        .collect()
}

/// A binary STL of the header of `bytes` and `records`.
fn with_records(bytes: &[u8], records: &[[u8; 50]]) -> Vec<u8> {
    let mut out = bytes[..80].to_vec();
    out.extend((records.len() as u32).to_le_bytes());
    for r in records {
        out.extend(r);
    }
    out
}

/// Corner `k` of a record, as f32 bytes.
fn corner(record: &[u8; 50], k: usize) -> [u8; 12] {
    record[12 + 12 * k..24 + 12 * k]
        .try_into()
        .expect("12 bytes")
}

fn set_corner(record: &mut [u8; 50], k: usize, c: [u8; 12]) {
    record[12 + 12 * k..24 + 12 * k].copy_from_slice(&c);
}

/// The convex faces cover the triangles' area. (Within 1e-6: the corners are f32 and
/// nearly coplanar triangles merge into one plane within the coplanarity tolerance, so
/// the 1e-9 of `common::check_invariants` is too tight for these files.)
fn check_cover(part: &Part) {
    let area =
        |lp: &[usize]| polygon_area(&lp.iter().map(|&v| part.vertices[v]).collect::<Vec<_>>());
    let faces: f64 = part.faces.iter().map(|f| area(&f.vertices)).sum();
    let triangles: f64 = part.triangles.iter().map(|t| area(t)).sum();
    assert!(
        (faces - triangles).abs() <= 1e-6 * triangles,
        "{}: faces cover {faces}, triangles {triangles}",
        part.name
    );
}

#[test]
fn every_cad_part_loads_and_reports_its_repairs() {
    for name in cad_files() {
        let path = cad_dir().join(&name);
        let part = load_part(&path, &LoadOptions::default())
            .unwrap_or_else(|e| panic!("{name} should load: {e}"));
        check_cover(&part);
        let r = &part.report.repairs;
        // An STL is a soup: every corner is stored once per triangle.
        assert!(r.vertices_merged > 0, "{name}: {r:?}");
        assert!(
            r.weld_mm > 0.0 && r.length_tolerance_mm > 0.0,
            "{name}: {r:?}"
        );
        assert!(
            part.report
                .notes
                .iter()
                .any(|n| n.starts_with(&format!("{name}: ")) && n.contains("merged")),
            "{name}: {:?}",
            part.report.notes
        );
        // These exports are clean: strict loading agrees.
        let exact = load_part(&path, &strict()).unwrap_or_else(|e| panic!("{name} strict: {e}"));
        assert_eq!(exact.faces.len(), part.faces.len(), "{name}");
    }
}

#[test]
fn a_cad_part_with_a_triangle_removed_is_open() {
    for name in cad_files() {
        let bytes = std::fs::read(cad_dir().join(&name)).expect("read");
        let mut recs = records(&bytes);
        recs.remove(recs.len() / 2);
        let err = parse_part(
            &name,
            &with_records(&bytes, &recs),
            MeshFormat::Stl,
            &LoadOptions::default(),
        )
        .expect_err(&name);
        assert_eq!(err.kind(), MeshErrorKind::OpenSurface, "{err}");
        assert!(
            err.to_string()
                .starts_with(&format!("{name}: edge between")),
            "{err}"
        );
        assert!(err.message().contains("the surface is not closed"), "{err}");
    }
}

#[test]
fn a_cad_part_with_one_triangle_flipped_is_inconsistent() {
    for name in cad_files() {
        let bytes = std::fs::read(cad_dir().join(&name)).expect("read");
        let mut recs = records(&bytes);
        let k = recs.len() / 3;
        let (b, c) = (corner(&recs[k], 1), corner(&recs[k], 2));
        set_corner(&mut recs[k], 1, c);
        set_corner(&mut recs[k], 2, b);
        let err = parse_part(
            &name,
            &with_records(&bytes, &recs),
            MeshFormat::Stl,
            &LoadOptions::default(),
        )
        .expect_err(&name);
        assert_eq!(err.kind(), MeshErrorKind::InconsistentOrientation, "{err}");
        assert!(err.message().contains("in the same direction"), "{err}");
        assert!(err.message().contains(&format!("face {}", k + 1)), "{err}");
    }
}

#[test]
fn a_cad_part_with_an_extra_triangle_on_an_edge_is_non_manifold() {
    for name in cad_files() {
        let bytes = std::fs::read(cad_dir().join(&name)).expect("read");
        let mut recs = records(&bytes);
        // A fin on the first edge of the first triangle, its apex 5 mm off the surface.
        let f = |c: [u8; 12]| -> [f32; 3] {
            [0, 1, 2].map(|i| f32::from_le_bytes(c[4 * i..4 * i + 4].try_into().expect("4")))
        };
        let (a, b, c) = (
            f(corner(&recs[0], 0)),
            f(corner(&recs[0], 1)),
            f(corner(&recs[0], 2)),
        );
        let u: [f32; 3] = [0, 1, 2].map(|i| b[i] - a[i]);
        let v: [f32; 3] = [0, 1, 2].map(|i| c[i] - a[i]);
        let n = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        let apex: [f32; 3] = [0, 1, 2].map(|i| (a[i] + b[i]) / 2.0 + 5.0 * n[i] / len);
        let mut fin = recs[0];
        set_corner(&mut fin, 0, corner(&recs[0], 1));
        set_corner(&mut fin, 1, corner(&recs[0], 0));
        let mut apex_bytes = [0u8; 12];
        for i in 0..3 {
            apex_bytes[4 * i..4 * i + 4].copy_from_slice(&apex[i].to_le_bytes());
        }
        set_corner(&mut fin, 2, apex_bytes);
        recs.push(fin);
        let err = parse_part(
            &name,
            &with_records(&bytes, &recs),
            MeshFormat::Stl,
            &LoadOptions::default(),
        )
        .expect_err(&name);
        assert_eq!(err.kind(), MeshErrorKind::NonManifold, "{err}");
        assert!(err.message().contains("shared by 3 triangles"), "{err}");
        assert!(
            err.message().contains(&format!("face {}", recs.len())),
            "{err}"
        );
    }
}

#[test]
fn every_cad_part_as_a_jittered_soup_welds_back_to_the_same_faces() {
    // What a CAD kernel writing f64 leaves: copies of one vertex a few ulps apart
    // (-1.4e-15 against 0). Strict loading finds the surface open; welding closes it.
    for name in cad_files() {
        let part = load_part(&cad_dir().join(&name), &LoadOptions::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let mut noise = Noise(17);
        let mut vertices = Vec::new();
        for t in corners(&part) {
            for p in t {
                vertices.push(p.map(|c| c * (1.0 + 1e-12 * noise.next()) + 1e-15 * noise.next()));
            }
        }
        let triangles: Vec<[usize; 3]> = (0..part.triangles.len())
            .map(|i| [3 * i, 3 * i + 1, 3 * i + 2])
            .collect();
        let welded = part_from_triangles(
            &name,
            vertices.clone(),
            triangles.clone(),
            &LoadOptions::default(),
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(welded.faces.len(), part.faces.len(), "{name}");
        assert_eq!(
            welded.report.planar_faces, part.report.planar_faces,
            "{name}"
        );
        assert_eq!(welded.vertices.len(), part.vertices.len(), "{name}");
        assert!(welded.report.repairs.vertices_welded > 0, "{name}");
        let err = part_from_triangles(&name, vertices, triangles, &strict()).expect_err(&name);
        assert_eq!(err.kind(), MeshErrorKind::OpenSurface, "{name}: {err}");
    }
}
