//! Whether two triangles cross: an edge of one passes through the interior of the other,
//! beyond a tolerance. Touching (at a point, along an edge, or over a region in a common
//! plane) is not crossing.

use nalgebra::{Point3, Vector3};

type P = Point3<f64>;

/// Whether an edge of `s` pierces the interior of `t` or an edge of `t` that of `s`: its
/// ends lie more than `eps` on either side of the other's plane, and the point where it
/// meets that plane lies more than `eps` inside every edge of the other.
pub(crate) fn triangles_cross(s: &[P; 3], t: &[P; 3], eps: f64) -> bool {
    edge_pierces(s, t, eps) || edge_pierces(t, s, eps)
}

/// Whether an edge of `edges` pierces the interior of `tri`.
fn edge_pierces(edges: &[P; 3], tri: &[P; 3], eps: f64) -> bool {
    let normal = (tri[1] - tri[0]).cross(&(tri[2] - tri[0]));
    let area2 = normal.norm();
    if area2 == 0.0 {
        return false;
    }
    let n = normal / area2;
    let side = edges.map(|p| n.dot(&(p - tri[0])));
    (0..3).any(|k| {
        let (a, b) = (k, (k + 1) % 3);
        let crosses = (side[a] > eps && side[b] < -eps) || (side[a] < -eps && side[b] > eps);
        crosses && {
            let x = edges[a] + (edges[b] - edges[a]) * (side[a] / (side[a] - side[b]));
            inside_by(tri, &n, &x, eps)
        }
    })
}

/// Whether `x` (in the plane of `tri`, unit normal `n`) lies more than `eps` inside every
/// edge of `tri`.
fn inside_by(tri: &[P; 3], n: &Vector3<f64>, x: &P, eps: f64) -> bool {
    (0..3).all(|k| {
        let (u, v) = (tri[k], tri[(k + 1) % 3]);
        let inward = n.cross(&(v - u));
        let len = inward.norm();
        len > 0.0 && inward.dot(&(x - u)) / len > eps
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::distance_triangle_triangle::triangle_triangle;
    use proptest::prelude::*;

    fn triangle() -> impl Strategy<Value = [P; 3]> {
        prop::array::uniform3((-5.0..5.0f64, -5.0..5.0f64, -5.0..5.0f64))
            .prop_map(|c| c.map(|(x, y, z)| P::new(x, y, z)))
    }

    proptest! {
        /// Twin of the distance: triangles that cross are at distance 0, and crossing is
        /// symmetric.
        #[test]
        fn crossing_triangles_meet(s in triangle(), t in triangle()) {
            let cross = triangles_cross(&s, &t, 1e-9);
            prop_assert_eq!(cross, triangles_cross(&t, &s, 1e-9));
            if cross {
                prop_assert!(triangle_triangle(&s, &t) <= 1e-9);
            }
        }
    }

    fn p(x: f64, y: f64, z: f64) -> P {
        P::new(x, y, z)
    }

    const FLOOR: [P; 3] = [
        P::new(0.0, 0.0, 0.0),
        P::new(4.0, 0.0, 0.0),
        P::new(0.0, 4.0, 0.0),
    ];

    #[test]
    fn an_edge_through_the_interior_crosses() {
        let wall = [p(1.0, 1.0, -1.0), p(1.0, 1.0, 1.0), p(3.0, 3.0, 1.0)];
        assert!(triangles_cross(&FLOOR, &wall, 1e-9));
        assert!(triangles_cross(&wall, &FLOOR, 1e-9));
    }

    #[test]
    fn touching_at_a_point_an_edge_or_a_region_does_not_cross() {
        let corner_on_face = [p(1.0, 1.0, 0.0), p(2.0, 1.0, 1.0), p(1.0, 2.0, 1.0)];
        let edge_on_face = [p(1.0, 1.0, 0.0), p(2.0, 1.0, 0.0), p(1.0, 2.0, 1.0)];
        let coplanar = [p(1.0, 1.0, 0.0), p(1.0, 0.5, 0.0), p(0.5, 1.0, 0.0)];
        let below_by_eps = [p(1.0, 1.0, -1e-10), p(2.0, 1.0, 1.0), p(1.0, 2.0, 1.0)];
        for other in [corner_on_face, edge_on_face, coplanar, below_by_eps] {
            assert!(!triangles_cross(&FLOOR, &other, 1e-9), "{other:?}");
        }
    }

    #[test]
    fn an_edge_through_the_border_within_tolerance_does_not_cross() {
        // Passes through the floor's edge y = 0, not its interior.
        let wall = [p(1.0, 0.0, -1.0), p(1.0, 0.0, 1.0), p(2.0, -1.0, 0.0)];
        assert!(!triangles_cross(&FLOOR, &wall, 1e-9));
    }
}
