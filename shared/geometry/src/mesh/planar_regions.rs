//! Planar regions: coplanar adjacent triangles merged, grown from each region's first
//! triangle (in file order) and tested against that triangle's plane so that a slowly
//! curving surface never chains into one region.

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
pub(crate) fn planar_regions(mesh: &TriMesh, adjacency: &Adjacency) -> (Vec<Region>, Vec<usize>) {
    let n = mesh.triangles.len();
    let unit_normals: Vec<Vector3<f64>> = mesh
        .triangles
        .iter()
        .map(|&t| area_vector(&mesh.vertices, t).normalize())
        .collect();
    let mut region_of = vec![usize::MAX; n];
    let mut regions = Vec::new();
    for seed in 0..n {
        if region_of[seed] != usize::MAX {
            continue;
        }
        let id = regions.len();
        let plane = Plane::through(unit_normals[seed], &mesh.vertices[mesh.triangles[seed][0]]);
        region_of[seed] = id;
        let mut members = vec![seed];
        let mut stack = vec![seed];
        while let Some(t) = stack.pop() {
            for &u in &adjacency.across[t] {
                let corners = mesh.triangles[u].map(|v| mesh.vertices[v]);
                if region_of[u] == usize::MAX && plane.holds(&mesh.tol, &unit_normals[u], &corners)
                {
                    region_of[u] = id;
                    members.push(u);
                    stack.push(u);
                }
            }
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
