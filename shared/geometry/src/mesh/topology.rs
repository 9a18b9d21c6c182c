//! Closed, manifold, consistently oriented: every edge used by exactly two triangles in
//! opposite directions, and the triangles around every vertex forming one fan.

use std::collections::HashMap;

use super::error::{MeshError, MeshErrorKind};
use super::tri_mesh::TriMesh;

/// Triangle adjacency of a closed manifold mesh: `across[t][k]` is the triangle on the
/// other side of edge `k` of triangle `t`, the edge from corner `k` to corner `k + 1`.
#[derive(Debug, Clone)]
pub(crate) struct Adjacency {
    /// The neighbour across each edge of each triangle.
    pub across: Vec<[usize; 3]>,
}

/// Edge `k` of triangle `t`, as (from, to).
pub(crate) fn edge(t: [usize; 3], k: usize) -> (usize, usize) {
    (t[k], t[(k + 1) % 3])
}

/// Checks that the mesh is closed, manifold and consistently oriented.
pub(crate) fn check_topology(mesh: &TriMesh) -> Result<Adjacency, MeshError> {
    let mut uses: HashMap<(usize, usize), Vec<(usize, usize)>> = HashMap::new();
    for (t, &tri) in mesh.triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = edge(tri, k);
            uses.entry((a.min(b), a.max(b))).or_default().push((t, k));
        }
    }
    let mut across = vec![[usize::MAX; 3]; mesh.triangles.len()];
    for (t, &tri) in mesh.triangles.iter().enumerate() {
        for (k, slot) in across[t].iter_mut().enumerate() {
            let (a, b) = edge(tri, k);
            let users = &uses[&(a.min(b), a.max(b))];
            let edge_name = || {
                format!(
                    "edge between {} and {}",
                    mesh.vertex_name(a),
                    mesh.vertex_name(b)
                )
            };
            match users.as_slice() {
                [_] => {
                    return Err(mesh.error(
                        MeshErrorKind::OpenSurface,
                        mesh.line(t),
                        format!(
                            "{} is used only by {}: the surface is not closed",
                            edge_name(),
                            mesh.face_name(t, false)
                        ),
                    ));
                }
                [(t1, k1), (t2, k2)] => {
                    let (other, other_k) = if *t1 == t && *k1 == k {
                        (*t2, *k2)
                    } else {
                        (*t1, *k1)
                    };
                    if edge(mesh.triangles[other], other_k) == (a, b) {
                        return Err(mesh.error(
                            MeshErrorKind::InconsistentOrientation,
                            mesh.line(t),
                            format!(
                                "{} and {} traverse the {} in the same direction \
                                 (inconsistent orientation)",
                                mesh.face_name(t, false),
                                mesh.face_name(other, true),
                                edge_name()
                            ),
                        ));
                    }
                    *slot = other;
                }
                many => {
                    let faces: Vec<String> =
                        many.iter().map(|&(u, _)| mesh.face_name(u, true)).collect();
                    return Err(mesh.error(
                        MeshErrorKind::NonManifold,
                        mesh.line(t),
                        format!(
                            "{} is shared by {} triangles ({}): non-manifold edge",
                            edge_name(),
                            many.len(),
                            faces.join(", ")
                        ),
                    ));
                }
            }
        }
    }
    let adjacency = Adjacency { across };
    check_vertex_fans(mesh, &adjacency)?;
    Ok(adjacency)
}

/// Checks that the triangles around each vertex are connected through edges at that
/// vertex (one fan, not two cones touching at a point).
fn check_vertex_fans(mesh: &TriMesh, adjacency: &Adjacency) -> Result<(), MeshError> {
    let mut incident = vec![Vec::new(); mesh.vertices.len()];
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for &v in tri {
            incident[v].push(t);
        }
    }
    for (v, around) in incident.iter().enumerate() {
        // Walk across the edges at v, starting from the first triangle.
        let mut seen = vec![around[0]];
        let mut stack = vec![around[0]];
        while let Some(t) = stack.pop() {
            let tri = mesh.triangles[t];
            for k in 0..3 {
                let (a, b) = edge(tri, k);
                let next = adjacency.across[t][k];
                if (a == v || b == v) && !seen.contains(&next) {
                    seen.push(next);
                    stack.push(next);
                }
            }
        }
        if seen.len() < around.len() {
            return Err(mesh.error(
                MeshErrorKind::NonManifold,
                mesh.vertex_line(v),
                format!(
                    "{} joins triangles that form more than one fan (non-manifold vertex)",
                    mesh.vertex_name(v)
                ),
            ));
        }
    }
    Ok(())
}

/// The number of edge-connected components (shells) of the mesh.
pub(crate) fn shell_count(adjacency: &Adjacency) -> usize {
    let n = adjacency.across.len();
    let mut seen = vec![false; n];
    let mut shells = 0;
    for start in 0..n {
        if seen[start] {
            continue;
        }
        shells += 1;
        seen[start] = true;
        let mut stack = vec![start];
        while let Some(t) = stack.pop() {
            for &u in &adjacency.across[t] {
                if !seen[u] {
                    seen[u] = true;
                    stack.push(u);
                }
            }
        }
    }
    shells
}
