//! The face triples of one bottom that can hold a grasp, found from the normals and the
//! pair test instead of from all `C(n, 3)` triples.
//!
//! In a bottom's frame a pin face's inward normal is `(a, b, −1)/l`; write it as the
//! point `p = (a, b)`. With `w_i = μ_i / l_i`, `n = −Σ μ_i n_i` reads `Σ w_i = 1` and
//! `Σ w_i p_i = 0`: three faces positively span with the bottom exactly when the origin
//! lies strictly inside the triangle of their points. For two points at angles `φ_i`,
//! `φ_j` less than π apart, the third must lie strictly inside the cone opposite to
//! theirs, an arc of angles found by binary search in the faces sorted by angle.
//!
//! Faces whose point lies within [`TINY`] of the origin (normals within 1e-9 of the
//! bottom's) make no positively spanning triple with generic coordinates and are left
//! out. The angular test is widened by [`ARC_SLACK`]; the exact μ test of
//! [`crate::equilibrium::positive_mu`] still decides on every triple listed.

use super::reach::{Disc, PinReach};
use crate::prepared::Bottom;
pub use crate::spanning::{SAME_DIRECTION, TINY};
use std::f64::consts::{PI, TAU};

/// Widening of the opposite cone (radians), so rounding never drops a spanning triple.
pub const ARC_SLACK: f64 = 1e-9;

/// What the triple search needs of one bottom: per pin face its angle (`None` for a
/// point at the origin) and the disc of its grown polygon.
#[derive(Debug, Clone)]
pub struct BottomTriples {
    angle: Vec<Option<f64>>,
    discs: Vec<Disc>,
}

impl BottomTriples {
    /// The angles and discs of `bottom`'s pin faces.
    pub fn new(bottom: &Bottom) -> Self {
        let points: Vec<[f64; 2]> = bottom.pin_faces.iter().map(|f| [f.a, f.b]).collect();
        Self::from_points(&points, bottom.pin_faces.iter().map(Disc::of).collect())
    }

    /// The search over faces given by their normals' points `(a, b)` and their discs.
    pub fn from_points(points: &[[f64; 2]], discs: Vec<Disc>) -> Self {
        let angle = points
            .iter()
            .map(|p| (p[0].hypot(p[1]) > TINY).then(|| p[1].atan2(p[0])))
            .collect();
        BottomTriples { angle, discs }
    }

    /// Number of pin faces.
    pub fn len(&self) -> usize {
        self.angle.len()
    }

    /// True when the bottom has no pin face.
    pub fn is_empty(&self) -> bool {
        self.angle.is_empty()
    }

    /// Faces `j > i` that pass the pair test with face `i` (none when `i` is at the
    /// origin).
    pub fn partners(&self, reach: &PinReach, i: usize) -> Vec<u32> {
        if self.angle[i].is_none() {
            return Vec::new();
        }
        (i + 1..self.len())
            .filter(|&j| self.angle[j].is_some() && reach.pair(&self.discs[i], &self.discs[j]))
            .map(|j| j as u32)
            .collect()
    }

    /// Every triple `(i, j, k)`, `i < j < k`, whose pairs pass the pair test and whose
    /// points (widened) contain the origin, as `(j, k)` in increasing order. `stop` is
    /// asked now and then; when it answers true the listing ends early.
    pub fn triples_of(
        &self,
        reach: &PinReach,
        i: usize,
        mut stop: impl FnMut() -> bool,
    ) -> Vec<(u32, u32)> {
        let Some(phi_i) = self.angle[i] else {
            return Vec::new();
        };
        let mut partners = self.partners(reach, i);
        partners.sort_by(|&a, &b| {
            self.angle_of(a)
                .total_cmp(&self.angle_of(b))
                .then(a.cmp(&b))
        });
        let angles: Vec<f64> = partners.iter().map(|&j| self.angle_of(j)).collect();
        let mut out = Vec::new();
        for (n, &j) in partners.iter().enumerate() {
            if n % 64 == 0 && stop() {
                break;
            }
            let Some((start, len)) = opposite_arc(phi_i, self.angle_of(j)) else {
                continue;
            };
            for_each_in_arc(&angles, start - ARC_SLACK, len + 2.0 * ARC_SLACK, |m| {
                let k = partners[m];
                if k > j && reach.pair(&self.discs[j as usize], &self.discs[k as usize]) {
                    out.push((j, k));
                }
            });
        }
        out.sort_unstable();
        out
    }

