//! The exact projection of the equilibrium polytope (Minkowski-sum construction) against
//! its numeric twins on every positively spanning face quadruple of the bundled test
//! parts:
//! - every vertex of the unwidened exact polygon is within 1e-6 grid units (L∞) of the
//!   projection by clarabel's distance LP ([`EquilibriumLp::distance`]);
//! - every vertex of the clarabel support-function projection lies within 1e-5 of the
//!   unwidened exact polygon;
//! - the planner's widened polygon holds the unwidened one;
//! - an LP-infeasible quadruple has an empty exact projection.
//!
//! The widened polygon itself is not compared vertex by vertex: where two of its lines
//! meet at a small angle, widening each by 1e-6 moves the corner by up to 1e-4 (poly10,
//! quadruple 87).

use pingrip_test_fixtures as fixtures;

use pingrip_geometry::mesh::{LoadOptions, load_part};
use pingrip_geometry::polygon::{ConvexPolygon, P2, point_segment_distance};
use pingrip_planner::twins::all_quadruples;
use pingrip_planner::twins::exact_projection;
use pingrip_planner::twins::{EquilibriumLp, EquilibriumMap, PROJECTION_SLACK, positive_mu};
use pingrip_planner::{Gripper, PreparedPart};

/// Distance from `p` to a convex polygon (0 inside, up to 1e-12).
fn distance(poly: &ConvexPolygon, p: P2) -> f64 {
    if poly.inside_distance(p) >= -1e-12 {
        return 0.0;
    }
    let n = poly.pts.len();
    (0..n)
        .map(|k| point_segment_distance(p, poly.pts[k], poly.pts[(k + 1) % n]))
        .fold(f64::INFINITY, f64::min)
}

/// Compares the exact projections of the positively spanning quadruples of `prep`
/// (every `every`-th one, at most `cap`) with the LP twins; returns how many were compared.
fn compare(name: &str, prep: &PreparedPart, every: usize, cap: usize) -> usize {
    let mut compared = 0;
    let spanning = all_quadruples(prep)
        .enumerate()
        .filter(|(_, q)| positive_mu(prep.faces(*q).1).is_some())
        .step_by(every)
        .take(cap);
    for (qi, q) in spanning {
        let (bottom, faces) = prep.faces(q);
        let mu = positive_mu(faces).expect("filtered on μ");
        let map = EquilibriumMap::new(faces, mu);
        let mut lp = EquilibriumLp::new(&bottom.support, faces, &map);
        let grown = faces.map(|f| &f.polygon);
        let feasible = lp.feasible().is_some();
        for i in 0..3 {
            let at = format!("{name} quadruple {qi} face {i}");
            let Some(exact) = exact_projection(&bottom.support, grown, &map, i, 0.0) else {
                continue; // no polygon among W's summands: the planner uses the LP itself
            };
            if !feasible {
                assert!(
                    exact.area().abs() < 1e-9,
                    "{at}: LP infeasible, exact projection not empty"
                );
                continue;
            }
            let widened = exact_projection(&bottom.support, grown, &map, i, PROJECTION_SLACK)
                .expect("W has a polygon summand");
            for p in &exact.pts {
                let d = lp.distance(i, *p).expect("feasible");
                assert!(
                    d < 1e-6,
                    "{at}: exact vertex {p:?} is {d} from the projection"
                );
                assert!(
                    widened.inside_distance(*p) > 0.0,
                    "{at}: exact vertex {p:?} outside the widened polygon {widened:?}"
                );
            }
            let numeric = lp.project(i);
            for p in &numeric.pts {
                let d = distance(&exact, *p);
                assert!(
                    d < 1e-5,
                    "{at}: LP vertex {p:?} is {d} from the exact projection"
                );
            }
            compared += 1;
        }
    }
    compared
}

#[test]
fn exact_projection_matches_the_lp_projection() {
    let mut compared = 0;
    for name in fixtures::SMALL_PARTS {
        let part = fixtures::bundled(name);
        let prep = PreparedPart::new(&part, &Gripper::default());
        compared += compare(name, &prep, 1, usize::MAX);
    }
    assert!(compared > 50, "too few projections compared: {compared}");
}

/// The same on CAD parts (float32 STL: thin faces, near-parallel edges, mirrored faces),
/// on a sample of their quadruples.
#[test]
fn exact_projection_matches_the_lp_projection_on_cad_parts() {
    let mut compared = 0;
    for name in ["filleted_block.stl", "minkowski_box.stl", "bracket.stl"] {
        let path = fixtures::cad_path(name);
        let part = load_part(&path, &LoadOptions::default()).expect("the fixture loads");
        let prep = PreparedPart::new(&part, &Gripper::default());
        compared += compare(name, &prep, 23, 600);
    }
    assert!(compared > 300, "too few projections compared: {compared}");
}
