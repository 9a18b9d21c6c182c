//! Random convex polyhedra with generic coordinates (the convex hull of 6–10 random
//! points in a 3–4 grid-unit box), small grids (K = 3–4, H = 4–6):
//! (a) the pruned planner (ProjectionShell and Shell) finds exactly the grasp set of the
//!     brute-force enumerator, and so does the from-scratch enumerator of
//!     `verify/independent.rs`, compared as sets of canonical keys;
//! (b) every grasp it finds passes the independent verifier of `verify/mod.rs`,
//!     enumerated without `paper` so that the physical-feasibility verdicts are checked
//!     too (the grasp set itself does not depend on `paper`, which (a) also checks).
//!
//! The cases are new at every run (a failure prints its minimal input); inputs that
//! failed once are kept below as fixed tests.

use crate::verify;

use crate::verify::{Setup, describe, key_difference, verify_all};
use nalgebra::Point3;
use pingrip_geometry::Part;
use pingrip_geometry::mesh::{LoadOptions, convex_hull, part_from_triangles};
use pingrip_planner::enumerate;
use pingrip_planner::twins::enumerate_brute;
use pingrip_planner::{EnumerateOptions, Gripper, PreparedPart, Pruning};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

/// 6–10 points in a box of 3–4 pitches (10 mm) per side, in mm.
fn points() -> impl Strategy<Value = Vec<Point3<f64>>> {
    (
        (30.0..40.0f64, 30.0..40.0f64, 30.0..40.0f64),
        prop::collection::vec((0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64), 6..=10),
    )
        .prop_map(|((sx, sy, sz), unit)| {
            unit.into_iter()
                .map(|(x, y, z)| Point3::new(x * sx, y * sy, z * sz))
                .collect()
        })
}

/// The hull of `pts` as a part, or `None` when it is flat or two hull triangles are
/// nearly coplanar (a tie the load would resolve by its tolerance, not generic).
fn hull_part(pts: &[Point3<f64>]) -> Option<Result<Part, String>> {
    let opts = LoadOptions::default();
    let (lo, hi) = pts
        .iter()
        .fold((pts[0], pts[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    let diag = (hi - lo).norm();
    let hull = convex_hull(pts, 1e-12 * diag);
    if hull.is_empty() {
        return None;
    }
    let generic = 100.0 * opts.coplanar_tolerance * diag;
    for t in &hull {
        let [a, b, c] = t.map(|v| pts[v]);
        let n = (b - a).cross(&(c - a)).normalize();
        for u in &hull {
            if u.iter().filter(|v| t.contains(v)).count() == 2 {
                let opposite = u.iter().find(|v| !t.contains(v)).map(|&v| pts[v]);
                if !opposite.is_some_and(|p| n.dot(&(p - a)) < -generic) {
                    return None;
                }
            }
        }
    }
    // Keep only the hull's vertices (interior points are not part of the surface).
    let mut used: Vec<usize> = hull.iter().flatten().copied().collect();
    used.sort_unstable();
    used.dedup();
    let index = |v: usize| used.binary_search(&v).unwrap_or(usize::MAX);
    let vertices = used.iter().map(|&v| pts[v]).collect();
    let triangles = hull.iter().map(|t| t.map(index)).collect();
    Some(part_from_triangles("random hull", vertices, triangles, &opts).map_err(|e| e.to_string()))
}

/// The property for one polyhedron and grid: (a) and (b) of the module header.
fn check(pts: &[Point3<f64>], k: u32, levels: u32) -> Result<(), TestCaseError> {
    let Some(part) = hull_part(pts) else {
        return Err(TestCaseError::reject("flat or nearly coplanar hull"));
    };
    let part = part.map_err(TestCaseError::fail)?;
    let g = Gripper {
        grid: k,
        height_levels: levels,
        ..Gripper::default()
    };
    let prep = PreparedPart::new(&part, &g);
    let brute = enumerate_brute(&prep, &g, true).canonical_keys(&prep);
    let independent = verify::independent::lemma1_keys(&part, &prep, &g);
    prop_assert!(
        independent == brute,
        "K={} H={}: the independent enumerator finds {} grasps, brute force {}\npoints: {:?}",
        k,
        levels,
        independent.len(),
        brute.len(),
        pts
    );
    for (pruning, paper) in [
        (Pruning::ProjectionShell, true),
        (Pruning::Shell, true),
        (Pruning::ProjectionShell, false),
    ] {
        let opts = EnumerateOptions {
            pruning,
            shard: None,
            ..EnumerateOptions::default()
        };
        let set = enumerate(&prep, &g, &EnumerateOptions { paper, ..opts });
        let keys = set.canonical_keys(&prep);
        prop_assert!(
            keys == brute,
            "K={} H={} {:?} paper={}: pruned set differs from brute force ({} vs {})\n{}",
            k,
            levels,
            pruning,
            paper,
            keys.len(),
            brute.len(),
            key_difference(&keys, &brute, 5)
        );
        if paper {
            continue; // the same grasps are verified below, with their verdicts
        }
        let s = Setup {
            part: &part,
            prep: &prep,
            gripper: &g,
            paper,
        };
        for (grasp, verdict) in set.grasps.iter().zip(verify_all(&s, &set.grasps)) {
            if let Err(e) = verdict {
                return Err(TestCaseError::fail(format!(
                    "K={k} H={levels}: {}: {e}\npoints: {pts:?}",
                    describe(grasp)
                )));
            }
        }
    }
    println!(
        "{} faces, K={k} H={levels}: {} grasps",
        part.faces.len(),
        brute.len()
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 24,
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource("proptest-regressions"))),
        ..ProptestConfig::default()
    })]

    #[test]
    fn planner_equals_brute_force_and_every_grasp_verifies(
        pts in points(),
        k in 3u32..=4,
        levels in 4u32..=6,
    ) {
        check(&pts, k, levels)?;
    }
}

/// The minimal failing input of a CI run (2026-12-12), kept as a fixed case: with
/// ProjectionShell, K = 3, H = 4, two of 19 216 grasps were lost. Their quadruple's F′
/// (the object positions that keep every pin over its shrunk face) had three nearly
/// collinear vertices, and `ConvexPolygon::offset` moved one of them by 0.08 grid units
/// inward for a widening of 1e-7 (see `shared/geometry/tests/polygon_offset.rs`).
#[test]
fn ci_regression_2026_12_12() {
    let pts = [
        [10.069723340123714, 33.65198867654213, 1.6303976825950945],
        [15.78341375550842, 14.485631842220771, 23.717468763189103],
        [0.055414098168765726, 15.401768140358417, 2.402232785362301],
        [2.295953745513697, 37.36622390045375, 24.586127449061355],
        [33.683964484700894, 18.76833708871244, 18.777563175630565],
        [0.31926814660804453, 0.9089656796358754, 16.072721809869112],
        [13.954035359867355, 14.926397281577023, 0.7190388849335992],
        [32.6532322659497, 31.53953111980422, 2.1344843892497263],
    ]
    .map(|[x, y, z]| Point3::new(x, y, z));
    if let Err(e) = check(&pts, 3, 4) {
        panic!("{e}");
    }
}
