//! The OpenSCAD fixtures of deploy/parts/cad (binary STL, real tessellation): the
//! enumeration from the normals and the pair test equals the paper's walk over every
//! face quadruple (same grasps in the same order, same counts per bottom, every
//! pruning mode), and every grasp passes the independent 3-D verifier.

use pingrip_test_fixtures as fixtures;

use crate::verify::{Setup, describe, verify_all};
use pingrip_geometry::mesh::{LoadOptions, load_part};
use pingrip_planner::enumerate;
use pingrip_planner::twins::enumerate_every_triple;
use pingrip_planner::{EnumerateOptions, PreparedPart, Pruning};

/// The fixtures small enough for the paper's walk in a test, with a plate size each
/// (the larger ones are in the grasps bench).
const PARTS: [(&str, u32); 3] = [
    ("wedge.stl", 6),
    ("bracket.stl", 4),
    ("filleted_block.stl", 4),
];

fn load(name: &str) -> pingrip_geometry::Part {
    let path = fixtures::cad_path(name);
    load_part(&path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn the_enumeration_equals_the_walk_over_every_quadruple() {
    for (name, k) in PARTS {
        let part = load(name);
        let g = fixtures::gripper(k);
        let prep = PreparedPart::new(&part, &g);
        // The shell-only walk examines far more candidates: on the small parts only.
        let modes: &[Pruning] = if part.faces.len() < 100 {
            &[Pruning::ProjectionShell, Pruning::Shell]
        } else {
            &[Pruning::ProjectionShell]
        };
        for &pruning in modes {
            let opts = EnumerateOptions {
                pruning,
                ..EnumerateOptions::default()
            };
            let got = enumerate(&prep, &g, &opts);
            let want = enumerate_every_triple(&prep, &g, pruning, false);
            assert!(got.partial.is_none(), "{name}: stopped early");
            assert_eq!(got.grasps, want.grasps, "{name} K={k} {pruning:?}: grasps");
            for (a, b) in got.per_bottom.iter().zip(&want.per_bottom) {
                assert_eq!(
                    a.candidates, b.candidates,
                    "{name} {pruning:?} bottom {}",
                    a.bottom
                );
                assert_eq!(
                    (a.grasps, a.prototypes, a.feasible_grasps),
                    (b.grasps, b.prototypes, b.feasible_grasps),
                    "{name} {pruning:?} bottom {}",
                    a.bottom
                );
                assert_eq!(
                    a.rejections.triples, b.rejections.triples,
                    "{name} bottom {}: triples",
                    a.bottom
                );
                assert_eq!(
                    a.rejections.not_spanning, b.rejections.not_spanning,
                    "{name} bottom {}: not spanning",
                    a.bottom
                );
            }
            println!(
                "{name} K={k} {pruning:?}: {} grasps, {} feasible",
                got.grasps.len(),
                got.feasible()
            );
        }
    }
}

/// The fixtures verified (the filleted block once caught pins on walls a float32 tilt
/// of 1e-8 made "face up": contacts 0.7 mm off their face; see PIN_FACE_MIN_NW).
const VERIFIED: [(&str, u32); 3] = [
    ("wedge.stl", 6),
    ("bracket.stl", 5),
    ("filleted_block.stl", 4),
];

#[test]
fn every_grasp_of_the_cad_parts_passes_the_verifier() {
    let mut failures = Vec::new();
    let mut verified = 0;
    for (name, k) in VERIFIED {
        let part = load(name);
        let g = fixtures::gripper(k);
        let prep = PreparedPart::new(&part, &g);
        for paper in [true, false] {
            let set = enumerate(
                &prep,
                &g,
                &EnumerateOptions {
                    paper,
                    ..Default::default()
                },
            );
            let s = Setup {
                part: &part,
                prep: &prep,
                gripper: &g,
                paper,
            };
            for (grasp, verdict) in set.grasps.iter().zip(verify_all(&s, &set.grasps)) {
                verified += 1;
                if let Err(e) = verdict {
                    failures.push(format!(
                        "{name} K={k} paper={paper}: {}: {e}",
                        describe(grasp)
                    ));
                }
            }
        }
    }
    assert!(verified > 0, "no CAD grasp to verify");
    assert!(
        failures.is_empty(),
        "{} of {verified} grasps failed verification; first ones:\n{}",
        failures.len(),
        failures[..failures.len().min(20)].join("\n")
    );
}
