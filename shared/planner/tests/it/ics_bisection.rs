//! The closed-form δ* (`ics::compute`) against its numeric twin: a direct search on δ that
//! uses only the raw geometry (`ics_twin.rs`): for each δ the range of orientations from
//! the non-emptiness of the triangle, dense θ samples plus golden-section refinement, the
//! triangle vertices from the three contact lines, and point-in-face margins in the object
//! frame; δ* = the first δ with a negative margin (scan up from δ0, bisect the bracket).
//!
//! The default size keeps the test to a few seconds in the dev profile; set
//! `ICS_TWIN_CASES=20000` for the heavy version.

use crate::ics_twin::Twin;
use pingrip_planner::ics::{
    self, CriticalKind,
    sample::{SplitMix64, random_input},
};
use rayon::prelude::*;

/// Random grasps compared by default.
const DEFAULT_CASES: usize = 2000;
/// Agreement required between the closed form and the twin (grid units).
const TOL: f64 = 1e-6;
/// δ steps of the twin's scan from δ0 to the face tops.
const SCAN_STEPS: usize = 40;

fn cases() -> usize {
    std::env::var("ICS_TWIN_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(DEFAULT_CASES)
}

/// The `k`-th random valid grasp of the test (deterministic).
fn grasp(k: usize) -> ics::IcsInput {
    let mut rng = SplitMix64::new(0x00B1_5EC7 ^ (k as u64).wrapping_mul(0x9E37_79B9));
    loop {
        if let Some(i) = random_input(&mut rng) {
            return i;
        }
    }
}

#[test]
fn ics_closed_form_delta_star_matches_bisection() {
    let n = cases();
    let results: Vec<(usize, f64, f64, ics::Critical)> = (0..n)
        .into_par_iter()
        .map(|k| {
            let input = grasp(k);
            let region = ics::compute(&input);
            let numeric = Twin::new(&input).delta_star(SCAN_STEPS);
            (k, region.delta_star, numeric, region.critical)
        })
        .collect();
    let mut kinds = std::collections::BTreeMap::new();
    let mut bad = Vec::new();
    for (k, closed, numeric, crit) in &results {
        assert!(
            closed.is_finite() && crit.theta.is_finite(),
            "case {k}: NaN/inf in {crit:?}"
        );
        *kinds.entry(format!("{:?}", crit.kind)).or_insert(0usize) += 1;
        if (closed - numeric).abs() > TOL {
            bad.push(format!(
                "case {k}: closed {closed:.9} numeric {numeric:.9} ({crit:?})"
            ));
        }
    }
    eprintln!("{n} grasps, critical kinds: {kinds:?}");
    assert!(
        bad.is_empty(),
        "{} of {n} disagree:\n{}",
        bad.len(),
        bad.join("\n")
    );
    // The sample must exercise the generic kinds of event and the face tops (clipped
    // polygons). A piece end (the vertex leaving P_i exactly through a polygon vertex) is
    // not generic: P_i is convex, so the first exit is through an edge unless the exit δ
    // coincides with a vertex's δ; the candidate is kept for those ties and checked in
    // `ics_pieces.rs`.
    for kind in [
        CriticalKind::SinusoidMinimum,
        CriticalKind::ContactIntersection,
        CriticalKind::FaceTop,
    ] {
        assert!(
            kinds.contains_key(&format!("{kind:?}")),
            "no case of {kind:?} in {kinds:?}"
        );
    }
}
