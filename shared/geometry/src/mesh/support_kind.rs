//! Classifying a hull facet as a bottom support (the paper's three cases): the facet is a
//! face of the part, holds an edge of the part, or touches it at isolated vertices.

use std::collections::{HashMap, HashSet};

use nalgebra::Vector3;

use super::topology::{Adjacency, edge};
use super::tri_mesh::TriMesh;
use crate::part::{Face, SupportKind};

/// What classification needs to know about the part.
#[derive(Debug)]
pub(crate) struct SupportClassifier {
    /// Planar regions that are one convex face: sorted vertex set → outward normal.
    single_faces: HashMap<Vec<usize>, Vector3<f64>>,
    /// Edges between two different planar regions (not diagonals inside one), `a < b`.
    region_edges: Vec<(usize, usize)>,
}

impl SupportClassifier {
    /// Prepares the classification for a part with these convex faces and regions.
    pub fn new(mesh: &TriMesh, adjacency: &Adjacency, region_of: &[usize], faces: &[Face]) -> Self {
        let mut pieces: HashMap<usize, Vec<&Face>> = HashMap::new();
        for face in faces {
            pieces.entry(face.planar_face).or_default().push(face);
        }
        let single_faces = pieces
            .values()
            .filter(|p| p.len() == 1)
            .map(|p| (sorted(&p[0].vertices), p[0].normal))
            .collect();
        let region_edges = mesh
            .triangles
            .iter()
            .enumerate()
            .flat_map(|(t, &tri)| (0..3).map(move |k| (t, k, edge(tri, k))))
            .filter(|&(t, k, (a, b))| a < b && region_of[t] != region_of[adjacency.across[t][k]])
            .map(|(_, _, e)| e)
            .collect();
        SupportClassifier {
            single_faces,
            region_edges,
        }
    }

    /// The kind of the facet with polygon `vertices` and outward `normal`, `on_plane`
    /// being every vertex of the part in the facet plane.
    pub fn kind(
        &self,
        vertices: &[usize],
        normal: &Vector3<f64>,
        on_plane: &[usize],
    ) -> SupportKind {
        let is_face = self
            .single_faces
            .get(&sorted(vertices))
            .is_some_and(|n| n.dot(normal) > 0.0);
        if is_face {
            return SupportKind::Face;
        }
        let on: HashSet<usize> = on_plane.iter().copied().collect();
        if self
            .region_edges
            .iter()
            .any(|(a, b)| on.contains(a) && on.contains(b))
        {
            SupportKind::EdgeVertex
        } else {
            SupportKind::ThreeVertex
        }
    }
}

/// The indices sorted.
fn sorted(vertices: &[usize]) -> Vec<usize> {
    let mut s = vertices.to_vec();
    s.sort_unstable();
    s
}
