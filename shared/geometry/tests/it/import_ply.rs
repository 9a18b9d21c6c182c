//! PLY input: the bundled parts written as ASCII, binary little-endian and binary
//! big-endian PLY (coordinates and indices of several types, extra properties and
//! elements) load to the same faces as the OBJ; errors name the file and the line
//! (ASCII) or the element (binary).

use crate::common::{face_signature, hull_signature};
use pingrip_geometry::Part;
use pingrip_geometry::mesh::{LoadOptions, MeshErrorKind, MeshFormat, load_part, parse_part};
use pingrip_test_fixtures::{BUNDLED, bundled};

/// How the test writes a PLY file.
#[derive(Debug, Clone, Copy)]
struct Style {
    /// `ascii`, `binary_little_endian` or `binary_big_endian`.
    format: &'static str,
    /// Type of x, y, z: `float`, `double` or `int` (coordinates rounded).
    coord: &'static str,
    /// Type of the count and of the indices of the face list.
    count: &'static str,
    index: &'static str,
    /// `vertex_indices` or `vertex_index`.
    list: &'static str,
}

/// A number of PLY type `ty` in the style's encoding.
fn number(out: &mut Vec<u8>, style: &Style, ty: &str, x: f64) {
    let big = style.format == "binary_big_endian";
    macro_rules! put {
        ($v:expr) => {{
            let v = $v;
            out.extend(if big {
                v.to_be_bytes().to_vec()
            } else {
                v.to_le_bytes().to_vec()
            })
        }};
    }
    if style.format == "ascii" {
        out.extend(format!("{x} ").as_bytes());
        return;
    }
    match ty {
        "float" => put!(x as f32),
        "double" => put!(x),
        "char" => put!(x as i8),
        "uchar" => put!(x as u8),
        "short" => put!(x as i16),
        "ushort" => put!(x as u16),
        "int" => put!(x as i32),
        "uint" => put!(x as u32),
        _ => panic!("type {ty}"),
    }
}

/// The part's convex faces as PLY, with a normal and a colour per vertex, a comment and
/// an element the reader ignores.
fn to_ply(part: &Part, style: &Style) -> Vec<u8> {
    let mut out = format!(
        "ply\nformat {} 1.0\ncomment written by the test\nelement vertex {}\n\
         property {c} x\nproperty {c} y\nproperty {c} z\nproperty float nx\n\
         property uchar red\nelement face {}\nproperty list {} {} {}\n\
         element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n",
        style.format,
        part.vertices.len(),
        part.faces.len(),
        style.count,
        style.index,
        style.list,
        c = style.coord,
    )
    .into_bytes();
    let ascii = style.format == "ascii";
    for p in &part.vertices {
        for c in p.iter() {
            let c = if style.coord == "int" { c.round() } else { *c };
            number(&mut out, style, style.coord, c);
        }
        number(&mut out, style, "float", 0.5);
        number(&mut out, style, "uchar", 200.0);
        if ascii {
            out.push(b'\n');
        }
    }
    for f in &part.faces {
        number(&mut out, style, style.count, f.vertices.len() as f64);
        for &v in &f.vertices {
            number(&mut out, style, style.index, v as f64);
        }
        if ascii {
            out.push(b'\n');
        }
    }
    number(&mut out, style, "int", 0.0);
    number(&mut out, style, "int", 1.0);
    if ascii {
        out.push(b'\n');
    }
    out
}

const STYLES: [Style; 4] = [
    Style {
        format: "ascii",
        coord: "double",
        count: "uchar",
        index: "int",
        list: "vertex_indices",
    },
    Style {
        format: "binary_little_endian",
        coord: "float",
        count: "uchar",
        index: "uint",
        list: "vertex_indices",
    },
    Style {
        format: "binary_big_endian",
        coord: "double",
        count: "int",
        index: "int",
        list: "vertex_index",
    },
    Style {
        format: "binary_little_endian",
        coord: "double",
        count: "ushort",
        index: "ushort",
        list: "vertex_index",
    },
];

fn parse(name: &str, bytes: &[u8]) -> Part {
    parse_part(name, bytes, MeshFormat::Ply, &LoadOptions::default())
        .unwrap_or_else(|e| panic!("{name} should load: {e}"))
}

#[test]
fn every_bundled_part_as_ply_loads_the_same_faces_as_the_obj() {
    for name in BUNDLED {
        let obj = bundled(name);
        for style in STYLES {
            let ply = parse(&name.replace(".obj", ".ply"), &to_ply(&obj, &style));
            assert_eq!(
                face_signature(&ply),
                face_signature(&obj),
                "{name} {style:?}"
            );
            assert_eq!(
                hull_signature(&ply),
                hull_signature(&obj),
                "{name} {style:?}"
            );
        }
    }
}

