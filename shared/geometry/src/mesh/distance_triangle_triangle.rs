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
