//! The triple search against brute force over every `i < j < k`, on random points and
//! discs: the listed triples are exactly those whose pairs pass the pair test and whose
//! points contain the origin (up to the slack), and the spanning count is the number of
//! triples that [`spans`] accepts.

use super::*;
use crate::spanning::spans;

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Origin strictly inside the triangle, by barycentric signs (margin `eps`).
fn contains_origin(p: [[f64; 2]; 3], eps: f64) -> bool {
    let cross = |a: [f64; 2], b: [f64; 2]| a[0] * b[1] - a[1] * b[0];
    let s = [cross(p[0], p[1]), cross(p[1], p[2]), cross(p[2], p[0])];
    s.iter().all(|&x| x > eps) || s.iter().all(|&x| x < -eps)
}

fn random_case(rng: &mut Rng, n: usize) -> (Vec<[f64; 2]>, Vec<Disc>) {
    let points = (0..n)
        .map(|_| {
            let r = 0.05 + 3.0 * rng.next();
            let t = std::f64::consts::TAU * rng.next();
            [r * t.cos(), r * t.sin()]
        })
        .collect();
    let discs = (0..n)
        .map(|_| Disc {
            centre: [12.0 * rng.next(), 12.0 * rng.next()],
            radius: 0.4 * rng.next() * rng.next(),
        })
        .collect();
    (points, discs)
}

#[test]
fn listed_triples_are_the_brute_force_ones() {
    let mut rng = Rng(11);
    for case in 0..300 {
        let n = 3 + case % 25;
        let (points, discs) = random_case(&mut rng, n);
        let k = 3 + (case % 6) as u32;
        let reach = PinReach::new(k);
        let search = BottomTriples::from_points(&points, discs.clone());
        for i in 0..n {
            let got = search.triples_of(&reach, i, || false);
            let mut want = Vec::new();
            for j in i + 1..n {
                for l in j + 1..n {
                    let pairs = reach.pair(&discs[i], &discs[j])
                        && reach.pair(&discs[i], &discs[l])
                        && reach.pair(&discs[j], &discs[l]);
                    if pairs && contains_origin([points[i], points[j], points[l]], 1e-9) {
                        want.push((j as u32, l as u32));
                    }
                }
            }
            // The listing is widened by the slack: it may hold more only at the margin.
            for t in &want {
                assert!(got.contains(t), "case {case} i={i}: {t:?} missing");
            }
            for &(j, l) in got.iter().filter(|t| !want.contains(t)) {
                let p = [points[i], points[j as usize], points[l as usize]];
                assert!(
                    contains_origin(p, -1e-6),
                    "case {case} i={i}: ({j}, {l}) listed but far from spanning"
                );
            }
        }
    }
}

#[test]
fn spanning_count_is_the_brute_force_count() {
    let mut rng = Rng(5);
    for case in 0..400 {
        let n = case % 40;
        let (mut points, discs) = random_case(&mut rng, n);
        // Some faces at the origin (normal along the bottom's) and some repeated points
        // (pieces of one planar face): neither spans.
        if n > 4 {
            points[1] = [0.0, 0.0];
            points[3] = points[2];
        }
        // Mirrored faces of a symmetric part: points on one line through the origin,
        // on both sides, some at −0.0 (atan2 gives −π for them and π for +0.0).
        if n > 12 && case % 3 == 0 {
            for (i, x) in [(5, 0.7), (6, -1.3), (7, 2.0), (8, -0.4)] {
                points[i] = [x, if i % 2 == 0 { -0.0 } else { 0.0 }];
            }
            points[9] = [-points[10][0] * 2.0, -points[10][1] * 2.0];
        }
        let search = BottomTriples::from_points(&points, discs);
        let mut want = 0u64;
        for i in 0..n {
            for j in i + 1..n {
                for l in j + 1..n {
                    want += u64::from(spans([points[i], points[j], points[l]]));
                }
            }
        }
        assert_eq!(search.spanning_count(), want, "case {case}, n = {n}");
    }
}

#[test]
fn spans_agrees_with_the_barycentric_signs_away_from_ties() {
    let mut rng = Rng(3);
    for _ in 0..5000 {
        let (p, _) = random_case(&mut rng, 3);
        let p = [p[0], p[1], p[2]];
        if contains_origin(p, 1e-6) {
            assert!(spans(p), "{p:?}");
        }
        if !contains_origin(p, -1e-6) {
            assert!(!spans(p), "{p:?}");
        }
    }
}

#[test]
fn a_point_at_the_origin_has_no_partner() {
    let points = [[0.0, 0.0], [1.0, 0.0], [-1.0, 1.0], [-1.0, -1.0]];
    let discs = vec![
        Disc {
            centre: [0.0, 0.0],
            radius: 0.1
        };
        4
    ];
    let search = BottomTriples::from_points(&points, discs);
    let reach = PinReach::new(4);
    assert!(search.partners(&reach, 0).is_empty());
    // The others' discs overlap (radius 0.1): no pin offset, of length 1 at least, fits.
    assert!(search.triples_of(&reach, 1, || false).is_empty());
}
