//! A cheap necessary condition for the equilibrium LP, tried first: with each contact
//! anywhere in its grown face, the vertical moment must be able to vanish and the
//! centre of pressure must be able to reach the support. The moment's range is an
//! interval (a sum of per-face ranges); the centre of pressure's range is the Minkowski
//! sum of the faces' images under the map, a convex polygon. When either misses by more
//! than [`MISS`], the LP is infeasible and need not run.

use crate::equilibrium::EquilibriumMap;
use crate::prepared::PinFace;
use pingrip_geometry::polygon::ConvexPolygon;

/// How far (grid units, moment units) a range must miss to rule equilibrium out: well
/// above rounding, so only certain misses skip the LP.
pub const MISS: f64 = 1e-7;

/// False only when no contact points in the grown faces balance the part on `support`.
pub fn may_balance(support: &ConvexPolygon, faces: [&PinFace; 3], map: &EquilibriumMap) -> bool {
    let (mut lo, mut hi) = (0.0, 0.0);
    for (i, f) in faces.iter().enumerate() {
        let m = |p: &[f64; 2]| map.m[2 * i] * p[0] + map.m[2 * i + 1] * p[1];
        let range = f
            .polygon
            .pts
            .iter()
            .map(m)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(x), b.max(x))
            });
        lo += range.0;
        hi += range.1;
    }
    if lo > MISS || hi < -MISS {
        return false;
    }
    let image = |i: usize| -> ConvexPolygon {
        let pts: Vec<[f64; 2]> = faces[i]
            .polygon
            .pts
            .iter()
            .map(|p| {
                [
                    map.g[0][2 * i] * p[0] + map.g[0][2 * i + 1] * p[1],
                    map.g[1][2 * i] * p[0] + map.g[1][2 * i + 1] * p[1],
                ]
            })
            .collect();
        ConvexPolygon::hull_of(&pts)
    };
    let reach = image(0)
        .minkowski_sum(&image(1))
        .minkowski_sum(&image(2))
        .affine([[1.0, 0.0], [0.0, 1.0]], map.g0);
    if reach.pts.len() < 3 {
        return true; // degenerate: leave it to the LP
    }
    reach.min_distance(support) <= MISS
}
