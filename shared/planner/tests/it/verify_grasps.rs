//! Every grasp the planner finds on the bundled small parts (K = 4 and 5, H = 10, with
//! and without `paper`) is re-checked from the raw mesh in the gripper frame by the
//! independent verifier of `verify/mod.rs`: tangency of the pin spheres inside their
//! faces, no penetration, the 6-D wrench equilibrium (clarabel LP) with strictly
//! positive pin forces, negative definiteness of the relative curvature form (2) on the
//! first-order free motions and its closed form (8), resting on the plate, and the
//! physical-feasibility verdict. Completeness: the from-scratch Lemma 1 enumerator of
//! `verify/independent.rs` finds exactly the planner's grasp set. Controls: a pose
//! perturbed by 1e-3 and a flipped feasibility verdict are rejected, the LP accepts and
//! rejects known contact sets, and the distances agree with brute-force sampling.

use pingrip_test_fixtures as fixtures;

use crate::verify::equilibrium::{Contact, max_min_weight};
use crate::verify::{Setup, describe, geom, independent, key_difference, verify, verify_all};
use nalgebra::Vector3;
use pingrip_planner::Reason;
use pingrip_planner::enumerate;
use pingrip_planner::{EnumerateOptions, Grasp, Gripper, PreparedPart};

fn gripper(k: u32) -> Gripper {
    Gripper {
        grid: k,
        height_levels: 10,
        ..Gripper::default()
    }
}

