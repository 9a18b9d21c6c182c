//! Random valid grasps for tests and benchmarks (no dependency on a random crate).
//!
//! A sample draws three face gradients around the origin with positive weights (so that
//! μ_i > 0 balance the bottom normal), integer pin positions, heights and plane offsets,
//! solves the immobilizing configuration with [`IcsInput::immobilizing`], and then draws a
//! random convex face polygon strictly around each contact point, sometimes clipped by a
//! level line of the face (a horizontal face edge, the case where δ* is a face top).

use super::input::{IcsInput, PinFace, polygon_margin};

/// The SplitMix64 generator: small, fast, reproducible.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator from a seed.
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Uniform integer in [0, n).
    pub fn below(&mut self, n: u64) -> u64 {
        self.next_u64() % n.max(1)
    }
}

/// Grid size of sampled pin positions.
pub const SAMPLE_GRID: u64 = 7;

/// Draws one random grasp; `None` when the draw is rejected (degenerate or contacts not
/// strictly inside, about half of the draws). Every returned input passes
/// [`IcsInput::check`] with tolerance 1e-9.
pub fn random_input(rng: &mut SplitMix64) -> Option<IcsInput> {
    use std::f64::consts::TAU;
    let mut grads = [[0.0; 2]; 3];
    let w = [
        rng.range(0.2, 1.0),
        rng.range(0.2, 1.0),
        rng.range(0.2, 1.0),
    ];
    for g in grads.iter_mut().take(2) {
        let (s, c) = rng.range(0.0, TAU).sin_cos();
        let m = rng.range(0.15, 2.5);
        *g = [m * c, m * s];
    }
    grads[2] = [
        -(w[0] * grads[0][0] + w[1] * grads[1][0]) / w[2],
        -(w[0] * grads[0][1] + w[1] * grads[1][1]) / w[2],
    ];
    let m3 = grads[2][0].hypot(grads[2][1]);
    if !(0.1..=4.0).contains(&m3) {
        return None;
    }
    for i in 0..3 {
        let j = (i + 1) % 3;
        let (gi, gj) = (grads[i], grads[j]);
        let sin = (gi[0] * gj[1] - gi[1] * gj[0]) / (gi[0].hypot(gi[1]) * gj[0].hypot(gj[1]));
        if sin.abs() < 0.05 {
            return None;
        }
    }
    let wsum: f64 = w.iter().sum();
    let mu =
        [0, 1, 2].map(|i| (1.0 + grads[i][0].powi(2) + grads[i][1].powi(2)).sqrt() * w[i] / wsum);
    let mut pins = [[0.0; 2]; 3];
    for k in 0..3 {
        pins[k] = [rng.below(SAMPLE_GRID) as f64, rng.below(SAMPLE_GRID) as f64];
        if pins[..k].contains(&pins[k]) {
            return None;
        }
    }
    let heights = [0, 1, 2].map(|_| rng.below(10) as f64 * 0.4);
    let faces = grads.map(|g| PinFace {
        a: g[0],
        b: g[1],
        c: rng.range(-1.0, 3.0),
        polygon: Vec::new(),
    });
    let mut input = IcsInput::immobilizing(pins, heights, faces, mu)?;
    if !input.delta0.is_finite() || super::sinusoid::Sinusoid::new(&input).amplitude < 1e-6 {
        return None;
    }
    for i in 0..3 {
        let centre = input.contact_point(i);
        let poly = random_polygon(rng, centre, [input.faces[i].a, input.faces[i].b])?;
        if polygon_margin(&poly, centre) < 1e-3 {
            return None;
        }
        input.faces[i].polygon = poly;
    }
    input.check(1e-9).ok()?;
    Some(input)
}

/// A random convex counter-clockwise polygon strictly around `centre`, sometimes clipped by
/// a level line a u + b v = const of the face above or below the centre.
fn random_polygon(rng: &mut SplitMix64, centre: [f64; 2], grad: [f64; 2]) -> Option<Vec<[f64; 2]>> {
    use std::f64::consts::{PI, TAU};
    let n = 3 + rng.below(5) as usize;
    let mut angles: Vec<f64> = (0..n).map(|_| rng.range(0.0, TAU)).collect();
    angles.sort_by(f64::total_cmp);
    let max_gap = (0..n)
        .map(|k| {
            if k + 1 < n {
                angles[k + 1] - angles[k]
            } else {
                angles[0] + TAU - angles[k]
            }
        })
        .fold(0.0, f64::max);
    if max_gap > 0.9 * PI {
        return None;
    }
    let pts: Vec<[f64; 2]> = angles
        .iter()
        .map(|&a| {
            let r = rng.range(0.15, 2.5);
            [centre[0] + r * a.cos(), centre[1] + r * a.sin()]
        })
        .collect();
    let mut poly = convex_hull(pts);
    let level = |p: &[f64; 2]| grad[0] * (p[0] - centre[0]) + grad[1] * (p[1] - centre[1]);
    if rng.unit() < 0.25 {
        let t = rng.range(0.05, 1.0);
        poly = clip(&poly, |p| t - level(p));
    }
    if rng.unit() < 0.1 {
        let t = rng.range(0.05, 1.0);
        poly = clip(&poly, |p| level(p) + t);
    }
    (poly.len() >= 3).then_some(poly)
}

/// Andrew's monotone chain, counter-clockwise, without collinear points.
fn convex_hull(mut pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * pts.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// Keeps the part of a convex polygon where `side(p) ≥ 0` (Sutherland–Hodgman, one plane;
/// `side` must be affine).
fn clip(poly: &[[f64; 2]], side: impl Fn(&[f64; 2]) -> f64) -> Vec<[f64; 2]> {
    let mut out = Vec::with_capacity(poly.len() + 1);
    for k in 0..poly.len() {
        let a = poly[k];
        let b = poly[(k + 1) % poly.len()];
        let (sa, sb) = (side(&a), side(&b));
        if sa >= 0.0 {
            out.push(a);
        }
        if (sa >= 0.0) != (sb >= 0.0) {
            let t = sa / (sa - sb);
            out.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
        }
    }
    out
}
