//! The numeric twin of the closed-form δ*: the enclosure margin computed from the raw
//! geometry only (face planes, polygons, pins, heights), used by the `ics_*` modules.
//! Nothing here uses the closed forms of `ics`: the
//! contact lines come from the plane equations, the range of orientations from the
//! non-emptiness of the triangle, the vertices from 2×2 solves and the enclosure from
//! point-in-polygon margins in the object frame.
//!
//! Its own test checks that the twin is sane on a hand-made grasp.

use pingrip_planner::ics::IcsInput;

/// Samples of θ over the range of orientations (endpoints included).
pub const THETA_SAMPLES: usize = 48;
/// Local minima refined by golden-section search.
pub const REFINED_MINIMA: usize = 3;
/// Golden-section iterations per refined minimum.
pub const GOLDEN_ITERS: usize = 40;

/// The raw geometry of one grasp.
#[derive(Debug, Clone)]
pub struct Twin {
    pub input: IcsInput,
}

impl Twin {
    pub fn new(input: &IcsInput) -> Twin {
        Twin {
            input: input.clone(),
        }
    }

    /// Contact line of pin i at (θ, δ) as n·t = off with the free side n·t > off, straight
    /// from the plane: the tip (u, v) = Rot(−θ)(p − t) at height δ − h touches
    /// w = a u + b v + c iff (Rot(θ)(a, b))·(p − t) = δ − h − c.
    pub fn line(&self, i: usize, theta: f64, delta: f64) -> ([f64; 2], f64) {
        let f = &self.input.faces[i];
        let (s, c) = theta.sin_cos();
        let n = [c * f.a - s * f.b, s * f.a + c * f.b];
        let p = self.input.pins[i];
        let off = n[0] * p[0] + n[1] * p[1] - (delta - self.input.heights[i] - f.c);
        (n, off)
    }

    /// The intersection of the lines of pins i and j.
    pub fn vertex(&self, i: usize, j: usize, theta: f64, delta: f64) -> [f64; 2] {
        let (ni, oi) = self.line(i, theta, delta);
        let (nj, oj) = self.line(j, theta, delta);
        let det = ni[0] * nj[1] - ni[1] * nj[0];
        [
            (oi * nj[1] - ni[1] * oj) / det,
            (ni[0] * oj - oi * nj[0]) / det,
        ]
    }

    /// Positive iff the triangle T(δ, θ) is not empty: vertex v_12 on the free side of
    /// line 3 (the three normals positively span the plane).
    pub fn nonempty(&self, theta: f64, delta: f64) -> f64 {
        let v = self.vertex(0, 1, theta, delta);
        let (n, off) = self.line(2, theta, delta);
        (n[0] * v[0] + n[1] * v[1] - off) / n[0].hypot(n[1])
    }

