//! `ConvexPolygon::offset` against its definition, by sampling: growing a convex polygon
//! by `eps` must hold every point within `eps` of it, and no vertex of the result may lie
//! farther than `10·eps` from it (the miter, bevelled only at near-hairpins) or nearer
//! than `eps`.
//!
//! The polygons are random hulls with extra vertices a hair outside an edge (nearly
//! collinear neighbours, as clipping makes them) and thin slivers (corners turning by
//! almost 180°). The old offset intersected consecutive moved edge lines; on nearly
//! collinear edges that moved a vertex by 0.08 for an `eps` of 1e-7, and the pruned
//! grasp planner lost two grasps of a random polyhedron in CI (the regression below).

use pingrip_geometry::polygon::{ConvexPolygon, P2, point_segment_distance};
use proptest::prelude::*;

/// Distance from `p` to the closed polygon (0 inside).
fn distance(poly: &ConvexPolygon, p: P2) -> f64 {
    if contains(poly, p, 0.0) {
        return 0.0;
    }
    let n = poly.pts.len();
    (0..n)
        .map(|i| point_segment_distance(p, poly.pts[i], poly.pts[(i + 1) % n]))
        .fold(f64::INFINITY, f64::min)
}

/// Whether `p` is on the inner side of every edge, up to `tol` (a cross product, so
/// that a vanishing edge of the result cannot veto a point by its rounded direction).
fn contains(poly: &ConvexPolygon, p: P2, tol: f64) -> bool {
    let n = poly.pts.len();
    (0..n).all(|i| {
        let (a, b) = (poly.pts[i], poly.pts[(i + 1) % n]);
        (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) >= -tol
    })
}

/// Checks the three properties of the module header for `poly` grown by `eps`, with
/// `dirs` unit directions sampled around each vertex and edge point.
fn check_offset(poly: &ConvexPolygon, eps: f64, dirs: &[f64]) -> Result<(), String> {
    let grown = poly.offset(eps);
    let scale = poly
        .pts
        .iter()
        .map(|p| p[0].hypot(p[1]))
        .fold(1.0, f64::max);
    let tol = 1e-12 * scale * scale;
    let n = poly.pts.len();
    for i in 0..n {
        let (a, b) = (poly.pts[i], poly.pts[(i + 1) % n]);
        for (k, &angle) in dirs.iter().enumerate() {
            let t = k as f64 / dirs.len() as f64;
            let base = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
            let r = eps * (1.0 - 1e-9);
            for p in [a, base] {
                let q = [p[0] + r * angle.cos(), p[1] + r * angle.sin()];
                if !contains(&grown, q, tol) {
                    return Err(format!("{q:?} (within eps of {p:?}) is outside {grown:?}"));
                }
            }
        }
    }
    for v in &grown.pts {
        let d = distance(poly, *v);
        if d > 10.0 * eps * (1.0 + 1e-9) + tol {
            return Err(format!("vertex {v:?} is {d} from the polygon (eps {eps})"));
        }
        if d < eps * (1.0 - 1e-6) - tol {
            return Err(format!(
                "vertex {v:?} is only {d} from the polygon (eps {eps})"
            ));
        }
    }
    Ok(())
}

/// A random convex polygon: the hull of 3–9 points, then `bumps` extra vertices each a
/// relative `lift` outside the middle part of an edge of the hull.
fn polygon() -> impl Strategy<Value = ConvexPolygon> {
    (
        prop::collection::vec((-5.0..5.0f64, -5.0..5.0f64), 3..=9),
        prop::collection::vec((0.05..0.95f64, -13.0..-6.0f64), 0..=4),
    )
        .prop_filter_map("flat hull", |(pts, bumps)| {
            let pts: Vec<P2> = pts.into_iter().map(|(x, y)| [x, y]).collect();
            let mut poly = ConvexPolygon::hull_of(&pts);
            if poly.pts.len() < 3 || poly.area() < 1e-3 {
                return None;
            }
            // At most one bump per edge of the hull, so every vertex stays convex.
            let n = poly.pts.len();
            let mut lifted: Vec<Option<(f64, f64)>> = vec![None; n];
            for (t, lift) in bumps {
                lifted[((t * 7919.0) as usize) % n].get_or_insert((t, lift));
            }
            let mut pts = Vec::with_capacity(n + 4);
            for (i, bump) in lifted.into_iter().enumerate() {
                let (a, b) = (poly.pts[i], poly.pts[(i + 1) % n]);
                pts.push(a);
                if let Some((t, lift)) = bump {
                    let e = [b[0] - a[0], b[1] - a[1]];
                    let h = 10f64.powf(lift);
                    pts.push([a[0] + t * e[0] + h * e[1], a[1] + t * e[1] - h * e[0]]);
                }
            }
            poly.pts = pts;
            Some(poly)
        })
}

/// A thin triangle whose apex turns by almost 180°.
fn sliver() -> impl Strategy<Value = ConvexPolygon> {
    (
        -3.0..3.0f64,
        -3.0..3.0f64,
        0.0..6.3f64,
        0.5..5.0f64,
        -9.0..-2.0f64,
    )
        .prop_map(|(x, y, dir, len, width)| {
            let (s, c) = dir.sin_cos();
            let w = 10f64.powf(width);
            ConvexPolygon::new(vec![
                [x, y],
                [x + len * c + w * s, y + len * s - w * c],
                [x + len * c - w * s, y + len * s + w * c],
            ])
        })
}

fn directions() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(0.0..std::f64::consts::TAU, 16)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn grown_polygon_holds_the_eps_neighbourhood_and_no_more(
        poly in polygon(),
        eps_exp in -9.0..-1.0f64,
        dirs in directions(),
    ) {
        check_offset(&poly, 10f64.powf(eps_exp), &dirs).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn grown_sliver_holds_the_eps_neighbourhood_and_no_more(
        poly in sliver(),
        eps_exp in -9.0..-1.0f64,
        dirs in directions(),
    ) {
        check_offset(&poly, 10f64.powf(eps_exp), &dirs).map_err(TestCaseError::fail)?;
    }
}

/// F′ of the quadruple whose two grasps the pruned planner lost (CI, 2026-12-12): three
/// of its vertices are nearly collinear.
#[test]
fn nearly_collinear_vertices_stay_put() {
    let poly = ConvexPolygon::new(vec![
        [-1.0955129296351787, 2.8455679705719397],
        [-1.0690134078326916, 2.8720900351216274],
        [-0.7489997722076573, 3.514143737385769],
        [-0.6565906621268478, 3.8369855200674774],
        [-0.7801796008566952, 3.655001892711911],
        [-0.9206461033172487, 3.448166200922386],
        [-1.1475939369981178, 2.8300138528550054],
    ]);
    let dirs: Vec<f64> = (0..32)
        .map(|k| k as f64 * std::f64::consts::TAU / 32.0)
        .collect();
    check_offset(&poly, 1e-7, &dirs).unwrap();
}

#[test]
fn shrinking_a_square_moves_each_edge_in() {
    let square = ConvexPolygon::new(vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]);
    let inner = square.offset(-0.5);
    assert!((inner.area() - 1.0).abs() < 1e-12, "{inner:?}");
}
