//! The same part read from OBJ, OFF, ASCII STL and binary STL gives the same faces and
//! hull facets; OBJ reference syntax variants and OFF header variants are accepted.

use crate::common::{check_invariants, face_signature, hull_signature, to_ascii_stl, to_off};
use pingrip_geometry::Part;
use pingrip_geometry::mesh::{LoadOptions, MeshFormat, parse_part};
use pingrip_test_fixtures::bundled;

const BUNDLED: [&str; 5] = [
    "tetrahedron.obj",
    "poly10.obj",
    "chamfered_block.obj",
    "dented_octahedron.obj",
    "ellipsoid136.obj",
];

fn parse(name: &str, bytes: &[u8], format: MeshFormat) -> Part {
    parse_part(name, bytes, format, &LoadOptions::default())
        .unwrap_or_else(|e| panic!("{name} should load: {e}"))
}

fn assert_same(a: &Part, b: &Part) {
    assert_eq!(
        face_signature(a),
        face_signature(b),
        "{} vs {}",
        a.name,
        b.name
    );
    assert_eq!(
        hull_signature(a),
        hull_signature(b),
        "{} vs {}",
        a.name,
        b.name
    );
    assert_eq!(a.report.planar_faces, b.report.planar_faces);
}

#[test]
fn chamfered_block_obj_and_binary_stl_agree() {
    let obj = bundled("chamfered_block.obj");
    let stl = bundled("chamfered_block.stl");
    assert_same(&obj, &stl);
    assert_eq!(stl.vertices.len(), 12, "STL corners merged by position");
    check_invariants(&stl);
}

#[test]
fn off_written_from_each_part_loads_the_same() {
    for name in BUNDLED {
        let part = bundled(name);
        let off = parse(
            &name.replace(".obj", ".off"),
            to_off(&part).as_bytes(),
            MeshFormat::Off,
        );
        assert_same(&part, &off);
    }
}

#[test]
fn ascii_stl_written_from_each_part_loads_the_same() {
    for name in BUNDLED {
        let part = bundled(name);
        let stl = parse(
            &name.replace(".obj", ".stl"),
            to_ascii_stl(&part).as_bytes(),
            MeshFormat::Stl,
        );
        assert_same(&part, &stl);
    }
}

#[test]
fn binary_stl_whose_header_starts_with_solid_is_read_as_binary() {
    let part = bundled("tetrahedron.obj");
    let mut bytes = b"solid but binary".to_vec();
    bytes.resize(80, b' ');
    bytes.extend((part.triangles.len() as u32).to_le_bytes());
    for t in &part.triangles {
        bytes.extend([0u8; 12]);
        for v in t {
            for c in part.vertices[*v].iter() {
                bytes.extend((*c as f32).to_le_bytes());
            }
        }
        bytes.extend([0u8; 2]);
    }
    let stl = parse("tetra.stl", &bytes, MeshFormat::Stl);
    assert_same(&part, &stl);
}

#[test]
fn obj_reference_forms_polygons_and_ignored_statements() {
    // A cube of quads, with every reference form, negative indices, and the statements a
    // modeller writes.
    let cube = "# cube\nmtllib cube.mtl\no cube\ng sides\ns off\nusemtl steel\n\
        v 0 0 0\nv 10 0 0\nv 10 10 0\nv 0 10 0\n\
        v 0 0 10\nv 10 0 10\nv 10 10 10\nv 0 10 10\n\
        vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n\
        f 1/1 4/2 3/3 2/1\n\
        f 5/1/1 6/2/1 7/3/1 8/1/1\n\
        f 1//1 2//1 6//1 5//1\n\
        f -7 -6 -2 -3\n\
        f 3 4 8 7 # back\n\
        f 4 1 5 8\n";
    let part = parse("cube.obj", cube.as_bytes(), MeshFormat::Obj);
    assert_eq!(part.report.triangles_in, 12);
    assert_eq!(part.faces.len(), 6);
    assert!(part.faces.iter().all(|f| f.vertices.len() == 4));
    assert_eq!(part.hull.len(), 6);
    check_invariants(&part);
}

#[test]
fn off_with_counts_on_the_header_line_and_comments() {
    let off = "OFF 4 4 0 # tetrahedron\n# vertices\n0 0 0\n10 0 0\n0 10 0\n0 0 10\n\
        3 0 2 1\n3 0 1 3\n3 1 2 3 255 0 0\n3 0 3 2\n";
    let part = parse("t.off", off.as_bytes(), MeshFormat::Off);
    assert_eq!(part.faces.len(), 4);
    assert_eq!(part.hull.len(), 4);
}