    /// The range of orientations at δ as [θ_lo, θ_hi] around the input's θ0, found by
    /// scanning out from θ0 and bisecting the first sign change of [`Twin::nonempty`];
    /// `None` below the range. A full circle is [θ0 − π, θ0 + π].
    pub fn range(&self, delta: f64) -> Option<[f64; 2]> {
        let t0 = self.input.theta0;
        if self.nonempty(t0, delta) < 0.0 {
            return None;
        }
        let steps = 48;
        let side = |sign: f64| {
            let h = std::f64::consts::PI / steps as f64;
            let mut prev = 0.0;
            for k in 1..=steps {
                let psi = k as f64 * h;
                if self.nonempty(t0 + sign * psi, delta) < 0.0 {
                    let (mut lo, mut hi) = (prev, psi);
                    for _ in 0..60 {
                        let mid = 0.5 * (lo + hi);
                        if self.nonempty(t0 + sign * mid, delta) < 0.0 {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                    }
                    return lo;
                }
                prev = psi;
            }
            std::f64::consts::PI
        };
        Some([t0 - side(-1.0), t0 + side(1.0)])
    }

    /// The worst enclosure margin at (θ, δ): the minimum over the six (vertex v_ij, pin i)
    /// of the signed distance of the pin's object-frame point inside face i (negative: the
    /// vertex is not on the segment E_i).
    pub fn margin_at(&self, theta: f64, delta: f64) -> f64 {
        let mut m = f64::INFINITY;
        for i in 0..3 {
            for j in 0..3 {
                if i == j {
                    continue;
                }
                let t = self.vertex(i, j, theta, delta);
                let p = self.input.pins[i];
                let (s, c) = theta.sin_cos();
                let (dx, dy) = (p[0] - t[0], p[1] - t[1]);
                let uv = [c * dx + s * dy, -s * dx + c * dy];
                m = m.min(inside(&self.input.faces[i].polygon, uv));
            }
        }
        m
    }

    /// The worst margin over the range at δ and the θ where it is reached (`None` below the
    /// range): dense samples, then golden-section search around the lowest local minima.
    pub fn margin(&self, delta: f64) -> Option<(f64, f64)> {
        let [lo, hi] = self.range(delta)?;
        let n = THETA_SAMPLES;
        let thetas: Vec<f64> = (0..=n)
            .map(|k| lo + (hi - lo) * k as f64 / n as f64)
            .collect();
        let ms: Vec<f64> = thetas.iter().map(|&t| self.margin_at(t, delta)).collect();
        let mut minima: Vec<usize> = (0..=n)
            .filter(|&k| (k == 0 || ms[k] <= ms[k - 1]) && (k == n || ms[k] <= ms[k + 1]))
            .collect();
        minima.sort_by(|&a, &b| ms[a].total_cmp(&ms[b]));
        let mut best = (ms[minima[0]], thetas[minima[0]]);
        for &k in minima.iter().take(REFINED_MINIMA) {
            let a = thetas[k.saturating_sub(1)];
            let b = thetas[(k + 1).min(n)];
            let (m, t) = golden(|t| self.margin_at(t, delta), a, b);
            if m < best.0 {
                best = (m, t);
            }
        }
        Some(best)
    }

    /// The highest δ at which each pin still reaches its face: min over pins of the
    /// largest a u + b v + c + h over the polygon's vertices.
    pub fn delta_top(&self) -> f64 {
        (0..3)
            .map(|i| {
                let f = &self.input.faces[i];
                f.polygon
                    .iter()
                    .map(|p| f.a * p[0] + f.b * p[1] + f.c + self.input.heights[i])
                    .fold(f64::NEG_INFINITY, f64::max)
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// δ* by search: scan up from δ0 for the first δ with a negative margin, then bisect
    /// that bracket.
    pub fn delta_star(&self, scan_steps: usize) -> f64 {
        let d0 = self.input.delta0;
        let top = self.delta_top() + 1e-7;
        let bad = |d: f64| self.margin(d).is_none_or(|(m, _)| m < 0.0);
        let mut prev = d0;
        for k in 1..=scan_steps {
            let d = d0 + (top - d0) * k as f64 / scan_steps as f64;
            if bad(d) {
                let (mut lo, mut hi) = (prev, d);
                while hi - lo > 1e-10 {
                    let mid = 0.5 * (lo + hi);
                    if bad(mid) {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                return 0.5 * (lo + hi);
            }
            prev = d;
        }
        top
    }
}

/// Signed distance inside a convex counter-clockwise polygon (min over edges).
pub fn inside(poly: &[[f64; 2]], p: [f64; 2]) -> f64 {
    let mut m = f64::INFINITY;
    for k in 0..poly.len() {
        let a = poly[k];
        let b = poly[(k + 1) % poly.len()];
        let e = [b[0] - a[0], b[1] - a[1]];
        m = m.min((e[0] * (p[1] - a[1]) - e[1] * (p[0] - a[0])) / e[0].hypot(e[1]));
    }
    m
}

/// Golden-section minimisation of `f` on [a, b]: (min value seen, its argument).
pub fn golden(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> (f64, f64) {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    let mut best = if fc < fd { (fc, c) } else { (fd, d) };
    for _ in 0..GOLDEN_ITERS {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = f(d);
        }
        for (v, t) in [(fc, c), (fd, d)] {
            if v < best.0 {
                best = (v, t);
            }
        }
    }
    best
}

#[test]
fn ics_twin_is_sane_on_a_sample_grasp() {
    use pingrip_planner::ics::sample::{SplitMix64, random_input};
    let mut rng = SplitMix64::new(11);
    let input = std::iter::from_fn(|| Some(random_input(&mut rng)))
        .flatten()
        .next()
        .unwrap();
    let twin = Twin::new(&input);
    // At δ0 the range is (numerically) the single orientation θ0 and the margin positive.
    let d0 = input.delta0;
    let (m, _) = twin.margin(d0 + 1e-9).expect("range at δ0");
    assert!(m > 0.0, "margin at δ0 is {m}");
    assert!(
        twin.margin(d0 - 1e-6).is_none(),
        "range must be empty below δ0"
    );
    let star = twin.delta_star(40);
    assert!(star > d0 && star <= twin.delta_top() + 1e-6);
}
