//! Distance between two triangles in 3-D (0 when they meet), from the segment–triangle
//! distance of [`crate::distance3`].

use nalgebra::Point3;

use crate::distance3::segment_triangle_distance;

type P = Point3<f64>;

/// Distance between triangles `s` and `t`. Where two triangles are closest, one of the
/// closest points lies on an edge, so the least of the six edge–triangle distances is it.
pub(crate) fn triangle_triangle(s: &[P; 3], t: &[P; 3]) -> f64 {
    let (s, t) = (s.map(|p| p.coords), t.map(|p| p.coords));
    let mut best = f64::INFINITY;
    for (from, to) in [(&s, &t), (&t, &s)] {
        for k in 0..3 {
            best = best.min(segment_triangle_distance(&from[k], &from[(k + 1) % 3], to));
            if best == 0.0 {
                return 0.0;
            }
        }
    }
    best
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
