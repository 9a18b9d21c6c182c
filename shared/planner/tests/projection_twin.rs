//! The exact projection of the equilibrium polytope (Minkowski-sum construction) against
//! its numeric twin, the clarabel support-function projection, on every positively
//! spanning face quadruple of the bundled test parts: the two polygons agree within
//! 1e-5 grid units (every vertex of one is inside the other, widened by that much), and
//! an LP-infeasible quadruple has an empty exact projection.

mod common;

use pingrip_planner::equilibrium::{EquilibriumLp, EquilibriumMap, positive_mu};
use pingrip_planner::projection::exact_projection;
use pingrip_planner::{Gripper, PreparedPart};

const TOL: f64 = 1e-5;

#[test]
fn exact_projection_matches_the_lp_projection() {
    let mut compared = 0;
    for name in common::SMALL_PARTS {
        let part = common::load(name);
        let prep = PreparedPart::new(&part, &Gripper::default());
        for qi in 0..prep.quadruples.len() {
            let (bottom, faces) = prep.faces(qi);
            let Some(mu) = positive_mu(faces) else {
                continue;
            };
            let map = EquilibriumMap::new(faces, mu);
            let mut lp = EquilibriumLp::new(&bottom.support, faces, &map);
            let grown = faces.map(|f| &f.polygon);
            let feasible = lp.feasible().is_some();
            for i in 0..3 {
                let Some(exact) = exact_projection(&bottom.support, grown, &map, i) else {
                    continue; // flat W: the planner falls back to the LP itself
                };
                let exact = exact.intersect(&grown[i].offset(1e-7));
                if !feasible {
                    assert!(
                        exact.area().abs() < 1e-9,
                        "{name} quadruple {qi}: LP infeasible, exact projection not empty"
                    );
                    continue;
                }
                let numeric = lp.project(i).intersect(&grown[i].offset(1e-7));
                for p in &exact.pts {
                    assert!(
                        numeric.inside_distance(*p) > -TOL,
                        "{name} quadruple {qi} face {i}: exact vertex {p:?} outside the LP projection"
                    );
                }
                for p in &numeric.pts {
                    assert!(
                        exact.inside_distance(*p) > -TOL,
                        "{name} quadruple {qi} face {i}: LP vertex {p:?} outside the exact projection"
                    );
                }
                compared += 1;
            }
        }
    }
    assert!(compared > 50, "too few projections compared: {compared}");
}
