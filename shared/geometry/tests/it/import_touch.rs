//! Touching is not crossing: two closed shells that touch at a point, along an edge or
//! over a face region (sharing no vertex) load by default and are refused under strict;
//! shells that cross are refused with "cross".

use crate::common::data_dir;
use pingrip_geometry::mesh::{LoadOptions, MeshErrorKind, MeshFormat, load_part, parse_part};
use pingrip_test_fixtures::strict;

/// OBJ statements of the box `lo`–`hi`, its vertices numbered from `first` (1-based),
/// quads counter-clockwise seen from outside.
fn obj_box(lo: [f64; 3], hi: [f64; 3], first: usize) -> String {
    let mut s = String::new();
    for k in 0..8 {
        let x = if k & 1 == 0 { lo[0] } else { hi[0] };
        let y = if k & 2 == 0 { lo[1] } else { hi[1] };
        let z = if k & 4 == 0 { lo[2] } else { hi[2] };
        s += &format!("v {x} {y} {z}\n");
    }
    // Corner k has bit 0 for x, bit 1 for y, bit 2 for z.
    for quad in [
        [0, 2, 3, 1], // z = lo
        [4, 5, 7, 6], // z = hi
        [0, 1, 5, 4], // y = lo
        [2, 6, 7, 3], // y = hi
        [0, 4, 6, 2], // x = lo
        [1, 3, 7, 5], // x = hi
    ] {
        let ids: Vec<String> = quad.iter().map(|k| (k + first).to_string()).collect();
        s += &format!("f {}\n", ids.join(" "));
    }
    s
}

/// The 10 mm cube at the origin and a second box.
fn two_boxes(lo: [f64; 3], hi: [f64; 3]) -> String {
    obj_box([0.0; 3], [10.0; 3], 1) + &obj_box(lo, hi, 9)
}

#[test]
fn boxes_touching_at_a_face_region_or_an_edge_load() {
    let cases = [
        ("face.obj", [10.0, 2.0, 2.0], [20.0, 8.0, 8.0]),
        ("edge.obj", [10.0, 10.0, 2.0], [20.0, 20.0, 8.0]),
        // Along the cube's top edge x = 10, z = 10 from y = 5 on: edge on edge, then
        // the box's bottom face against nothing.
        ("edges.obj", [10.0, 5.0, 10.0], [20.0, 15.0, 20.0]),
    ];
    // (Two axis-aligned boxes touching only at a corner would share its position, and
    // so a vertex: a non-manifold vertex. Point contact is tested below with an
    // octahedron's tip and with tests/data/self_touching_at_a_point.obj.)
    for (name, lo, hi) in cases {
        let text = two_boxes(lo, hi);
        let part = parse_part(
            name,
            text.as_bytes(),
            MeshFormat::Obj,
            &LoadOptions::default(),
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(part.faces.len(), 12, "{name}");
        assert!(
            part.report
                .notes
                .contains(&format!("{name}: the mesh has 2 separate shells")),
            "{name}: {:?}",
            part.report.notes
        );
        let err = parse_part(name, text.as_bytes(), MeshFormat::Obj, &strict()).expect_err(name);
        assert_eq!(err.kind(), MeshErrorKind::SelfTouching, "{name}: {err}");
        assert!(
            err.message().contains("intersect or touch (distance 0 mm)"),
            "{err}"
        );
    }
}

#[test]
fn an_octahedron_resting_its_tip_on_a_face_loads() {
    let mut text = obj_box([0.0; 3], [10.0; 3], 1);
    for p in [
        [10.0, 5.0, 5.0],
        [20.0, 5.0, 5.0],
        [15.0, 0.0, 5.0],
        [15.0, 10.0, 5.0],
        [15.0, 5.0, 0.0],
        [15.0, 5.0, 10.0],
    ] {
        text += &format!("v {} {} {}\n", p[0], p[1], p[2]);
    }
    // Tip 9 at -x, 10 at +x, 11/12 at -y/+y, 13/14 at -z/+z.
    for f in [
        [9, 11, 14],
        [9, 14, 12],
        [9, 12, 13],
        [9, 13, 11],
        [10, 14, 11],
        [10, 12, 14],
        [10, 13, 12],
        [10, 11, 13],
    ] {
        text += &format!("f {} {} {}\n", f[0], f[1], f[2]);
    }
    let part = parse_part(
        "tip.obj",
        text.as_bytes(),
        MeshFormat::Obj,
        &LoadOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(part.faces.len(), 14);
    assert!(parse_part("tip.obj", text.as_bytes(), MeshFormat::Obj, &strict()).is_err());
}

#[test]
fn the_point_touching_fixture_loads_by_default() {
    // Refused under strict (tests/malformed_meshes.rs): a corner of the second
    // tetrahedron rests on the slanted face of the first. Resting is a contact, not a
    // defect of either surface, so by default it loads as two shells.
    let part = load_part(
        &data_dir().join("self_touching_at_a_point.obj"),
        &LoadOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(part.faces.len(), 8);
}

#[test]
fn crossing_boxes_are_refused_with_cross() {
    let text = two_boxes([5.0, 2.0, 2.0], [15.0, 8.0, 8.0]);
    let err = parse_part(
        "cross.obj",
        text.as_bytes(),
        MeshFormat::Obj,
        &LoadOptions::default(),
    )
    .expect_err("crossing");
    assert_eq!(err.kind(), MeshErrorKind::SelfTouching, "{err}");
    assert!(err.to_string().starts_with("cross.obj:"), "{err}");
    assert!(err.message().contains(" cross "), "{err}");
    assert!(
        err.message().contains("though they share no vertex"),
        "{err}"
    );
}
