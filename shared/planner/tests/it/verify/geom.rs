//! Distances and polygon margins for the verifier, written from scratch (Ericson,
//! "Real-Time Collision Detection", 5.1.5 and 5.1.9) so that the checks do not share
//! code with the planner or the geometry crate.

use nalgebra::Vector3;

type V = Vector3<f64>;

/// Closest point of triangle `t` to `p` (Voronoi regions of the vertices, edges, face).
pub fn closest_on_triangle(p: &V, t: &[V; 3]) -> V {
    let [a, b, c] = *t;
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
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
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// Distance from `p` to triangle `t`.
pub fn point_triangle(p: &V, t: &[V; 3]) -> f64 {
    (p - closest_on_triangle(p, t)).norm()
}

/// Distance between segments `p0 p1` and `q0 q1`.
pub fn segment_segment(p0: &V, p1: &V, q0: &V, q1: &V) -> f64 {
    let (d1, d2, r) = (p1 - p0, q1 - q0, p0 - q0);
    let (a, e, f) = (d1.norm_squared(), d2.norm_squared(), d2.dot(&r));
    let tiny = 1e-300;
    let (s, t) = if a <= tiny && e <= tiny {
        (0.0, 0.0)
    } else if a <= tiny {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e <= tiny {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            let mut s = if denom > 0.0 {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    ((p0 + d1 * s) - (q0 + d2 * t)).norm()
}

/// Distance between segment `p0 p1` and triangle `t`: zero when the segment crosses the
/// triangle, else the least of its endpoints to the triangle and it to the three edges.
pub fn segment_triangle(p0: &V, p1: &V, t: &[V; 3]) -> f64 {
    let n = (t[1] - t[0]).cross(&(t[2] - t[0]));
    let (s0, s1) = (n.dot(&(p0 - t[0])), n.dot(&(p1 - t[0])));
    if s0 * s1 <= 0.0 && s0 != s1 {
        let x = p0 + (p1 - p0) * (s0 / (s0 - s1));
        if point_triangle(&x, t) <= 1e-15 * (1.0 + x.norm()) {
            return 0.0;
        }
    }
    let mut d = point_triangle(p0, t).min(point_triangle(p1, t));
    for k in 0..3 {
        d = d.min(segment_segment(p0, p1, &t[k], &t[(k + 1) % 3]));
    }
    d
}

/// Signed in-plane distance of `p` from the boundary of the convex polygon `poly`
/// (counter-clockwise seen from the side `normal` points to): positive inside.
pub fn polygon_margin(p: &V, poly: &[V], normal: &V) -> f64 {
    let n = normal.normalize();
    (0..poly.len())
        .map(|k| {
            let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
            let e = b - a;
            e.cross(&(p - a)).dot(&n) / e.norm()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Convex hull of points of the plane w = 0 (their u, v), counter-clockwise seen from
/// +w (Andrew's monotone chain), as points with w = 0.
pub fn hull_2d(points: &[V]) -> Vec<V> {
    let mut p: Vec<[f64; 2]> = points.iter().map(|v| [v.x, v.y]).collect();
    p.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    p.dedup();
    if p.len() < 3 {
        return p.iter().map(|q| V::new(q[0], q[1], 0.0)).collect();
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut h: Vec<[f64; 2]> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = h.len();
        let it: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in it {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
    }
    h.iter().map(|q| V::new(q[0], q[1], 0.0)).collect()
}

/// Newell's normal of a polygon (unit; its direction follows the winding).
pub fn newell_normal(poly: &[V]) -> V {
    let mut n = V::zeros();
    for k in 0..poly.len() {
        let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
        n += V::new(
            (a.y - b.y) * (a.z + b.z),
            (a.z - b.z) * (a.x + b.x),
            (a.x - b.x) * (a.y + b.y),
        );
    }
    n.normalize()
}
