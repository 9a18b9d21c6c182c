//! Units: names parse, and coordinates are converted to mm by the unit factor.

use pingrip_geometry::mesh::{LoadOptions, MeshFormat, Unit, load_part};
use pingrip_test_fixtures::parts_dir;

#[test]
fn unit_names_parse_and_print() {
    for (name, unit, mm) in [
        ("mm", Unit::Mm, 1.0),
        ("cm", Unit::Cm, 10.0),
        ("m", Unit::M, 1000.0),
        ("IN", Unit::In, 25.4),
    ] {
        let parsed: Unit = name.parse().unwrap();
        assert_eq!(parsed, unit);
        assert_eq!(parsed.to_mm(), mm);
        assert_eq!(parsed.to_string(), name.to_ascii_lowercase());
    }
    let err = "ft".parse::<Unit>().unwrap_err();
    assert!(err.to_string().contains("\"ft\""));
}

#[test]
fn defaults_are_mm_and_one_millionth() {
    let opts = LoadOptions::default();
    assert_eq!(opts.unit, Unit::Mm);
    assert_eq!(opts.coplanar_tolerance, 1e-6);
}

#[test]
fn format_comes_from_the_extension_case_insensitively() {
    assert_eq!(
        MeshFormat::from_path("a.OBJ".as_ref()).unwrap(),
        MeshFormat::Obj
    );
    assert_eq!(
        MeshFormat::from_path("a.Off".as_ref()).unwrap(),
        MeshFormat::Off
    );
    assert_eq!(
        MeshFormat::from_path("a.stl".as_ref()).unwrap(),
        MeshFormat::Stl
    );
    assert!(MeshFormat::from_path("a".as_ref()).is_err());
}

#[test]
fn every_unit_scales_the_vertices_and_keeps_the_faces() {
    let path = parts_dir().join("poly10.obj");
    let mm = load_part(&path, &LoadOptions::default()).unwrap();
    for unit in [Unit::Cm, Unit::M, Unit::In] {
        let opts = LoadOptions {
            unit,
            ..LoadOptions::default()
        };
        let scaled = load_part(&path, &opts).unwrap();
        for (p, q) in mm.vertices.iter().zip(&scaled.vertices) {
            assert!((p * unit.to_mm() - q).norm() <= 1e-9 * q.coords.norm());
        }
        assert_eq!(mm.faces.len(), scaled.faces.len());
        for (f, g) in mm.hull.iter().zip(&scaled.hull) {
            assert_eq!(f.vertices, g.vertices);
            assert!((f.normal - g.normal).norm() < 1e-12);
        }
    }
}
