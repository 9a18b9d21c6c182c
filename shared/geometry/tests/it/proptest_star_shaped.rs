//! Random star-shaped (generally non-convex) polyhedra: the hull of random directions
//! with a random radius per vertex. They load; faces tile the surface; hull facets support
//! every vertex; a vertex pushed inside the hull is on no facet.

use crate::common::check_invariants;
use nalgebra::{Point3, Vector3};
use pingrip_geometry::SupportKind;
use pingrip_geometry::mesh::{LoadOptions, convex_hull, part_from_triangles};
use proptest::prelude::*;

fn directions_and_radii() -> impl Strategy<Value = Vec<(Vector3<f64>, f64)>> {
    prop::collection::vec(
        ((-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64), 12.0..20.0f64),
        8..30,
    )
    .prop_map(|v| {
        v.into_iter()
            .filter_map(|((x, y, z), r)| {
                let d = Vector3::new(x, y, z);
                (d.norm() > 0.1).then(|| (d.normalize(), r))
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn star_shaped_polyhedra_load_with_consistent_faces_and_hull(dr in directions_and_radii()) {
        prop_assume!(dr.len() >= 6);
        let unit: Vec<Point3<f64>> = dr.iter().map(|(d, _)| Point3::from(*d)).collect();
        let triangles = convex_hull(&unit, 1e-12);
        // Every direction is on the unit-sphere hull, so the triangles connect them all.
        prop_assume!(triangles.len() == 2 * unit.len() - 4);
        let pts: Vec<Point3<f64>> = dr.iter().map(|(d, r)| Point3::from(d * *r)).collect();
        // Star-shaped from the origin: every triangle faces away from it, by a margin.
        for t in &triangles {
            let [a, b, c] = t.map(|v| pts[v].coords);
            let n = (b - a).cross(&(c - a));
            prop_assume!(n.normalize().dot(&a) > 0.5);
        }
        let part = part_from_triangles("star", pts.clone(), triangles, &LoadOptions::default())
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        check_invariants(&part);
        let sorted = |lp: &[usize]| {
            let mut s = lp.to_vec();
            s.sort_unstable();
            s
        };
        for h in part.hull.iter().filter(|h| h.kind == SupportKind::Face) {
            let is_face = part.faces.iter().any(|f| sorted(&f.vertices) == sorted(&h.vertices));
            prop_assert!(is_face, "facet {:?} of kind face is no face", h.vertices);
        }
        // A vertex strictly inside the hull of the others is on no facet.
        for (v, p) in pts.iter().enumerate() {
            let on_hull = part.hull.iter().any(|h| h.vertices.contains(&v));
            let below_all = part.hull.iter().all(|h| {
                h.normal.dot(&(p - part.vertices[h.vertices[0]])) < -1e-3
            });
            prop_assert!(!(on_hull && below_all));
        }
    }
}