#[test]
fn every_grasp_of_the_bundled_parts_passes_the_verifier() {
    let mut failures = Vec::new();
    for name in fixtures::SMALL_PARTS {
        let part = fixtures::bundled(name);
        for k in [4, 5] {
            let g = gripper(k);
            let prep = PreparedPart::new(&part, &g);
            let mut paper_keys = None;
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
                let (mut worst_lambda, mut worst_eig) = (f64::INFINITY, f64::NEG_INFINITY);
                let (mut failed, mut cutting, mut free) = (0, Vec::new(), 0);
                for (grasp, verdict) in set.grasps.iter().zip(verify_all(&s, &set.grasps)) {
                    match verdict {
                        Ok(v) => {
                            worst_lambda = worst_lambda.min(v.min_pin_lambda);
                            worst_eig = v.eigenvalues.iter().copied().fold(worst_eig, f64::max);
                            free = v.eigenvalues.len().max(free);
                            if let Some(p) = v.penetration {
                                cutting.push(format!("{}: {p}", describe(grasp)));
                            }
                        }
                        Err(e) => {
                            failed += 1;
                            failures.push(format!(
                                "{name} K={k} paper={paper}: {}: {e}",
                                describe(grasp)
                            ));
                        }
                    }
                }
                println!(
                    "{name} K={k} paper={paper}: {} grasps ({} feasible), {failed} failed, \
                     {} with a tip cutting the part (e.g. {:?}); smallest pin λ \
                     {worst_lambda:.3e}, largest eigenvalue {worst_eig:.3e}, at most {free} \
                     free motion(s)",
                    set.grasps.len(),
                    set.feasible(),
                    cutting.len(),
                    cutting.first()
                );
                match &paper_keys {
                    None => paper_keys = Some(set.canonical_keys(&prep)),
                    Some(keys) => assert!(
                        *keys == set.canonical_keys(&prep),
                        "{name} K={k}: `paper` changed the grasp set, not only the verdicts"
                    ),
                }
                if k == 5 {
                    assert!(!set.grasps.is_empty(), "{name} K=5: no grasp to verify");
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} grasps failed verification; first ones:\n{}",
        failures.len(),
        failures[..failures.len().min(20)].join("\n")
    );
}

/// A named change of a grasp's pose.
type Perturbation = (&'static str, fn(&mut Grasp));

/// The first grasp that verifies (the control must start from an accepted grasp).
fn accepted_grasp(s: &Setup, grasps: &[Grasp]) -> Grasp {
    grasps
        .iter()
        .find(|g| verify(s, g).is_ok())
        .cloned()
        .expect("some grasp verifies")
}

#[test]
fn a_perturbed_pose_is_rejected() {
    for name in fixtures::SMALL_PARTS {
        let part = fixtures::bundled(name);
        let g = gripper(5);
        let prep = PreparedPart::new(&part, &g);
        let set = enumerate(&prep, &g, &EnumerateOptions::paper());
        let s = Setup {
            part: &part,
            prep: &prep,
            gripper: &g,
            paper: true,
        };
        let ok = accepted_grasp(&s, &set.grasps);
        let perturbations: [Perturbation; 4] = [
            ("x", |g| g.x += 1e-3),
            ("y", |g| g.y -= 1e-3),
            ("θ", |g| g.theta += 1e-3),
            ("δ", |g| g.delta += 1e-3),
        ];
        for (what, perturb) in perturbations {
            let mut bad = ok;
            perturb(&mut bad);
            let r = verify(&s, &bad);
            assert!(
                r.is_err(),
                "{name}: {what} + 1e-3 accepted: {}",
                describe(&bad)
            );
        }
        // A wrong feasibility verdict is caught too, both ways.
        let s_phys = Setup { paper: false, ..s };
        let phys = enumerate(&prep, &g, &EnumerateOptions::default()).grasps;
        let mut flipped = 0;
        for was in [true, false] {
            let Some(real) = phys
                .iter()
                .find(|x| x.feasible() == was && verify(&s_phys, x).is_ok())
            else {
                continue;
            };
            let mut lie = *real;
            lie.feasibility.reason = if was {
                Reason::PinHitsPart { pin: 1 }
            } else {
                Reason::Feasible
            };
            assert!(
                verify(&s_phys, &lie).is_err(),
                "{name}: verdict feasible = {} accepted for {}",
                !was,
                describe(&lie)
            );
            flipped += 1;
        }
        assert!(flipped > 0, "{name}: no verdict to flip");
    }
}

#[test]
fn verifier_distances_agree_with_sampling() {
    // Numeric twin of the hand-written distances: dense sampling of the triangle and
    // the segment gives an upper bound within the sampling resolution.
    let t = [
        Vector3::new(0.1, -0.3, 0.2),
        Vector3::new(1.7, 0.4, -0.1),
        Vector3::new(0.5, 1.3, 0.6),
    ];
    let n = 120;
    let samples: Vec<Vector3<f64>> = (0..=n)
        .flat_map(|i| (0..=n - i).map(move |j| (i, j)))
        .map(|(i, j)| {
            let (a, b) = (i as f64 / n as f64, j as f64 / n as f64);
            t[0] + (t[1] - t[0]) * a + (t[2] - t[0]) * b
        })
        .collect();
    let res = 2.0 / n as f64;
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
    };
    for _ in 0..40 {
        let p = Vector3::new(rnd(), rnd(), rnd());
        let q = Vector3::new(rnd(), rnd(), rnd());
        let exact_p = geom::point_triangle(&p, &t);
        let sampled_p = samples
            .iter()
            .map(|s| (s - p).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            exact_p <= sampled_p + 1e-12 && sampled_p - exact_p <= res,
            "{p:?}"
        );
        let exact_s = geom::segment_triangle(&p, &q, &t);
        let sampled_s = (0..=200)
            .map(|k| p + (q - p) * (k as f64 / 200.0))
            .map(|x| {
                samples
                    .iter()
                    .map(|s| (s - x).norm())
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(f64::INFINITY, f64::min);
        let seg_res = res + (q - p).norm() / 200.0;
        assert!(
            exact_s <= sampled_s + 1e-12 && sampled_s - exact_s <= seg_res,
            "{p:?} {q:?}: {exact_s} vs sampled {sampled_s}"
        );
    }
}

#[test]
fn an_independent_enumerator_finds_the_same_grasps() {
    // Completeness, not only soundness: a from-scratch Lemma 1 enumeration (no planner
    // code, every position and height) gives the planner's grasp set.
    for (name, k) in fixtures::SMALL_PARTS.iter().flat_map(|n| [(n, 4), (n, 5)]) {
        let part = fixtures::bundled(name);
        let g = gripper(k);
        let prep = PreparedPart::new(&part, &g);
        let planner = enumerate(&prep, &g, &EnumerateOptions::paper());
        let planner = planner.canonical_keys(&prep);
        let mine = independent::lemma1_keys(&part, &prep, &g);
        println!(
            "{name} K={k}: {} grasps independently, {} by the planner",
            mine.len(),
            planner.len()
        );
        assert!(!mine.is_empty(), "{name} K={k}: nothing to compare");
        assert!(
            mine == planner,
            "{name} K={k}: independent {} grasps, planner {}; {}",
            mine.len(),
            planner.len(),
            key_difference(&planner, &mine, 3)
        );
    }
}

#[test]
fn equilibrium_lp_accepts_and_rejects_known_contact_sets() {
    // Controls of the LP: a triangle on the plate pressed down by three pins above its
    // interior is in equilibrium with every pin force positive; pins above a point
    // outside it, or pins pulling up, are not.
    let up = Vector3::z();
    let base = [(0.0, 0.0), (3.0, 0.0), (0.0, 3.0)].map(|(x, y)| Contact {
        p: Vector3::new(x, y, 0.0),
        n: up,
    });
    let pins = |pts: [(f64, f64); 3], n: Vector3<f64>| {
        let mut c = base.to_vec();
        c.extend(pts.map(|(x, y)| Contact {
            p: Vector3::new(x, y, 1.0),
            n,
        }));
        c
    };
    let subset = [3, 4, 5];
    let inside = pins([(0.5, 0.5), (1.0, 0.4), (0.4, 1.2)], -up);
    let w = max_min_weight(&inside, &subset).expect("equilibrium exists");
    assert!(w.min_of_subset > 0.1, "{w:?}");
    assert!((w.lambda.iter().sum::<f64>() - 1.0).abs() < 1e-7);
    let outside = pins([(2.5, 2.5), (3.0, 2.0), (2.0, 3.0)], -up);
    assert!(max_min_weight(&outside, &subset).is_err_and(|e| e.contains("Infeasible")));
    let pulling = pins([(0.5, 0.5), (1.0, 0.4), (0.4, 1.2)], up);
    assert!(max_min_weight(&pulling, &subset).is_err());
}
