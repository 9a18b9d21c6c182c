//! Euclidean distances between points, segments and triangles in 3-D (0 when they meet).

use nalgebra::Point3;

type P = Point3<f64>;

/// Distance between triangles `s` and `t`. Where two triangles are closest, one of the
/// closest points lies on an edge, so the least of the six edge–triangle distances is it.
pub(crate) fn triangle_triangle(s: &[P; 3], t: &[P; 3]) -> f64 {
    let mut best = f64::INFINITY;
    for (from, to) in [(s, t), (t, s)] {
        for k in 0..3 {
            best = best.min(segment_triangle(&from[k], &from[(k + 1) % 3], to));
            if best == 0.0 {
                return 0.0;
            }
        }
    }
    best
}

/// Distance between segment `p0 p1` and triangle `t`.
pub(crate) fn segment_triangle(p0: &P, p1: &P, t: &[P; 3]) -> f64 {
    let [a, b, c] = t;
    let n = (b - a).cross(&(c - a));
    let d0 = n.dot(&(p0 - a));
    let d1 = n.dot(&(p1 - a));
    if d0 * d1 <= 0.0 && d0 != d1 {
        // The segment reaches the plane: where it does may be inside the triangle.
        let x = p0 + (p1 - p0) * (d0 / (d0 - d1));
        if inside_prism(&x, t) {
            return 0.0;
        }
    }
    let mut best = point_triangle(p0, t).min(point_triangle(p1, t));
    for k in 0..3 {
        best = best.min(segment_segment(p0, p1, &t[k], &t[(k + 1) % 3]));
    }
    best
}

/// Whether `x` projects into triangle `t` along its normal (edges included).
fn inside_prism(x: &P, t: &[P; 3]) -> bool {
    let n = (t[1] - t[0]).cross(&(t[2] - t[0]));
    (0..3).all(|k| {
        let (a, b) = (&t[k], &t[(k + 1) % 3]);
        (b - a).cross(&(x - a)).dot(&n) >= 0.0
    })
}

/// Distance between point `p` and triangle `t`.
pub(crate) fn point_triangle(p: &P, t: &[P; 3]) -> f64 {
    let n = (t[1] - t[0]).cross(&(t[2] - t[0]));
    let len = n.norm();
    if len > 0.0 && inside_prism(p, t) {
        return (n.dot(&(p - t[0])) / len).abs();
    }
    (0..3)
        .map(|k| segment_segment(p, p, &t[k], &t[(k + 1) % 3]))
        .fold(f64::INFINITY, f64::min)
}

/// Distance between segments `p1 q1` and `p2 q2` (closest points clamped to both).
pub(crate) fn segment_segment(p1: &P, q1: &P, p2: &P, q2: &P) -> f64 {
    let d1 = q1 - p1;
    let d2 = q2 - p2;
    let r = p1 - p2;
    let a = d1.norm_squared();
    let e = d2.norm_squared();
    let f = d2.dot(&r);
    let (s, t) = if a == 0.0 && e == 0.0 {
        (0.0, 0.0)
    } else if a == 0.0 {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e == 0.0 {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            let s = if denom > 0.0 {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let t = (b * s + f) / e;
            if t < 0.0 {
                ((-c / a).clamp(0.0, 1.0), 0.0)
            } else if t > 1.0 {
                (((b - c) / a).clamp(0.0, 1.0), 1.0)
            } else {
                (s, t)
            }
        }
    };
    ((p1 + d1 * s) - (p2 + d2 * t)).norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Points of triangle `t` on a barycentric grid of `n` steps.
    fn samples(t: &[P; 3], n: usize) -> Vec<P> {
        let mut out = Vec::new();
        for i in 0..=n {
            for j in 0..=n - i {
                let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
                out.push(t[0] + (t[1] - t[0]) * u + (t[2] - t[0]) * v);
            }
        }
        out
    }

    fn triangle() -> impl Strategy<Value = [P; 3]> {
        prop::array::uniform3((-5.0..5.0f64, -5.0..5.0f64, -5.0..5.0f64))
            .prop_map(|c| c.map(|(x, y, z)| P::new(x, y, z)))
    }

    proptest! {
        /// Numeric twin: the closed-form distance agrees with the least distance between
        /// sampled points, up to the sampling step.
        #[test]
        fn distance_agrees_with_sampling(s in triangle(), t in triangle()) {
            let n = 24;
            let (ps, pt) = (samples(&s, n), samples(&t, n));
            let sampled = ps
                .iter()
                .flat_map(|p| pt.iter().map(move |q| (p - q).norm()))
                .fold(f64::INFINITY, f64::min);
            let longest = s
                .iter()
                .chain(&t)
                .flat_map(|a| s.iter().chain(&t).map(move |b| (a - b).norm()))
                .fold(0.0, f64::max);
            let d = triangle_triangle(&s, &t);
            prop_assert!(d <= sampled + 1e-9, "closed form {d} > sampled {sampled}");
            prop_assert!(sampled <= d + 2.0 * longest / n as f64, "closed form {d} ≪ sampled {sampled}");
        }
    }

    #[test]
    fn crossing_triangles_are_at_distance_zero() {
        let s = [
            P::new(0.0, 0.0, -1.0),
            P::new(4.0, 0.0, -1.0),
            P::new(0.0, 0.0, 3.0),
        ];
        let t = [
            P::new(1.0, -2.0, 0.0),
            P::new(1.0, 2.0, 0.0),
            P::new(3.0, 0.0, 5.0),
        ];
        assert_eq!(triangle_triangle(&s, &t), 0.0);
    }

    #[test]
    fn parallel_triangles_are_at_their_gap() {
        let s = [
            P::new(0.0, 0.0, 0.0),
            P::new(4.0, 0.0, 0.0),
            P::new(0.0, 4.0, 0.0),
        ];
        let t = s.map(|p| P::new(p.x + 0.5, p.y + 0.5, 2.0));
        assert!((triangle_triangle(&s, &t) - 2.0).abs() < 1e-12);
    }
}