#[test]
fn the_tetrahedron_as_ascii_and_binary_ply_files_loads_like_the_obj() {
    let obj = bundled("tetrahedron.obj");
    let dir = std::env::temp_dir().join(format!("pingrip-ply-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    for (k, style) in STYLES.iter().enumerate() {
        let path = dir.join(format!("tetra{k}.PLY"));
        std::fs::write(&path, to_ply(&obj, style)).expect("write");
        let ply = load_part(&path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(face_signature(&ply), face_signature(&obj), "{style:?}");
        assert_eq!(ply.name, format!("tetra{k}.PLY"));
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn integer_coordinates_are_read() {
    let cube = "ply\nformat ascii 1.0\nelement vertex 8\nproperty int x\nproperty short y\n\
        property uchar z\nelement face 6\nproperty list uchar uint vertex_indices\nend_header\n\
        0 0 0\n10 0 0\n0 10 0\n10 10 0\n0 0 10\n10 0 10\n0 10 10\n10 10 10\n\
        4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";
    let part = parse("cube.ply", cube.as_bytes());
    assert_eq!(part.faces.len(), 6);
    assert_eq!(part.report.triangles_in, 12);
}

/// A tetrahedron in ASCII PLY whose face lines are 10 to 13.
const TETRA: &str = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n\
    property float y\nproperty float z\nelement face 4\n\
    property list uchar int vertex_indices\nend_header\n\
    0 0 0\n10 0 0\n0 10 0\n0 0 10\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";

fn refused(name: &str, bytes: &[u8]) -> pingrip_geometry::mesh::MeshError {
    parse_part(name, bytes, MeshFormat::Ply, &LoadOptions::default()).expect_err(name)
}

#[test]
fn the_ascii_tetrahedron_loads() {
    assert_eq!(parse("t.ply", TETRA.as_bytes()).faces.len(), 4);
}

#[test]
fn an_index_out_of_range_names_the_line_and_face() {
    let err = refused("i.ply", TETRA.replace("3 1 2 3\n", "3 1 2 4\n").as_bytes());
    assert_eq!(err.kind(), MeshErrorKind::Parse, "{err}");
    assert!(
        err.to_string()
            .starts_with("i.ply:16: face 3: vertex index 4 out of range (4 vertices)"),
        "{err}"
    );
}

#[test]
fn a_bad_number_names_the_line() {
    let err = refused("n.ply", TETRA.replace("10 0 0\n", "10 zero 0\n").as_bytes());
    assert_eq!(err.kind(), MeshErrorKind::Parse, "{err}");
    assert_eq!(err.line(), Some(11), "{err}");
    assert!(err.message().starts_with("bad PLY: "), "{err}");
}

#[test]
fn a_face_list_that_is_not_of_integers_is_refused() {
    let err = refused(
        "f.ply",
        TETRA
            .replace(
                "list uchar int vertex_indices",
                "list uchar float vertex_indices",
            )
            .as_bytes(),
    );
    assert_eq!(err.kind(), MeshErrorKind::Parse, "{err}");
    assert!(
        err.to_string()
            .starts_with("f.ply:14: face 1: vertex_indices is not a list of integers"),
        "{err}"
    );
}

#[test]
fn a_missing_coordinate_or_vertex_element_is_refused() {
    let err = refused("z.ply", TETRA.replace("property float z\n", "").as_bytes());
    assert!(
        err.to_string()
            .starts_with("z.ply: the vertex element has no property \"z\""),
        "{err}"
    );
    let err = refused("v.ply", b"ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n");
    assert!(err.message().contains("no \"vertex\" element"), "{err}");
    let err = refused("h.ply", b"plx\n");
    assert_eq!(err.kind(), MeshErrorKind::Parse, "{err}");
    assert_eq!(err.line(), Some(1), "{err}");
}

#[test]
fn binary_errors_name_the_face_or_say_what_is_short() {
    let obj = bundled("tetrahedron.obj");
    let style = STYLES[1];
    let mut bytes = to_ply(&obj, &style);
    // The first face's first index is just after the vertices and the face's count.
    let header = bytes
        .windows(11)
        .position(|w| w == b"end_header\n")
        .expect("header")
        + 11;
    let at = header + obj.vertices.len() * (3 * 4 + 4 + 1) + 1;
    bytes[at..at + 4].copy_from_slice(&99u32.to_le_bytes());
    let err = refused("b.ply", &bytes);
    assert_eq!(err.line(), None, "{err}");
    assert!(
        err.to_string()
            .starts_with("b.ply: face 1: vertex index 99 out of range"),
        "{err}"
    );
    let short = &to_ply(&obj, &style)[..header + 10];
    let err = refused("s.ply", short);
    assert_eq!(err.kind(), MeshErrorKind::Parse, "{err}");
    assert_eq!(err.line(), None, "{err}");
}
