//! Two triangles that share no vertex must keep apart: a sweep over bounding boxes, then
//! the exact triangle–triangle distance, with the load's length tolerance.

use super::distance_triangle_triangle::triangle_triangle;
use super::error::{MeshError, MeshErrorKind, mm};
use super::tri_mesh::TriMesh;

/// Checks that no two triangles without a common vertex intersect or touch.
pub(crate) fn check_self_touch(mesh: &TriMesh) -> Result<(), MeshError> {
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
    let mut order: Vec<usize> = (0..boxes.len()).collect();
    order.sort_by(|&i, &j| boxes[i].0.x.total_cmp(&boxes[j].0.x).then(i.cmp(&j)));

    let mut first: Option<(usize, usize, f64)> = None;
    for (oi, &i) in order.iter().enumerate() {
        for &j in &order[oi + 1..] {
            if boxes[j].0.x > boxes[i].1.x + eps {
                break;
            }
            let overlap = (1..3).all(|k| {
                boxes[j].0[k] <= boxes[i].1[k] + eps && boxes[i].0[k] <= boxes[j].1[k] + eps
            });
            let (ti, tj) = (mesh.triangles[i], mesh.triangles[j]);
            if !overlap || ti.iter().any(|v| tj.contains(v)) {
                continue;
            }
            let distance = triangle_triangle(&corners[i], &corners[j]);
            let pair = (i.min(j), i.max(j), distance);
            if distance <= eps && first.is_none_or(|f| (pair.0, pair.1) < (f.0, f.1)) {
                first = Some(pair);
            }
        }
    }
    match first {
        None => Ok(()),
        Some((i, j, distance)) => Err(mesh.error(
            MeshErrorKind::SelfTouching,
            mesh.line(i),
            format!(
                "{} and {} intersect or touch (distance {}) though they share no vertex",
                mesh.face_name(i, false),
                mesh.face_name(j, true),
                mm(distance)
            ),
        )),
    }
}
