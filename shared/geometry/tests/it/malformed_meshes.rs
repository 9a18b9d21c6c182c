//! One test per failure mode of mesh input: each asserts the error kind and that the
//! message names the file and, where there is one, the line. The OBJ files are in
//! tests/data (each says in its first line what is wrong); the others are built here.

use crate::common::data_dir;
use pingrip_geometry::mesh::{
    LoadOptions, MeshError, MeshErrorKind, MeshFormat, load_part, parse_part,
};

/// Loads tests/data/`name`, which must fail.
fn load_bad(name: &str) -> MeshError {
    load_bad_with(name, &LoadOptions::default())
}

/// Loads tests/data/`name` with strict options (no repair), which must fail.
fn load_bad_strict(name: &str) -> MeshError {
    load_bad_with(
        name,
        &LoadOptions {
            strict: true,
            ..LoadOptions::default()
        },
    )
}

fn load_bad_with(name: &str, opts: &LoadOptions) -> MeshError {
    match load_part(&data_dir().join(name), opts) {
        Ok(_) => panic!("{name} should not load"),
        Err(e) => e,
    }
}

/// Parses `text`, which must fail.
fn parse_bad(name: &str, text: &str, format: MeshFormat) -> MeshError {
    match parse_part(name, text.as_bytes(), format, &LoadOptions::default()) {
        Ok(_) => panic!("{name} should not load"),
        Err(e) => e,
    }
}

/// Asserts kind, location prefix and a phrase of the message.
fn assert_error(err: &MeshError, kind: MeshErrorKind, prefix: &str, phrase: &str) {
    let text = err.to_string();
    assert_eq!(err.kind(), kind, "{text}");
    assert!(
        text.starts_with(prefix),
        "{text:?} should start with {prefix:?}"
    );
    assert!(text.contains(phrase), "{text:?} should contain {phrase:?}");
}

#[test]
fn bad_number_names_the_line() {
    let err = load_bad("parse_bad_number.obj");
    assert_error(
        &err,
        MeshErrorKind::Parse,
        "parse_bad_number.obj:3: ",
        "bad number \"zero\"",
    );
    assert_eq!(err.line(), Some(3));
}

#[test]
fn wrong_field_count_names_the_line() {
    let err = load_bad("parse_field_count.obj");
    assert_error(
        &err,
        MeshErrorKind::Parse,
        "parse_field_count.obj:3: ",
        "2 fields",
    );
}

#[test]
fn index_out_of_range_names_the_line() {
    let err = load_bad("parse_index_out_of_range.obj");
    assert_error(
        &err,
        MeshErrorKind::Parse,
        "parse_index_out_of_range.obj:8: ",
        "face 3: vertex index 7 out of range",
    );
}

#[test]
fn unknown_obj_statement_is_a_parse_error() {
    let err = parse_bad("x.obj", "v 0 0 0\nvertex 1 2 3\n", MeshFormat::Obj);
    assert_error(
        &err,
        MeshErrorKind::Parse,
        "x.obj:2: ",
        "unknown statement \"vertex\"",
    );
}

#[test]
fn nan_coordinate_names_the_line() {
    let err = load_bad("nan_coordinate.obj");
    assert_error(
        &err,
        MeshErrorKind::NonFinite,
        "nan_coordinate.obj:3: ",
        "vertex 2",
    );
}

#[test]
fn infinite_coordinate_in_ascii_stl_names_the_line() {
    let stl = "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1e400 0 0\n\
               vertex 0 1 0\nendloop\nendfacet\nendsolid s\n";
    let err = parse_bad("inf.stl", stl, MeshFormat::Stl);
    assert_error(&err, MeshErrorKind::NonFinite, "inf.stl:5: ", "inf");
}

#[test]
fn repeated_vertex_names_the_face_and_line() {
    let err = load_bad("degenerate_repeated_vertex.obj");
    assert_error(
        &err,
        MeshErrorKind::DegenerateFace,
        "degenerate_repeated_vertex.obj:8: ",
        "face 3 has a repeated vertex",
    );
}

#[test]
fn zero_area_names_the_face_and_line() {
    // Strict only: by default this zero-area flap on a closed tetrahedron is dropped
    // (see tests/import_slivers.rs).
    let err = load_bad_strict("degenerate_zero_area.obj");
    assert_error(
        &err,
        MeshErrorKind::DegenerateFace,
        "degenerate_zero_area.obj:7: ",
        "face 1 has zero area",
    );
}

#[test]
fn open_surface_names_the_edge() {
    let err = load_bad("open_surface.obj");
    assert_error(
        &err,
        MeshErrorKind::OpenSurface,
        "open_surface.obj:6: ",
        "edge between vertex 1 (0, 0, 0) and vertex 3 (0, 10, 0) is used only by face 1",
    );
}

