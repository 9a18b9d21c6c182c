//! Outward orientation: a consistently oriented closed mesh whose signed volume is
//! negative has every face pointing inward, and is flipped.

use super::tri_mesh::TriMesh;

/// The signed volume enclosed by the triangles (positive when they face outward).
pub(crate) fn signed_volume(mesh: &TriMesh) -> f64 {
    // Relative to a vertex of the mesh, to keep the terms small.
    let Some(origin) = mesh.vertices.first() else {
        return 0.0;
    };
    mesh.triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| mesh.vertices[v] - origin);
            a.dot(&b.cross(&c)) / 6.0
        })
        .sum()
}

/// Flips every triangle if the mesh is inside out; returns whether it did.
pub(crate) fn orient_outward(mesh: &mut TriMesh) -> bool {
    if signed_volume(mesh) >= 0.0 {
        return false;
    }
    for t in &mut mesh.triangles {
        t.swap(1, 2);
    }
    true
}
