//! A consistently oriented mesh whose faces all point inward is flipped on load, and the
//! report says so.

use crate::common::face_signature;
use pingrip_geometry::mesh::{LoadOptions, MeshFormat, parse_part};

const VERTICES: &str = "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\n";

#[test]
fn inward_tetrahedron_is_flipped_and_noted() {
    let outward = format!("{VERTICES}f 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n");
    let inward = format!("{VERTICES}f 1 2 3\nf 1 4 2\nf 2 4 3\nf 1 3 4\n");
    let opts = LoadOptions::default();
    let good = parse_part("good.obj", outward.as_bytes(), MeshFormat::Obj, &opts).unwrap();
    let fixed = parse_part("inside_out.obj", inward.as_bytes(), MeshFormat::Obj, &opts).unwrap();

    assert!(!good.report.inverted_fixed);
    assert!(good.report.notes.is_empty());
    assert!(fixed.report.inverted_fixed);
    assert!(
        fixed
            .report
            .notes
            .contains(&"inside_out.obj: every face pointed inward; orientation flipped".to_owned()),
        "{:?}",
        fixed.report.notes
    );
    assert_eq!(face_signature(&good), face_signature(&fixed));
    // The slanted face's outward normal points away from the origin.
    let slanted = fixed.faces.iter().find(|f| f.normal.x > 0.5).unwrap();
    assert!((slanted.normal.y - slanted.normal.x).abs() < 1e-12);
    assert_eq!(fixed.hull, good.hull);
}