#[test]
fn edge_of_four_triangles_is_non_manifold() {
    let err = load_bad("non_manifold_edge.obj");
    assert_error(
        &err,
        MeshErrorKind::NonManifold,
        "non_manifold_edge.obj:8: ",
        "shared by 4 triangles",
    );
    assert!(
        err.message()
            .contains("vertex 2 (10, 0, 0) and vertex 1 (0, 0, 0)")
    );
}

#[test]
fn vertex_of_two_fans_is_non_manifold() {
    let err = load_bad("non_manifold_vertex.obj");
    assert_error(
        &err,
        MeshErrorKind::NonManifold,
        "non_manifold_vertex.obj:2: ",
        "vertex 1 (0, 0, 0) joins triangles that form more than one fan",
    );
}

#[test]
fn reversed_face_is_inconsistent_orientation() {
    let err = load_bad("inconsistent_orientation.obj");
    assert_error(
        &err,
        MeshErrorKind::InconsistentOrientation,
        "inconsistent_orientation.obj:6: ",
        "face 1 and face 3 (line 8) traverse the edge",
    );
}

#[test]
fn no_face_is_an_empty_mesh() {
    let err = load_bad("empty.obj");
    assert_error(&err, MeshErrorKind::Empty, "empty.obj: ", "no faces");
    assert_eq!(err.line(), None);
}

#[test]
fn piercing_tetrahedra_are_self_touching() {
    let err = load_bad_strict("self_intersecting.obj");
    assert_error(
        &err,
        MeshErrorKind::SelfTouching,
        "self_intersecting.obj:12: ",
        "face 3 and face 5 (line 14) intersect or touch",
    );
    // Without strict only crossing is refused; these do cross.
    let err = load_bad("self_intersecting.obj");
    assert_error(
        &err,
        MeshErrorKind::SelfTouching,
        "self_intersecting.obj:12: ",
        "face 3 and face 5 (line 14) cross",
    );
}

#[test]
fn tetrahedra_touching_at_a_point_are_self_touching() {
    // Only strict refuses touching; by default a corner resting on a face is two shells
    // in contact (see tests/import_touch.rs).
    let err = load_bad_strict("self_touching_at_a_point.obj");
    assert_error(
        &err,
        MeshErrorKind::SelfTouching,
        "self_touching_at_a_point.obj:12: ",
        "face 3 and face 5 (line 14)",
    );
}

#[test]
fn off_errors_name_the_line() {
    let header = parse_bad("h.off", "# a comment\nOF\n", MeshFormat::Off);
    assert_error(
        &header,
        MeshErrorKind::Parse,
        "h.off:2: ",
        "expected the header OFF",
    );
    let index = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n";
    let err = parse_bad("i.off", index, MeshFormat::Off);
    assert_error(
        &err,
        MeshErrorKind::Parse,
        "i.off:6: ",
        "vertex index 3 out of range",
    );
    let short = parse_bad("s.off", "OFF\n3 1 0\n0 0 0\n", MeshFormat::Off);
    assert_error(&short, MeshErrorKind::Parse, "s.off:3: ", "file ends");
}

#[test]
fn ascii_stl_errors_name_the_line() {
    let stl = "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n";
    let err = parse_bad("v.stl", stl, MeshFormat::Stl);
    assert_error(
        &err,
        MeshErrorKind::Parse,
        "v.stl:4: ",
        "vertex has 2 coordinates",
    );
    let unclosed = "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n";
    let err = parse_bad("u.stl", unclosed, MeshFormat::Stl);
    assert_error(
        &err,
        MeshErrorKind::Parse,
        "u.stl:",
        "file ends inside a facet",
    );
}

#[test]
fn stl_neither_ascii_nor_binary_is_a_parse_error() {
    let err = parse_part(
        "t.stl",
        &[0u8; 100],
        MeshFormat::Stl,
        &LoadOptions::default(),
    )
    .unwrap_err();
    assert_error(&err, MeshErrorKind::Parse, "t.stl: ", "not a binary STL");
}

#[test]
fn missing_file_is_an_io_error() {
    let err = load_bad("no_such_file.obj");
    assert_error(&err, MeshErrorKind::Io, "no_such_file.obj: ", "cannot read");
    assert!(std::error::Error::source(&err).is_some());
}

#[test]
fn unknown_extension_is_unsupported() {
    // (.ply is read since the PLY parser came in; .3mf is not.)
    let err = load_bad("part.3mf");
    assert_eq!(err.kind(), MeshErrorKind::UnsupportedFormat);
    assert!(err.to_string().contains("part.3mf"), "{err}");
}

#[test]
fn in_memory_triangle_out_of_range_names_the_face() {
    use nalgebra::Point3;
    let v = vec![Point3::origin(); 3];
    let err = pingrip_geometry::mesh::part_from_triangles(
        "mem",
        v,
        vec![[0, 1, 5]],
        &LoadOptions::default(),
    )
    .unwrap_err();
    assert_error(
        &err,
        MeshErrorKind::Parse,
        "mem: ",
        "face 1: vertex index 5",
    );
}
