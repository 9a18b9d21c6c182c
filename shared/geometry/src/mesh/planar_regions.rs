//! Planar regions: coplanar adjacent triangles merged, grown from each region's first
//! triangle (in file order) and tested against one plane (that triangle's, or the largest
//! one's) so that a slowly curving surface never chains into one region.

use nalgebra::Vector3;

use super::plane::{Plane, area_vector};
use super::topology::Adjacency;
use super::tri_mesh::TriMesh;

/// A maximal set of edge-connected coplanar triangles.
#[derive(Debug, Clone)]
pub(crate) struct Region {
    /// Its triangles, ascending.
    pub triangles: Vec<usize>,
    /// Outward unit normal (area-weighted mean of its triangles').
    pub normal: Vector3<f64>,
}

/// The planar regions in the order of their first triangle, and the region of each
/// triangle.
///
/// A region is grown twice: first in the plane of its first triangle, then in the plane of
/// the largest triangle found or next to the first one, if the first triangle lies in
/// that plane too. A small first
/// triangle (a piece left by a T-junction, a repaired sliver's neighbour, a corner moved
/// by welding) has a normal that may be off by far more than the tolerance over the
/// width of the face; the largest one's is the best estimate of the face's plane.
pub(crate) fn planar_regions(mesh: &TriMesh, adjacency: &Adjacency) -> (Vec<Region>, Vec<usize>) {
    let n = mesh.triangles.len();
    let unit_normals: Vec<Vector3<f64>> = mesh
        .triangles
        .iter()
        .map(|&t| area_vector(&mesh.vertices, t).normalize())
        .collect();
    let area = |t: usize| area_vector(&mesh.vertices, mesh.triangles[t]).norm();
    let plane_of = |t: usize| Plane::through(unit_normals[t], &mesh.vertices[mesh.triangles[t][0]]);
    let mut region_of = vec![usize::MAX; n];
    // The pass in which a triangle was last visited (0: never), so that a trial growth
    // needs no clearing.
    let mut visited = vec![0usize; n];
    let mut pass = 0;
    let mut regions = Vec::new();
    for seed in 0..n {
        if region_of[seed] != usize::MAX {
            continue;
        }
        pass += 1;
        let mut members = grow(
            mesh,
            adjacency,
            &unit_normals,
            &region_of,
            &mut visited,
            pass,
            seed,
            &plane_of(seed),
        );
        // A neighbour in whose plane the seed lies is a candidate too: a small seed's own
        // plane may hold none of its neighbours.
        let seed_corners = mesh.triangles[seed].map(|v| mesh.vertices[v]);
        let neighbours = adjacency.across[seed].into_iter().filter(|&u| {
            region_of[u] == usize::MAX
                && plane_of(u).holds(&mesh.tol, &unit_normals[seed], &seed_corners)
        });
        let largest = members
            .iter()
            .copied()
            .chain(neighbours)
            .max_by(|&a, &b| area(a).total_cmp(&area(b)).then(b.cmp(&a)))
            .unwrap_or(seed);
        if largest != seed {
            let plane = plane_of(largest);
            if plane.holds(&mesh.tol, &unit_normals[seed], &seed_corners) {
                pass += 1;
                members = grow(
                    mesh,
                    adjacency,
                    &unit_normals,
                    &region_of,
                    &mut visited,
                    pass,
                    seed,
                    &plane,
                );
            }
        }
        let id = regions.len();
        for &t in &members {
            region_of[t] = id;
        }
        members.sort_unstable();
        let sum: Vector3<f64> = members
            .iter()
            .map(|&t| area_vector(&mesh.vertices, mesh.triangles[t]))
            .sum();
        regions.push(Region {
            triangles: members,
            normal: sum.normalize(),
        });
    }
    (regions, region_of)
}

/// The triangles not yet in a region reached from `seed` across edges through triangles
/// lying in `plane` (the seed included), marking them with `pass`.
#[allow(clippy::too_many_arguments)]
fn grow(
    mesh: &TriMesh,
    adjacency: &Adjacency,
    unit_normals: &[Vector3<f64>],
    region_of: &[usize],
    visited: &mut [usize],
    pass: usize,
    seed: usize,
    plane: &Plane,
) -> Vec<usize> {
    visited[seed] = pass;
    let mut members = vec![seed];
    let mut stack = vec![seed];
    while let Some(t) = stack.pop() {
        for &u in &adjacency.across[t] {
            if visited[u] == pass || region_of[u] != usize::MAX {
                continue;
            }
            let corners = mesh.triangles[u].map(|v| mesh.vertices[v]);
            if plane.holds(&mesh.tol, &unit_normals[u], &corners) {
                visited[u] = pass;
                members.push(u);
                stack.push(u);
            }
        }
    }
    members
}
