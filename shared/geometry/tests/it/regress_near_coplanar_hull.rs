//! Regressions found by the random-polyhedra property test.
//!
//! 1. Two adjacent hull triangles within the coplanarity tolerance of one plane but with
//!    normals 2e-5 rad apart: planar faces used an angle threshold and kept them apart,
//!    while the hull facet took every vertex near its plane and became a quad, so the
//!    facet was classified edge-and-vertex although the part is convex.
//! 2. A point 2.8e-5 mm outside a hull triangle (under the tolerance) was left out of the
//!    hull; the thin triangle added for the next point then folded inward by 3e-4 mm, and
//!    a vertex lay outside a hull facet.

use crate::common::check_invariants;
use nalgebra::Point3;
use pingrip_geometry::SupportKind;
use pingrip_geometry::mesh::{LoadOptions, convex_hull, part_from_triangles};

fn load_hull_of(pts: Vec<Point3<f64>>) -> pingrip_geometry::Part {
    let hull = convex_hull(&pts, 1e-12 * 50.0);
    part_from_triangles("regression", pts, hull, &LoadOptions::default()).unwrap()
}

#[test]
fn near_coplanar_neighbours_merge_in_faces_and_hull_alike() {
    let part = load_hull_of(vec![
        Point3::new(-7.894742158038111, -14.727544717155848, 1.7747580219655326),
        Point3::new(7.784111286337252, 0.7293450474402425, 9.125497275586238),
        Point3::new(10.42576876199342, -0.9117023524299995, 6.399652228561094),
        Point3::new(12.363405417543774, -7.204079802634361, -0.35149245555668057),
        Point3::new(0.0, 12.536955506778822, 0.0),
    ]);
    check_invariants(&part);
    assert_eq!(part.faces.len(), 5);
    assert_eq!(part.hull.len(), 5);
    assert!(part.hull.iter().all(|h| h.kind == SupportKind::Face));
}

#[test]
fn point_just_outside_a_hull_triangle_keeps_the_hull_convex() {
    let pts = vec![
        Point3::new(-3.2805481246720523, -5.002446467596818, -9.616909362009995),
        Point3::new(-17.084727278886334, 5.804026092452051, -8.332153358311361),
        Point3::new(16.35594442373614, 9.840736166051288, -8.938305672855147),
        Point3::new(8.764004476501865, 2.2441829399025313, -9.354792635854086),
        Point3::new(0.0, 0.0, 0.0),
    ];
    for t in convex_hull(&pts, 1e-12 * 50.0) {
        let [a, b, c] = t.map(|v| pts[v]);
        let n = (b - a).cross(&(c - a)).normalize();
        assert!(pts.iter().all(|p| n.dot(&(p - a)) <= 1e-9));
    }
    let part = load_hull_of(pts);
    check_invariants(&part);
    assert!(part.hull.iter().all(|h| h.kind == SupportKind::Face));
}
