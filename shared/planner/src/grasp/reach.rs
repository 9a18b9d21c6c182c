//! Can two pin faces of one bottom take two pins of one K×K plate? A necessary test on
//! a pair, cheap enough to run on every pair, so that a face triple is examined only when
//! each of its three pairs passes.
//!
//! Two pin centres lie in their grown faces, and the distance between them is the
//! distance between their grid positions (the pose is a rigid motion of the plane). The
//! shell pruning of [`super::quadruple`] keeps a triple only when each of its pairs has
//! an integer offset `(dq, dr) ≠ 0`, `|dq|, |dr| ≤ K − 1`, whose length lies in the
//! pair's shell `[min distance − slack, max distance + slack]`. This test asks the same
//! of a wider shell (bounding discs instead of the polygons), so a pair it rejects has no
//! shell candidate: skipping its triples changes neither the grasps nor any count.

use crate::prepared::PinFace;

/// The shell widening of [`super::quadruple`] plus a margin for the disc bounds.
const SLACK: f64 = 1e-7 + 1e-9;

/// Bounding disc of a grown face in the bottom's (u, v) plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disc {
    /// Centre (the mean of the polygon's vertices).
    pub centre: [f64; 2],
    /// Largest distance from the centre to a vertex.
    pub radius: f64,
}

impl Disc {
    /// The disc of a pin face's grown polygon (a point disc at the origin when empty).
    pub fn of(face: &PinFace) -> Self {
        let pts = &face.polygon.pts;
        if pts.is_empty() {
            return Disc {
                centre: [0.0, 0.0],
                radius: f64::INFINITY,
            };
        }
        let n = pts.len() as f64;
        let c = pts
            .iter()
            .fold([0.0, 0.0], |a, p| [a[0] + p[0] / n, a[1] + p[1] / n]);
        let radius = pts
            .iter()
            .map(|p| ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2)).sqrt())
            .fold(0.0, f64::max);
        Disc { centre: c, radius }
    }
}

/// The lengths an offset between two pins of a K×K plate can have.
#[derive(Debug, Clone, PartialEq)]
pub struct PinReach {
    /// Sorted distinct `dq² + dr²`, `0 ≤ dq, dr ≤ K − 1`, not both 0.
    norms2: Vec<i64>,
    /// The largest of them, as a length.
    pub max: f64,
}

impl PinReach {
    /// The offsets of a `k`×`k` plate.
    pub fn new(k: u32) -> Self {
        let m = i64::from(k.max(1)) - 1;
        let mut norms2: Vec<i64> = (0..=m)
            .flat_map(|a| (0..=m).map(move |b| a * a + b * b))
            .filter(|&n| n > 0)
            .collect();
        norms2.sort_unstable();
        norms2.dedup();
        let max = norms2.last().map_or(0.0, |&n| (n as f64).sqrt());
        PinReach { norms2, max }
    }

    /// True when some pin offset has a length in `[lo, hi]`.
    pub fn admits(&self, lo: f64, hi: f64) -> bool {
        if hi < lo || hi < 1.0 - SLACK || lo > self.max + SLACK {
            return false;
        }
        let lo2 = lo.max(0.0).powi(2);
        let at = self.norms2.partition_point(|&n| (n as f64) < lo2);
        self.norms2.get(at).is_some_and(|&n| (n as f64) <= hi * hi)
    }

    /// The pair test for two grown faces given by their discs.
    pub fn pair(&self, a: &Disc, b: &Disc) -> bool {
        // sqrt of the squares, not hypot: this runs on every candidate pair, and the
        // slack covers its rounding.
        let d = ((a.centre[0] - b.centre[0]).powi(2) + (a.centre[1] - b.centre[1]).powi(2)).sqrt();
        let spread = a.radius + b.radius;
        self.admits(d - spread - SLACK, d + spread + SLACK)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn admitted_lengths_are_exactly_the_plate_offsets() {
        let r = PinReach::new(3);
        // Offsets of a 3×3 plate: 1, √2, 2, √5, √8.
        for (lo, hi, want) in [
            (0.0, 0.99, false),
            (0.0, 1.0, true),
            (1.01, 1.40, false),
            (1.40, 1.42, true),
            (2.3, 2.8, false),
            (2.8, 2.9, true),
            (2.9, 9.0, false),
        ] {
            assert_eq!(r.admits(lo, hi), want, "[{lo}, {hi}]");
        }
    }

    #[test]
    fn the_test_agrees_with_a_scan_of_every_offset() {
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for k in 2..=9u32 {
            let r = PinReach::new(k);
            let m = i64::from(k) - 1;
            for _ in 0..2000 {
                let lo = next() * 13.0;
                let hi = lo + next() * next() * 3.0;
                let scan = (-m..=m).any(|a| {
                    (-m..=m).any(|b| {
                        let l = ((a * a + b * b) as f64).sqrt();
                        (a, b) != (0, 0) && l >= lo && l <= hi
                    })
                });
                assert_eq!(r.admits(lo, hi), scan, "K={k} [{lo}, {hi}]");
            }
        }
    }
}