    /// Number of triples whose points (not widened) contain the origin strictly. A
    /// triple fails when its points lie in a closed half-plane through the origin:
    /// either in a half-open half-turn `[φ, φ + π)` starting at one of them (counted once,
    /// at that point), or with two of them exactly opposite (the origin on their
    /// segment), counted by the sizes of the classes of opposite directions. Directions
    /// within [`SAME_DIRECTION`] of each other are one direction.
    pub fn spanning_count(&self) -> u64 {
        let mut a: Vec<f64> = self.angle.iter().flatten().copied().collect();
        a.sort_by(f64::total_cmp);
        let n = a.len() as u64;
        let c2 = |m: u64| m * m.saturating_sub(1) / 2;
        let c3 = n * n.saturating_sub(1) * n.saturating_sub(2) / 6;
        // Directions: runs of equal angles (the run at −π joins the run at π).
        let mut runs: Vec<(f64, u64)> = Vec::new();
        for &x in &a {
            match runs.last_mut() {
                Some((v, c)) if x - *v <= SAME_DIRECTION => *c += 1,
                _ => runs.push((x, 1)),
            }
        }
        if runs.len() > 1 {
            let (first, last) = (runs[0], runs[runs.len() - 1]);
            if first.0 + TAU - last.0 <= SAME_DIRECTION {
                runs[0].1 += last.1;
                runs[0].0 = last.0 - TAU;
                runs.pop();
            }
        }
        // Half-open half-turns, counted from each point: the later points of its own
        // direction, then the directions strictly less than a half-turn ahead.
        let r = runs.len();
        let mut half_open = 0u64;
        let mut ahead = 0u64; // points of runs (i, end) cyclically
        let mut end = 0usize;
        for i in 0..r {
            if end <= i {
                end = i + 1;
                ahead = 0;
            }
            while end < i + r && {
                let (x, _) = runs[end % r];
                let gap = x + if end >= r { TAU } else { 0.0 } - runs[i].0;
                gap < PI - SAME_DIRECTION
            } {
                ahead += runs[end % r].1;
                end += 1;
            }
            let c = runs[i].1;
            // The k-th point of the run (k = 0..c) sees the c − 1 − k after it and `ahead`.
            half_open += (0..c).map(|k| c2(c - 1 - k + ahead)).sum::<u64>();
            if end > i + 1 {
                ahead -= runs[(i + 1) % r].1;
            }
        }
        // Triples holding an opposite pair (directions `x` and `x + π`).
        let mut opposite = 0u64;
        for (i, &(x, ca)) in runs.iter().enumerate() {
            let target = if x < 0.0 { x + PI } else { x - PI };
            let at = runs.partition_point(|&(y, _)| y < target - SAME_DIRECTION);
            if let Some(&(y, cb)) = runs.get(at)
                && (y - target).abs() <= SAME_DIRECTION
                && at > i
            {
                opposite += ca * cb * (n - 2) - c2(ca) * cb - ca * c2(cb);
            }
        }
        c3.saturating_sub(half_open + opposite)
    }

    fn angle_of(&self, j: u32) -> f64 {
        self.angle[j as usize].unwrap_or(0.0)
    }
}

/// The open arc `(start, start + len)` of directions strictly inside the cone opposite
/// to the cone of directions `a` and `b`; `None` when they are (nearly) opposite.
fn opposite_arc(a: f64, b: f64) -> Option<(f64, f64)> {
    let d = (b - a).rem_euclid(TAU);
    if (d - PI).abs() <= ARC_SLACK {
        return None;
    }
    Some(if d < PI {
        (a + PI, d)
    } else {
        (b + PI, TAU - d)
    })
}

/// Calls `visit(m)` for every `angles[m]` (sorted, in `[−π, π]`) in the closed arc
/// `[start, start + len]` (`0 ≤ len < 2π`), taken modulo 2π.
fn for_each_in_arc(angles: &[f64], start: f64, len: f64, mut visit: impl FnMut(usize)) {
    let s = (start + PI).rem_euclid(TAU) - PI;
    let e = s + len;
    let range = |lo: f64, hi: f64| {
        angles.partition_point(|&x| x < lo)..angles.partition_point(|&x| x <= hi)
    };
    range(s, e.min(PI)).for_each(&mut visit);
    if e > PI {
        range(-PI, e - TAU).for_each(visit);
    }
}

#[cfg(test)]
mod tests;
