//! The projection of the equilibrium polytope onto one face, exactly, by geometry.
//!
//! With `L_i(z_i) = (m_i·z_i, G_i·z_i)` (the face's share of the vertical moment and of
//! the centre of pressure, see [`crate::equilibrium::EquilibriumMap`]), the polytope's
//! constraints are `Σ_i L_i(z_i) ∈ {0} × (S − g0)` with `z_i ∈ F_i`. So face i's
//! projection is `F_i ∩ L_i⁻¹(W)` with the 3-D polytope
//! `W = {0} × (S − g0) − L_j(F_j) − L_k(F_k)`, a Minkowski sum of three flat polygons.
//!
//! W is written by half-spaces `d·y ≤ h(d)` whose support value `h` is the sum of the
//! three summands' support values, so every half-space holds on W whatever `d` is, and
//! none needs a hull. The directions are every facet normal W can have: a facet of a
//! Minkowski sum is a sum of faces of the summands that spans a plane, so its normal is
//! a summand's own normal or the cross product of two edges of different summands. When
//! W is flat (every edge in one plane), the in-plane normals (a summand's normal crossed
//! with an edge) bound it inside its plane. Each half-space pulls back to the half-plane `(L_iᵀ d)·z_i ≤ h(d)`.
//! The clarabel support-function projection
//! ([`crate::equilibrium::EquilibriumLp::project`]) is its numeric twin (tests) and its
//! fallback when no summand is a polygon (W may then be a segment or a point).

use crate::equilibrium::EquilibriumMap;
use nalgebra::Vector3;
use pingrip_geometry::polygon::ConvexPolygon;

/// Column `k` (0 or 1) of the 3×2 map L_i, as a 3-vector.
fn l_col(map: &EquilibriumMap, i: usize, k: usize) -> Vector3<f64> {
    Vector3::new(map.m[2 * i + k], map.g[0][2 * i + k], map.g[1][2 * i + k])
}

fn apply(map: &EquilibriumMap, i: usize, p: [f64; 2]) -> Vector3<f64> {
    l_col(map, i, 0) * p[0] + l_col(map, i, 1) * p[1]
}

/// Face `i`'s projection (three grown face polygons `faces`, the support polygon), or
/// `None` when none of the three summands of W is a polygon, and the caller should use
/// the LP method. Every half-plane of the result is widened by `slack`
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
    let summands: [Vec<Vector3<f64>>; 3] = [
        support
            .pts
            .iter()
            .map(|s| Vector3::new(0.0, s[0] - map.g0[0], s[1] - map.g0[1]))
            .collect(),
        faces[j].pts.iter().map(|p| -apply(map, j, *p)).collect(),
        faces[k].pts.iter().map(|p| -apply(map, k, *p)).collect(),
    ];
    let directions = facet_directions(&summands)?;
    let support_value = |d: &Vector3<f64>| -> f64 {
        summands
            .iter()
            .map(|x| x.iter().map(|v| d.dot(v)).fold(f64::NEG_INFINITY, f64::max))
            .sum()
    };
    let (c0, c1) = (l_col(map, i, 0), l_col(map, i, 1));
    let mut poly = if slack > 0.0 {
        faces[i].offset(slack)
    } else {
        faces[i].clone()
    };
    for d in directions {
        let off = support_value(&d);
        let v = [c0.dot(&d), c1.dot(&d)];
        let vl = v[0].hypot(v[1]);
        if vl <= 1e-12 {
            if off < -1e-9 {
                return Some(ConvexPolygon::default()); // no z_i satisfies it
            }
            continue;
        }
        let (n, c) = ([v[0] / vl, v[1] / vl], off / vl + slack);
        // Clipping by a line that keeps every vertex returns the polygon unchanged.
        if poly.pts.iter().any(|p| n[0] * p[0] + n[1] * p[1] > c) {
            poly = poly.clip(n, c);
            if poly.pts.is_empty() {
                break;
            }
        }
    }
    Some(poly)
}

/// The unit directions that hold every facet normal of the Minkowski sum of `summands`
/// (flat convex polygons, segments or points, vertices in order), both signs; `None`
/// when no summand is a polygon.
fn facet_directions(summands: &[Vec<Vector3<f64>>; 3]) -> Option<Vec<Vector3<f64>>> {
    let edges: Vec<Vec<Vector3<f64>>> = summands
        .iter()
        .map(|x| {
            (0..x.len())
                .map(|a| x[(a + 1) % x.len()] - x[a])
                .filter(|e| e.norm() > 0.0)
                .collect()
        })
        .collect();
    // A summand's normal: its area vector, when the polygon is not flat to rounding.
    let normals: Vec<Vector3<f64>> = summands
        .iter()
        .zip(&edges)
        .filter_map(|(x, e)| {
            let area = (1..x.len().saturating_sub(1))
                .map(|a| (x[a] - x[0]).cross(&(x[a + 1] - x[0])))
                .fold(Vector3::zeros(), |s, c| s + c);
            let longest = e.iter().map(|e| e.norm()).fold(0.0, f64::max);
            (area.norm() > 1e-9 * longest * longest).then(|| area.normalize())
        })
        .collect();
    if normals.is_empty() {
        return None;
    }
    let mut out = Vec::new();
    let mut push = |d: Vector3<f64>| {
        let len = d.norm();
        if len > 1e-300 {
            out.push(d / len);
            out.push(-d / len);
        }
    };
    // W is flat exactly when every edge lies in a polygon summand's plane; it then needs
    // the in-plane normals too (a thin W has its side facets among the cross products).
    let n0 = normals[0];
    let flat = edges
        .iter()
        .flatten()
        .all(|e| n0.dot(e).abs() <= 1e-9 * e.norm());
    for n in &normals {
        push(*n);
        if flat {
            for g in edges.iter().flatten() {
                push(n.cross(g));
            }
        }
    }
    for x in 0..3 {
        for y in x + 1..3 {
            for e in &edges[x] {
                for f in &edges[y] {
                    push(e.cross(f));
                }
            }
        }
    }
    Some(out)
}
