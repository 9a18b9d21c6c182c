//! The critical jaw separation δ* of section 3.1.3 in closed form.
//!
//! δ* is the smallest δ ≥ δ0 at which, for some θ in the range of orientations, some vertex
//! v_ij = L_i ∩ L_j of T(δ, θ) is not in E_i(δ, θ) (the enclosure condition fails).
//!
//! # Why the candidates below are enough
//!
//! For pin i the vertex v_ij is the point (η_ij(δ, θ), δ) of the (η, δ) plane, and it is in
//! E_i iff that point is in the convex polygon P_i (see [`super::segments`]). The bad set
//! of the pair is therefore bounded by the critical sinusoids of the chain pieces (each
//! restricted to its piece's δ interval, where it is a regular curve separating the two
//! sides, see [`super::critical`]) and by the line δ = δmax_i above which E_i is empty.
//! The range of orientations is {δ ≥ δ_s(θ)}, δ_s(θ) = B + A cos(θ − α), whose only local
//! minimum (θ0, δ0) is a good point (strictly interior contacts). The lowest point of
//! (bad set ∩ range) is thus on a critical curve piece or on δ = δmax_i, and it is one of
//! - (a) the minimum of a critical curve, if it is in the range and in the piece interval;
//! - (b) an intersection of a critical curve with the contact sinusoid in the interval;
//! - (c) a point of a critical curve at a piece end (a kink of the bad set's boundary,
//!   i.e. a polygon vertex) that is in the range;
//! - (d) δmax_i, needed when the top of P_i is an edge (a horizontal edge of the face,
//!   crossed by the vertex from below); otherwise (a)–(c) are lower.
//!
//! Each candidate is in the closure of (bad set ∩ range), so δ* is their minimum.
//! B_ij = 0 needs no special case: then the critical set is a union of lines θ = const,
//! whose lowest points in the range are on the contact sinusoid (b) or at the bottom end
//! of the piece (c); only (a) is skipped. No candidate divides by a quantity that can be
//! zero: (a) needs B_ij ≠ 0, (b) solves p cos θ + q sin θ = r with R = hypot(p, q) > 0,
//! (c) divides by A_ij = |p_i − p_j| > 0 for distinct pins.
//!
//! # Degenerate grasps
//!
//! A horizontal pin face (|(a_i, b_i)| ≤ 1e-12) has C_i = d_i(δ − c_i − h_i) independent
//! of the pose: for δ > δ0 the pin is above its face plane at every pose, so T(δ, θ) is
//! bounded by two lines only, is unbounded, and the object escapes at once: δ* = δ0.
//! Likewise two parallel contact lines (|sin Δ| < 1e-9) leave T(δ, θ) open: δ* = δ0.

use serde::{Deserialize, Serialize};

use super::critical::{CriticalSinusoid, PairTerms, critical_sinusoids, dir_angle, solve_cos_dir};
use super::line::PinLine;
use super::segments::{ChainSide, FaceChains};
use super::sinusoid::{RANGE_EPS, Sinusoid};

/// What kind of event fixes δ*.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum CriticalKind {
    /// (a) The minimum of a critical sinusoid, inside the range of orientations.
    SinusoidMinimum,
    /// (b) An intersection of a critical sinusoid with the contact sinusoid.
    ContactIntersection,
    /// (c) A critical sinusoid at the end of its chain piece (a face vertex), in range.
    PieceEnd,
    /// (d) The top δmax_i of a face: above it the pin cannot touch the face at all.
    FaceTop,
    /// A horizontal pin face: no inescapable region, δ* = δ0.
    HorizontalFace,
    /// Two parallel contact lines: no inescapable region, δ* = δ0.
    ParallelLines,
}

/// The critical event: δ*, where it happens and why.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Critical {
    /// δ*.
    pub delta: f64,
    /// An orientation at which the enclosure fails just above δ* (θ0 for the face-level
    /// and degenerate kinds).
    pub theta: f64,
    /// The kind of event.
    pub kind: CriticalKind,
    /// The ordered pair (i, j): the vertex v_ij leaves E_i (pair kinds only).
    pub pair: Option<[usize; 2]>,
    /// Which endpoint of E_i is crossed (pair kinds only).
    pub side: Option<ChainSide>,
    /// The chain piece index (pair kinds only).
    pub piece: Option<usize>,
    /// The pin of a face-level or degenerate event.
    pub pin: Option<usize>,
}

impl Critical {
    fn face_level(delta: f64, theta: f64, kind: CriticalKind, pin: usize) -> Critical {
        Critical {
            delta,
            theta,
            kind,
            pair: None,
            side: None,
            piece: None,
            pin: Some(pin),
        }
    }

    fn pair(delta: f64, theta: f64, kind: CriticalKind, c: &CriticalSinusoid) -> Critical {
        Critical {
            delta,
            theta,
            kind,
            pair: Some([c.i, c.j]),
            side: Some(c.side),
            piece: Some(c.piece),
            pin: None,
        }
    }
}

