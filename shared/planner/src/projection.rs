//! The projection of the equilibrium polytope onto one face, exactly, by geometry.
//!
//! With `L_i(z_i) = (m_i·z_i, G_i·z_i)` (the face's share of the vertical moment and of
//! the centre of pressure, see [`crate::equilibrium::EquilibriumMap`]), the polytope's
//! constraints are `Σ_i L_i(z_i) ∈ {0} × (S − g0)` with `z_i ∈ F_i`. So face i's
//! projection is `F_i ∩ L_i⁻¹(W)` with the 3-D polytope
//! `W = {0} × (S − g0) − L_j(F_j) − L_k(F_k)`, the convex hull of the vertex sums; every
//! facet `n·y ≤ c` of W pulls back to the half-plane `(L_iᵀ n)·z_i ≤ c`. The clarabel
//! support-function projection ([`crate::equilibrium::EquilibriumLp::project`]) is its
//! numeric twin (tests) and its fallback when W is flat.

use crate::equilibrium::EquilibriumMap;
use nalgebra::{Point3, Vector3};
use pingrip_geometry::mesh::convex_hull;
use pingrip_geometry::polygon::ConvexPolygon;

/// Column `k` (0 or 1) of the 3×2 map L_i, as a 3-vector.
fn l_col(map: &EquilibriumMap, i: usize, k: usize) -> Vector3<f64> {
    Vector3::new(map.m[2 * i + k], map.g[0][2 * i + k], map.g[1][2 * i + k])
}

fn apply(map: &EquilibriumMap, i: usize, p: [f64; 2]) -> Vector3<f64> {
    l_col(map, i, 0) * p[0] + l_col(map, i, 1) * p[1]
}

/// Face `i`'s projection (three grown face polygons `faces`, the support polygon), or
/// `None` when W is degenerate (flat), or its computed hull leaves a vertex sum outside,
/// and the caller should use the LP method. Every
/// half-plane of the result is widened by `slack`
/// ([`PROJECTION_SLACK`](crate::equilibrium::PROJECTION_SLACK) in the planner,
/// 0 for the exact polygon), and the result lies within `faces[i]` widened so.
///
/// Where two of these lines meet at a small angle α, the widened corner moves by about
/// `slack / sin(α/2)`: on a thin face that is 10–100 × `slack` (a superset, so no grasp
/// is lost; the twin test compares the unwidened polygon).
pub fn exact_projection(
    support: &ConvexPolygon,
    faces: [&ConvexPolygon; 3],
    map: &EquilibriumMap,
    i: usize,
    slack: f64,
) -> Option<ConvexPolygon> {
    let (j, k) = match i {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    let mut pts: Vec<Point3<f64>> = Vec::new();
    for s in &support.pts {
        let base = Vector3::new(0.0, s[0] - map.g0[0], s[1] - map.g0[1]);
        for p in &faces[j].pts {
            let bp = base - apply(map, j, *p);
            for q in &faces[k].pts {
                pts.push(Point3::from(bp - apply(map, k, *q)));
            }
        }
    }
    let extent = pts.iter().map(|p| p.coords.norm()).fold(1.0, f64::max);
    let tris = convex_hull(&pts, 1e-12 * extent);
    if tris.is_empty() {
        return None;
    }
    let centre = pts.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / pts.len() as f64;
    let (c0, c1) = (l_col(map, i, 0), l_col(map, i, 1));
    let mut planes = Vec::with_capacity(tris.len());
    for t in tris {
        let (a, b, c) = (pts[t[0]].coords, pts[t[1]].coords, pts[t[2]].coords);
        let mut n = (b - a).cross(&(c - a));
        let len = n.norm();
        if len <= 1e-300 {
            continue;
        }
        n /= len;
        if n.dot(&(centre - a)) > 0.0 {
            n = -n;
        }
        planes.push((n, n.dot(&a)));
    }
    // On a thin W rounding can leave a hull facet that some vertex sum lies outside of;
    // clipping by it would cut valid contacts away. Such a hull is not trusted: the
    // caller falls back to the LP projection.
    let tol = 1e-9 * extent;
    if planes
        .iter()
        .any(|(n, off)| pts.iter().any(|p| n.dot(&p.coords) > off + tol))
    {
        return None;
    }
    let mut poly = if slack > 0.0 {
        faces[i].offset(slack)
    } else {
        faces[i].clone()
    };
    for (n, off) in planes {
        let v = [c0.dot(&n), c1.dot(&n)];
        let vl = v[0].hypot(v[1]);
        if vl <= 1e-12 {
            if off < -1e-9 {
                return Some(ConvexPolygon::default()); // no z_i satisfies it
            }
            continue;
        }
        poly = poly.clip([v[0] / vl, v[1] / vl], off / vl + slack);
        if poly.pts.is_empty() {
            break;
        }
    }
    Some(poly)
}
