//! Two triangles that share no vertex must keep apart: a sweep over bounding boxes along
//! the axis where the boxes spread most, then an exact test with the load's length
//! tolerance. Strict loading refuses any pair closer than the tolerance (they touch);
//! otherwise only pairs that cross are refused, since two closed shells (or two parts of
//! one) may rest on each other.

use nalgebra::Point3;

use super::distance_triangle_triangle::triangle_triangle;
use super::error::{MeshError, MeshErrorKind, mm};
use super::tri_mesh::TriMesh;
use super::triangle_crossing::triangles_cross;

/// Checks that no two triangles without a common vertex touch (`strict`) or cross.
pub(crate) fn check_self_touch(mesh: &TriMesh, strict: bool) -> Result<(), MeshError> {
    let eps = mesh.tol.length;
    let corners: Vec<[_; 3]> = mesh
        .triangles
        .iter()
        .map(|t| t.map(|v| mesh.vertices[v]))
        .collect();
    let boxes: Vec<_> = corners
        .iter()
        .map(|c| (c[0].inf(&c[1]).inf(&c[2]), c[0].sup(&c[1]).sup(&c[2])))
        .collect();
    let axis = sweep_axis(&boxes);
    let mut order: Vec<usize> = (0..boxes.len()).collect();
    order.sort_by(|&i, &j| {
        boxes[i].0[axis]
            .total_cmp(&boxes[j].0[axis])
            .then(i.cmp(&j))
    });

    let mut first: Option<(usize, usize, f64)> = None;
    for (oi, &i) in order.iter().enumerate() {
        for &j in &order[oi + 1..] {
            if boxes[j].0[axis] > boxes[i].1[axis] + eps {
                break;
            }
            let overlap = (0..3).all(|k| {
                boxes[j].0[k] <= boxes[i].1[k] + eps && boxes[i].0[k] <= boxes[j].1[k] + eps
            });
            let (ti, tj) = (mesh.triangles[i], mesh.triangles[j]);
            let pair = (i.min(j), i.max(j));
            if !overlap
                || ti.iter().any(|v| tj.contains(v))
                || first.is_some_and(|f| (f.0, f.1) < pair)
            {
                continue;
            }
            let distance = if strict {
                triangle_triangle(&corners[i], &corners[j])
            } else if triangles_cross(&corners[i], &corners[j], eps) {
                0.0
            } else {
                f64::INFINITY
            };
            if distance <= eps {
                first = Some((pair.0, pair.1, distance));
            }
        }
    }
    let Some((i, j, distance)) = first else {
        return Ok(());
    };
    let message = if strict {
        format!(
            "{} and {} intersect or touch (distance {}) though they share no vertex",
            mesh.face_name(i, false),
            mesh.face_name(j, true),
            mm(distance)
        )
    } else {
        format!(
            "{} and {} cross (an edge of one passes through the other) though they share \
             no vertex",
            mesh.face_name(i, false),
            mesh.face_name(j, true)
        )
    };
    Err(mesh.error(MeshErrorKind::SelfTouching, mesh.line(i), message))
}

/// The axis along which the boxes' lower corners spread most (fewest overlaps in a sweep).
fn sweep_axis(boxes: &[(Point3<f64>, Point3<f64>)]) -> usize {
    let Some(first) = boxes.first() else {
        return 0;
    };
    let (lo, hi) = boxes.iter().fold((first.0, first.0), |(lo, hi), b| {
        (lo.inf(&b.0), hi.sup(&b.0))
    });
    let spread = hi - lo;
    (0..3)
        .max_by(|&a, &b| spread[a].total_cmp(&spread[b]).then(b.cmp(&a)))
        .unwrap_or(0)
}
