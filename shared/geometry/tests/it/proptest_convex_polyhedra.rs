//! Random convex polyhedra (the convex hull of random points, generic coordinates) load
//! with every hull facet a face, and as many faces as hull facets.

use crate::common::check_invariants;
use nalgebra::Point3;
use pingrip_geometry::SupportKind;
use pingrip_geometry::mesh::{LoadOptions, convex_hull, part_from_triangles};
use proptest::prelude::*;

fn points() -> impl Strategy<Value = Vec<Point3<f64>>> {
    prop::collection::vec(
        (-20.0..20.0f64, -15.0..15.0f64, -10.0..10.0f64).prop_map(|(x, y, z)| Point3::new(x, y, z)),
        5..40,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn convex_hull_of_random_points_loads_with_face_supports_only(pts in points()) {
        let opts = LoadOptions::default();
        let (lo, hi) = pts.iter().fold((pts[0], pts[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        let eps = 1e-12 * (hi - lo).norm();
        let hull = convex_hull(&pts, eps);
        prop_assume!(!hull.is_empty());
        // Numeric twin of the hull: every point on or below every hull triangle's plane.
        for t in &hull {
            let [a, b, c] = t.map(|v| pts[v]);
            let n = (b - a).cross(&(c - a)).normalize();
            for p in &pts {
                prop_assert!(n.dot(&(p - a)) <= 1e-9 * (hi - lo).norm());
            }
        }
        // Generic coordinates: adjacent hull triangles fold by far more than the load's
        // coplanarity tolerance (near-coplanar neighbours make the merge tolerance-bound).
        let generic = 100.0 * opts.coplanar_tolerance * (hi - lo).norm();
        for t in &hull {
            let [a, b, c] = t.map(|v| pts[v]);
            let n = (b - a).cross(&(c - a)).normalize();
            for u in &hull {
                if u.iter().filter(|v| t.contains(v)).count() == 2 {
                    let opposite = u.iter().find(|v| !t.contains(v)).map(|&v| pts[v]);
                    prop_assume!(opposite.is_some_and(|p| n.dot(&(p - a)) < -generic));
                }
            }
        }
        let part = part_from_triangles("random hull", pts.clone(), hull.clone(), &opts)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        check_invariants(&part);
        prop_assert_eq!(part.faces.len(), part.hull.len());
        prop_assert_eq!(part.report.planar_faces, part.faces.len());
        prop_assert!(part.hull.iter().all(|h| h.kind == SupportKind::Face));
        prop_assert_eq!(part.triangles.len(), hull.len());
    }
}
