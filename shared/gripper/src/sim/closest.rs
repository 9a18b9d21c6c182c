//! Closest points between a segment and a convex planar polygon, in 3-D (between two
//! segments they are [`pingrip_geometry::distance3::segment_segment_closest`]).

use nalgebra::Vector3;
use pingrip_geometry::distance3::segment_segment_closest as segment_segment;

type V = Vector3<f64>;

/// Whether `p`, lying in the plane of the convex polygon `corners` (counter-clockwise
/// about `normal`), is inside it or on its boundary.
fn in_polygon(p: &V, corners: &[V], normal: &V) -> bool {
    let n = corners.len();
    (0..n).all(|i| {
        let (a, b) = (corners[i], corners[(i + 1) % n]);
        (b - a).cross(&(p - a)).dot(normal) >= -1e-12 * (b - a).norm_squared().max(1e-300)
    })
}

/// The closest points of segment `a–b` and the convex planar polygon `corners`
/// (counter-clockwise about the unit `normal`): `(on the segment, on the polygon)`.
/// `None` when the segment meets the polygon (distance 0: no direction to push along).
pub fn segment_polygon(a: &V, b: &V, corners: &[V], normal: &V) -> Option<(V, V)> {
    let c0 = corners[0];
    let (sa, sb) = (normal.dot(&(a - c0)), normal.dot(&(b - c0)));
    // The segment crosses (or lies in) the plane: does it cross inside the polygon?
    if sa * sb <= 0.0 {
        let crossings: Vec<V> = if sa == sb {
            vec![*a, *b]
        } else {
            let t = sa / (sa - sb);
            vec![a + (b - a) * t]
        };
        if crossings.iter().any(|x| in_polygon(x, corners, normal)) {
            return None;
        }
    }
    let mut best: Option<(f64, V, V)> = None;
    let mut keep = |p: V, q: V| {
        let d = (p - q).norm_squared();
        if best.is_none_or(|(bd, _, _)| d < bd) {
            best = Some((d, p, q));
        }
    };
    for (e, s) in [(a, sa), (b, sb)] {
        let foot = e - normal * s;
        if in_polygon(&foot, corners, normal) {
            keep(*e, foot);
        }
    }
    let n = corners.len();
    for i in 0..n {
        let (p, q) = segment_segment(a, b, &corners[i], &corners[(i + 1) % n]);
        keep(p, q);
    }
    let (d, p, q) = best?;
    (d > 0.0).then_some((p, q))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> (Vec<V>, V) {
        (
            vec![
                V::new(0.0, 0.0, 0.0),
                V::new(1.0, 0.0, 0.0),
                V::new(1.0, 1.0, 0.0),
                V::new(0.0, 1.0, 0.0),
            ],
            V::z(),
        )
    }

    #[test]
    fn segment_above_the_inside_is_closest_at_its_low_end() {
        let (c, n) = square();
        let (p, q) =
            segment_polygon(&V::new(0.3, 0.4, 2.0), &V::new(0.3, 0.4, 5.0), &c, &n).unwrap();
        assert!((p - V::new(0.3, 0.4, 2.0)).norm() < 1e-12);
        assert!((q - V::new(0.3, 0.4, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn segment_beside_the_polygon_is_closest_to_an_edge() {
        let (c, n) = square();
        let (p, q) =
            segment_polygon(&V::new(2.0, 0.5, -1.0), &V::new(2.0, 0.5, 1.0), &c, &n).unwrap();
        assert!((p - V::new(2.0, 0.5, 0.0)).norm() < 1e-12);
        assert!((q - V::new(1.0, 0.5, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn segment_through_the_polygon_has_no_direction() {
        let (c, n) = square();
        assert!(segment_polygon(&V::new(0.5, 0.5, -1.0), &V::new(0.5, 0.5, 1.0), &c, &n).is_none());
    }

    #[test]
    fn parallel_segments_meet_at_their_overlap() {
        let (p, q) = segment_segment(
            &V::new(0.0, 0.0, 0.0),
            &V::new(2.0, 0.0, 0.0),
            &V::new(1.0, 1.0, 0.0),
            &V::new(3.0, 1.0, 0.0),
        );
        assert!(((p - q).norm() - 1.0).abs() < 1e-12);
    }
}
