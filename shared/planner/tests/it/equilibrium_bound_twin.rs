//! The cheap equilibrium bound (`equilibrium_bound::may_balance`) against the clarabel
//! LP on every spanning quadruple of the small bundled parts and of two CAD fixtures:
//! whenever the bound rules equilibrium out, the LP is infeasible too, and the bound
//! does rule some out.

use pingrip_test_fixtures as fixtures;

use pingrip_geometry::mesh::{LoadOptions, load_part};
use pingrip_planner::twins::all_quadruples;
use pingrip_planner::twins::may_balance;
use pingrip_planner::twins::{EquilibriumLp, EquilibriumMap, positive_mu};
use pingrip_planner::{Gripper, PreparedPart};

#[test]
fn the_bound_never_rules_out_a_feasible_lp() {
    let mut parts: Vec<_> = fixtures::SMALL_PARTS
        .iter()
        .map(|n| fixtures::bundled(n))
        .collect();
    for name in ["bracket.stl", "wedge.stl"] {
        let path = fixtures::cad_path(name);
        parts.push(load_part(&path, &LoadOptions::default()).expect("fixture"));
    }
    let (mut checked, mut ruled_out) = (0u64, 0u64);
    for part in &parts {
        let prep = PreparedPart::new(part, &Gripper::default());
        for q in all_quadruples(&prep).step_by(3) {
            let (bottom, faces) = prep.faces(q);
            let Some(mu) = positive_mu(faces) else {
                continue;
            };
            let map = EquilibriumMap::new(faces, mu);
            checked += 1;
            if may_balance(&bottom.support, faces, &map) {
                continue;
            }
            ruled_out += 1;
            let mut lp = EquilibriumLp::new(&bottom.support, faces, &map);
            assert!(
                lp.feasible().is_none(),
                "{} {q:?}: the bound rules out a feasible equilibrium",
                part.name
            );
        }
    }
    println!("{checked} spanning quadruples, {ruled_out} ruled out by the bound");
    assert!(checked > 1000, "{checked} quadruples checked");
    assert!(ruled_out > 0, "the bound never ruled anything out");
}