/// δ* of a grasp, from its contact sinusoid, lines and face chains.
pub fn delta_star(sinusoid: &Sinusoid, lines: &[PinLine; 3], chains: &[FaceChains; 3]) -> Critical {
    let d0 = sinusoid.delta0;
    let t0 = sinusoid.theta0;
    if let Some(i) = lines.iter().position(|l| l.horizontal) {
        return Critical::face_level(d0, t0, CriticalKind::HorizontalFace, i);
    }
    for i in 0..3 {
        for j in (i + 1)..3 {
            if PairTerms::new(&lines[i], &lines[j]).parallel() {
                return Critical::face_level(d0, t0, CriticalKind::ParallelLines, i);
            }
        }
    }
    let mut best: Option<Critical> = None;
    for (i, ch) in chains.iter().enumerate() {
        let cand = Critical::face_level(ch.delta_max, t0, CriticalKind::FaceTop, i);
        offer(&mut best, cand, d0);
    }
    // Every candidate of a piece has δ ≥ max(δ_a, δ0): visit the pieces by increasing δ_a
    // and stop at the first one that cannot improve on the best candidate.
    let mut crits = critical_sinusoids(lines, chains);
    crits.retain(|c| c.delta_b >= d0);
    crits.sort_by(|a, b| a.delta_a.total_cmp(&b.delta_a));
    let (a_s, al, b_s) = (sinusoid.amplitude, sinusoid.alpha, sinusoid.offset);
    let (al_sin, al_cos) = al.sin_cos();
    // E(δ, θ) ≥ −ε with θ given by its unit vector: cos(θ − α) = cos θ cos α + sin θ sin α.
    let in_range = |dir: [f64; 2], delta: f64| {
        delta - a_s * (dir[0] * al_cos + dir[1] * al_sin) - b_s >= -RANGE_EPS
    };
    // Whether a candidate at δ could still lower the best one (tested before any θ).
    let improves =
        |best: &Option<Critical>, delta: f64| best.is_none_or(|b| delta.max(d0) < b.delta);
    for c in &crits {
        if best.is_some_and(|b| c.delta_a.max(d0) >= b.delta) {
            break;
        }
        // (a) the minimum of δ(θ) = −(A cos(θ + β) + C)/B: cos = 1 if B > 0, −1 if B < 0,
        // at θ = −β or π − β.
        if c.b != 0.0 {
            let (dir, cos) = if c.b > 0.0 {
                ([c.beta_cos, -c.beta_sin], 1.0)
            } else {
                ([-c.beta_cos, c.beta_sin], -1.0)
            };
            let delta = -(c.amplitude * cos + c.c) / c.b;
            if delta >= c.delta_a
                && delta <= c.delta_b
                && improves(&best, delta)
                && in_range(dir, delta)
            {
                let cand = Critical::pair(delta, dir_angle(dir), CriticalKind::SinusoidMinimum, c);
                offer(&mut best, cand, d0);
            }
        }
        // (b) on the contact sinusoid δ = B_s + A_s cos(θ − α):
        // A_ij cos(θ + β) + B_ij (B_s + A_s cos(θ − α)) + C_ij = 0 ⇔ p cos θ + q sin θ = r,
        // i.e. R cos(θ − φ) = r with R = |(p, q)|, (cos φ, sin φ) = (p, q)/R.
        let p = c.amplitude * c.beta_cos + c.b * a_s * al_cos;
        let q = -c.amplitude * c.beta_sin + c.b * a_s * al_sin;
        let r = -(c.b * b_s + c.c);
        let big_r = (p * p + q * q).sqrt();
        if big_r > 0.0 {
            for dir in solve_cos_dir(big_r, [p / big_r, -q / big_r], r) {
                let delta = b_s + a_s * (dir[0] * al_cos + dir[1] * al_sin);
                if delta >= c.delta_a && delta <= c.delta_b && improves(&best, delta) {
                    let theta = dir_angle(dir);
                    let cand = Critical::pair(delta, theta, CriticalKind::ContactIntersection, c);
                    offer(&mut best, cand, d0);
                }
            }
        }
        // (c) at the piece ends. A lower end is the upper end of the previous piece (same
        // vertex, same zero set) unless the piece is the first of its chain, where
        // δ_a = δmin_i < δ0; it is kept anyway for polygons with repeated vertices.
        for (k, delta) in [(c.const_a, c.delta_a), (c.const_b, c.delta_b)] {
            if delta < d0 || !improves(&best, delta) {
                continue;
            }
            for dir in solve_cos_dir(c.amplitude, [c.beta_cos, c.beta_sin], -k) {
                if in_range(dir, delta) {
                    let cand = Critical::pair(delta, dir_angle(dir), CriticalKind::PieceEnd, c);
                    offer(&mut best, cand, d0);
                }
            }
        }
    }
    // The face tops are finite for every non-degenerate face, so `best` is set; fall back
    // to δ0 (no region) for faces without a polygon.
    best.unwrap_or(Critical::face_level(d0, t0, CriticalKind::FaceTop, 0))
}

/// Keeps the lower of `best` and a finite candidate (clamped to δ ≥ δ0).
fn offer(best: &mut Option<Critical>, cand: Critical, d0: f64) {
    if !cand.delta.is_finite() || !cand.theta.is_finite() {
        return;
    }
    let cand = Critical {
        delta: cand.delta.max(d0),
        ..cand
    };
    if best.is_none_or(|b| cand.delta < b.delta) {
        *best = Some(cand);
    }
}
