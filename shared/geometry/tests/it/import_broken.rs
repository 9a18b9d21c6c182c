//! A mesh broken beyond the tolerances stays refused by default, with the file, the line
//! and what is wrong: a hole (a triangle missing, or a slit wider than the weld length),
//! a flipped face, a non-manifold edge or vertex. The meshes are OBJ soups of a bundled
//! part with 1e-12 relative noise, so that welding is needed before anything else.

use crate::common::{Noise, corners, data_dir, diagonal};
use nalgebra::Point3;
use pingrip_geometry::mesh::{
    LoadOptions, MeshError, MeshErrorKind, MeshFormat, load_part, parse_part,
};
use pingrip_test_fixtures::bundled;

/// OBJ text of `triangles`, each with three `v` lines of its own (noise added), then the
/// `f` lines: face `i` (1-based) is on line `3 n + i` for `n` triangles.
fn obj_soup(triangles: &[[Point3<f64>; 3]], seed: u64) -> String {
    let mut noise = Noise(seed);
    let mut s = String::new();
    for t in triangles {
        for p in t {
            let q = p.map(|c| c * (1.0 + 1e-12 * noise.next()));
            s += &format!("v {} {} {}\n", q.x, q.y, q.z);
        }
    }
    for i in 0..triangles.len() {
        s += &format!("f {} {} {}\n", 3 * i + 1, 3 * i + 2, 3 * i + 3);
    }
    s
}

fn refused(name: &str, triangles: &[[Point3<f64>; 3]]) -> MeshError {
    let text = obj_soup(triangles, 5);
    match parse_part(
        name,
        text.as_bytes(),
        MeshFormat::Obj,
        &LoadOptions::default(),
    ) {
        Ok(_) => panic!("{name} should be refused"),
        Err(e) => e,
    }
}

/// The chamfered block as a soup of triangles.
fn block() -> Vec<[Point3<f64>; 3]> {
    corners(&bundled("chamfered_block.obj"))
}

#[test]
fn the_soup_itself_loads() {
    let tris = block();
    let text = obj_soup(&tris, 5);
    let part = parse_part(
        "soup.obj",
        text.as_bytes(),
        MeshFormat::Obj,
        &LoadOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(part.report.repairs.vertices_welded > 0);
}

#[test]
fn a_missing_triangle_is_an_open_surface() {
    let mut tris = block();
    tris.remove(4);
    let n = tris.len();
    let err = refused("hole.obj", &tris);
    assert_eq!(err.kind(), MeshErrorKind::OpenSurface, "{err}");
    assert!(err.to_string().starts_with("hole.obj:"), "{err}");
    let line = err.line().expect("a line");
    assert!(line > 3 * n && line <= 4 * n, "{err}: an f line");
    assert!(err.message().contains("the surface is not closed"), "{err}");
}

#[test]
fn a_slit_wider_than_the_weld_length_is_an_open_surface() {
    // Both copies of one corner on one side of an edge moved 10 weld lengths apart.
    let part = bundled("chamfered_block.obj");
    let weld = 1e-6 * diagonal(&part);
    let mut tris = corners(&part);
    let moved = tris[0][0];
    for t in &mut tris[..1] {
        for p in t.iter_mut().filter(|p| **p == moved) {
            p.z += 10.0 * weld;
            p.x += 10.0 * weld;
        }
    }
    let err = refused("slit.obj", &tris);
    assert_eq!(err.kind(), MeshErrorKind::OpenSurface, "{err}");
    assert!(err.to_string().starts_with("slit.obj:"), "{err}");
}

#[test]
fn a_flipped_face_is_inconsistent_orientation() {
    let mut tris = block();
    tris[6].swap(1, 2);
    let err = refused("flipped.obj", &tris);
    assert_eq!(err.kind(), MeshErrorKind::InconsistentOrientation, "{err}");
    assert!(err.message().contains("face 7"), "{err}");
    assert!(
        err.message()
            .contains("in the same direction (inconsistent orientation)"),
        "{err}"
    );
    assert!(err.line().is_some(), "{err}");
}

#[test]
fn a_third_triangle_on_an_edge_is_non_manifold() {
    let mut tris = block();
    let [a, b, c] = tris[2];
    // A fin on the edge a b, standing off the surface.
    let n = (b - a).cross(&(c - a)).normalize();
    tris.push([b, a, nalgebra::center(&a, &b) + n * 5.0]);
    let err = refused("fin.obj", &tris);
    assert_eq!(err.kind(), MeshErrorKind::NonManifold, "{err}");
    assert!(err.message().contains("shared by 3 triangles"), "{err}");
    assert!(
        err.message().contains(&format!("face {}", tris.len())),
        "{err}"
    );
}

#[test]
fn two_tetrahedra_sharing_only_a_vertex_are_non_manifold() {
    let err = load_part(
        &data_dir().join("non_manifold_vertex.obj"),
        &LoadOptions::default(),
    )
    .expect_err("pinched");
    assert_eq!(err.kind(), MeshErrorKind::NonManifold, "{err}");
    assert!(err.message().contains("more than one fan"), "{err}");
}

#[test]
fn a_face_naming_a_vertex_twice_is_still_refused() {
    // A file's own repeated index is malformed, not a tolerance artefact.
    let err = load_part(
        &data_dir().join("degenerate_repeated_vertex.obj"),
        &LoadOptions::default(),
    )
    .expect_err("repeated");
    assert_eq!(err.kind(), MeshErrorKind::DegenerateFace, "{err}");
    assert!(
        err.message().contains("face 3 has a repeated vertex"),
        "{err}"
    );
}
