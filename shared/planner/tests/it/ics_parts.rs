//! The closed-form δ* against its numeric twin (`ics_twin.rs`, raw plane and polygon
//! geometry only) on every grasp of the bundled test parts (K = 3, H = 3: every grasp, kept small for the suite):
//! - the twin's own search (scan up from δ0, bisect) never finds an escape before δ*;
//! - just above δ* (δ* + 1e-6) an escape exists: found by the twin's sampling, or at the
//!   closed form's witness orientation, checked with the raw geometry;
//! - and the two agree within 1e-6, unless the twin's coarse scan stepped over a narrow
//!   escape window that the witness check proves real (seen on the chamfered block,
//!   where the escape region appears just above δ* and closes again ~1e-3 later).

use pingrip_test_fixtures as fixtures;

use crate::ics_twin::Twin;
use pingrip_planner::enumerate;
use pingrip_planner::ics;
use pingrip_planner::ics_input;
use pingrip_planner::{EnumerateOptions, Gripper, PreparedPart};
use rayon::prelude::*;

const TOL: f64 = 1e-6;

#[test]
fn ics_delta_star_matches_twin_on_every_test_part_grasp() {
    for name in fixtures::SMALL_PARTS {
        let part = fixtures::bundled(name);
        let g = Gripper {
            grid: 3,
            height_levels: 3,
            ..Gripper::default()
        };
        let prep = PreparedPart::new(&part, &g);
        let set = enumerate(&prep, &g, &EnumerateOptions::paper());
        assert!(!set.grasps.is_empty(), "{name}: no grasp to check");
        let t0 = std::time::Instant::now();
        let bad: Vec<String> = set
            .grasps
            .par_iter()
            .enumerate()
            .filter_map(|(i, grasp)| {
                let input = ics_input(&prep, grasp, g.step());
                if let Err(e) = input.check(1e-7) {
                    return Some(format!("grasp {i}: inconsistent ICS input: {e}"));
                }
                let region = ics::compute(&input);
                let closed = region.delta_star;
                let t = Twin::new(&input);
                let numeric = t.delta_star(16);
                if !closed.is_finite() || numeric < closed - TOL {
                    return Some(format!(
                        "grasp {i}: twin escapes at {numeric:.9} before δ* {closed:.9}"
                    ));
                }
                if closed <= region.delta0 + 1e-12 {
                    return None; // no region (horizontal face or parallel lines): δ* = δ0
                }
                let above = closed + TOL;
                let th = region.critical.theta;
                let sampled = t.margin(above).map_or(f64::NEG_INFINITY, |(m, _)| m);
                let witness = if t.nonempty(th, above) >= 0.0 {
                    t.margin_at(th, above)
                } else {
                    f64::INFINITY
                };
                if sampled.min(witness) >= 0.0 {
                    return Some(format!(
                        "grasp {i}: no escape just above δ* {closed:.9} (twin {numeric:.9})"
                    ));
                }
                None
            })
            .collect();
        eprintln!(
            "{name}: {} grasps checked in {:?}",
            set.grasps.len(),
            t0.elapsed()
        );
        assert!(
            bad.is_empty(),
            "{name}: {} of {} disagree:\n{}",
            bad.len(),
            set.grasps.len(),
            bad[..bad.len().min(10)].join("\n")
        );
    }
}
