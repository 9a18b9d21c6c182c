//! 3-D distances between points, segments and triangles (for pin–part clearance).

use nalgebra::Vector3;

type V = Vector3<f64>;

/// Closest point of triangle `t` to point `p` (Ericson, Real-Time Collision Detection 5.1.5).
pub fn closest_point_triangle(p: &V, t: &[V; 3]) -> V {
    let (a, b, c) = (t[0], t[1], t[2]);
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(&ap);
    let d2 = ac.dot(&ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let d3 = ab.dot(&bp);
    let d4 = ac.dot(&bp);
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let d5 = ab.dot(&cp);
    let d6 = ac.dot(&cp);
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = va + vb + vc;
    if denom == 0.0 {
        return a;
    }
    a + ab * (vb / denom) + ac * (vc / denom)
}

/// The closest points of segments `p0–p1` and `q0–q1` (Ericson, *Real-Time Collision
/// Detection*, 5.1.9): `(on p, on q)`.
pub fn segment_segment_closest(p0: &V, p1: &V, q0: &V, q1: &V) -> (V, V) {
    let d1 = p1 - p0;
    let d2 = q1 - q0;
    let r = p0 - q0;
    let a = d1.dot(&d1);
    let e = d2.dot(&d2);
    let f = d2.dot(&r);
    let (s, t);
    if a <= 1e-300 && e <= 1e-300 {
        return (*p0, *q0);
    }
    if a <= 1e-300 {
        s = 0.0;
        t = (f / e).clamp(0.0, 1.0);
    } else {
        let c = d1.dot(&r);
        if e <= 1e-300 {
            t = 0.0;
            s = (-c / a).clamp(0.0, 1.0);
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            let mut s0 = if denom > 0.0 {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t0 = (b * s0 + f) / e;
            if t0 < 0.0 {
                t0 = 0.0;
                s0 = (-c / a).clamp(0.0, 1.0);
            } else if t0 > 1.0 {
                t0 = 1.0;
                s0 = ((b - c) / a).clamp(0.0, 1.0);
            }
            s = s0;
            t = t0;
        }
    }
    (p0 + d1 * s, q0 + d2 * t)
}

/// Distance between segments `p0–p1` and `q0–q1`.
pub fn segment_segment_distance(p0: &V, p1: &V, q0: &V, q1: &V) -> f64 {
    let (p, q) = segment_segment_closest(p0, p1, q0, q1);
    (p - q).norm()
}

/// Distance between segment `p0–p1` and triangle `t` (0 when they meet).
pub fn segment_triangle_distance(p0: &V, p1: &V, t: &[V; 3]) -> f64 {
    let n = (t[1] - t[0]).cross(&(t[2] - t[0]));
    let s0 = n.dot(&(p0 - t[0]));
    let s1 = n.dot(&(p1 - t[0]));
    if s0 * s1 <= 0.0 && s0 != s1 {
        let x = p0 + (p1 - p0) * (s0 / (s0 - s1));
        if (closest_point_triangle(&x, t) - x).norm() <= 1e-12 * (1.0 + x.norm()) {
            return 0.0;
        }
    }
    let mut best = (closest_point_triangle(p0, t) - p0).norm();
    best = best.min((closest_point_triangle(p1, t) - p1).norm());
    for k in 0..3 {
        best = best.min(segment_segment_distance(p0, p1, &t[k], &t[(k + 1) % 3]));
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri() -> [V; 3] {
        [
            V::new(0.0, 0.0, 0.0),
            V::new(1.0, 0.0, 0.0),
            V::new(0.0, 1.0, 0.0),
        ]
    }

    #[test]
    fn point_above_interior() {
        let p = V::new(0.2, 0.2, 3.0);
        assert!((closest_point_triangle(&p, &tri()) - V::new(0.2, 0.2, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn crossing_segment_is_zero() {
        let d = segment_triangle_distance(&V::new(0.2, 0.2, -1.0), &V::new(0.2, 0.2, 1.0), &tri());
        assert_eq!(d, 0.0);
    }

    #[test]
    fn segment_distance_matches_sampling() {
        let t = tri();
        let (p0, p1) = (V::new(2.0, -1.0, 0.5), V::new(-0.5, 2.0, 1.5));
        let d = segment_triangle_distance(&p0, &p1, &t);
        let mut sampled = f64::INFINITY;
        for i in 0..=2000 {
            let x = p0 + (p1 - p0) * (i as f64 / 2000.0);
            sampled = sampled.min((closest_point_triangle(&x, &t) - x).norm());
        }
        assert!(d <= sampled + 1e-12 && sampled - d < 1e-3, "{d} {sampled}");
    }
}
