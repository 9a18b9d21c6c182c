//! Every bundled part in deploy/parts loads with the expected faces and hull facets.

use crate::common::{check_invariants, kind_counts};
use pingrip_test_fixtures::bundled;

#[test]
fn tetrahedron_has_four_faces_all_on_the_hull() {
    let part = bundled("tetrahedron.obj");
    assert_eq!(part.faces.len(), 4);
    assert_eq!(part.hull.len(), 4);
    assert_eq!(kind_counts(&part), (4, 0, 0));
    check_invariants(&part);
}

#[test]
fn poly10_has_ten_faces_all_on_the_hull() {
    let part = bundled("poly10.obj");
    assert_eq!(part.faces.len(), 10);
    assert_eq!(part.report.planar_faces, 10);
    assert_eq!(kind_counts(&part), (10, 0, 0));
    check_invariants(&part);
}

#[test]
fn chamfered_block_merges_its_quads_and_top() {
    let part = bundled("chamfered_block.obj");
    assert_eq!(part.report.triangles_in, 20);
    // Bottom, four sides and top are quads; the eight chamfer triangles stay apart.
    assert_eq!(part.report.planar_faces, 14);
    assert_eq!(part.faces.len(), 14);
    let quads = part.faces.iter().filter(|f| f.vertices.len() == 4).count();
    assert_eq!(quads, 6);
    // Three chamfers fold inward along their diagonal: the hull bridges them with the
    // other diagonal, making two edge-and-vertex facets each.
    assert_eq!(part.hull.len(), 14);
    assert_eq!(kind_counts(&part), (8, 6, 0));
    check_invariants(&part);
}

#[test]
fn dented_octahedron_is_not_convex_and_its_dent_is_off_the_hull() {
    let part = bundled("dented_octahedron.obj");
    assert_eq!(part.faces.len(), 8);
    // The four lower faces and the rim bridged by two edge-and-vertex facets.
    assert_eq!(part.hull.len(), 6);
    assert_eq!(kind_counts(&part), (4, 2, 0));
    let dent = part
        .vertices
        .iter()
        .position(|p| (p.z + 4.5).abs() < 1e-9)
        .expect("the dented vertex");
    assert!(part.hull.iter().all(|h| !h.vertices.contains(&dent)));
    check_invariants(&part);
}

#[test]
fn ellipsoid136_has_136_faces_all_on_the_hull() {
    let part = bundled("ellipsoid136.obj");
    assert_eq!(part.faces.len(), 136);
    assert_eq!(part.hull.len(), 136);
    assert_eq!(kind_counts(&part), (136, 0, 0));
    check_invariants(&part);
}

#[test]
fn output_order_is_deterministic() {
    let a = bundled("ellipsoid136.obj");
    let b = bundled("ellipsoid136.obj");
    assert_eq!(a.faces, b.faces);
    assert_eq!(a.hull, b.hull);
    let keys: Vec<usize> = a.hull.iter().map(|h| h.vertices[0]).collect();
    assert!(
        keys.windows(2).all(|w| w[0] <= w[1]),
        "hull facets sorted by smallest vertex"
    );
}
