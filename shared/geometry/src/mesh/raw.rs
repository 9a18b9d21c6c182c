//! The mesh as read from a file, before validation: vertices, polygons and where each came
//! from, so that later errors can name the line.

use std::collections::HashMap;

use nalgebra::Point3;

use super::error::{MeshError, MeshErrorKind};

/// Where a polygon of the file came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Origin {
    /// 1-based line of the file, where there is one.
    pub line: Option<usize>,
    /// 1-based number of the face (polygon, STL facet) in the file.
    pub face: usize,
}

/// Vertices and polygons as read, in file units.
#[derive(Debug, Clone, Default)]
pub(crate) struct RawMesh {
    /// Vertex positions.
    pub vertices: Vec<Point3<f64>>,
    /// The line each vertex was read from, where there is one.
    pub vertex_lines: Vec<Option<usize>>,
    /// The 0-based position in the file of each vertex (of its first copy once merged).
    pub source_index: Vec<usize>,
    /// How the file numbers its vertices in messages: `Some(1)` for OBJ, `Some(0)` for
    /// OFF, `None` where vertices have no number (STL).
    pub first_index: Option<usize>,
    /// Polygons (at least 3 vertex indices each, indices checked in range).
    pub polygons: Vec<Vec<usize>>,
    /// Where each polygon came from.
    pub origins: Vec<Origin>,
}

impl RawMesh {
    /// An empty mesh numbering its vertices from `first_index`.
    pub fn new(first_index: Option<usize>) -> Self {
        RawMesh {
            first_index,
            ..RawMesh::default()
        }
    }

    /// Adds a vertex, rejecting NaN or infinite coordinates.
    pub fn push_vertex(
        &mut self,
        file: &str,
        line: Option<usize>,
        what: &str,
        p: [f64; 3],
    ) -> Result<(), MeshError> {
        if let Some(c) = p.iter().find(|c| !c.is_finite()) {
            return Err(MeshError::new(
                MeshErrorKind::NonFinite,
                file,
                line,
                format!("{what} has a non-finite coordinate ({c})"),
            ));
        }
        self.source_index.push(self.vertices.len());
        self.vertices.push(Point3::new(p[0], p[1], p[2]));
        self.vertex_lines.push(line);
        Ok(())
    }

    /// Merges vertices with exactly equal positions (`-0.0 == 0.0`), keeping the first;
    /// returns how many copies were merged.
    pub fn merge_duplicate_vertices(&mut self) -> usize {
        let mut first: HashMap<[u64; 3], usize> = HashMap::new();
        let representative: Vec<usize> = self
            .vertices
            .iter()
            .enumerate()
            .map(|(i, p)| {
                // Adding 0.0 turns -0.0 into 0.0 so that the bit patterns agree.
                let key = [
                    (p.x + 0.0).to_bits(),
                    (p.y + 0.0).to_bits(),
                    (p.z + 0.0).to_bits(),
                ];
                *first.entry(key).or_insert(i)
            })
            .collect();
        self.merge_into(&representative)
    }

    /// Merges every vertex `i` into `representative[i]`, which must be a vertex that is
    /// its own representative and comes no later in the file (`representative[i] <= i`);
    /// the representative keeps its position, line and number. Returns how many vertices
    /// were merged away.
    pub fn merge_into(&mut self, representative: &[usize]) -> usize {
        let mut new_index = vec![usize::MAX; self.vertices.len()];
        let mut vertices = Vec::new();
        let mut lines = Vec::new();
        let mut labels = Vec::new();
        for (i, &r) in representative.iter().enumerate() {
            if r == i {
                new_index[i] = vertices.len();
                vertices.push(self.vertices[i]);
                lines.push(self.vertex_lines[i]);
                labels.push(self.source_index[i]);
            } else {
                new_index[i] = new_index[r];
            }
        }
        for poly in &mut self.polygons {
            for v in poly.iter_mut() {
                *v = new_index[*v];
            }
        }
        let merged = self.vertices.len() - vertices.len();
        self.vertices = vertices;
        self.vertex_lines = lines;
        self.source_index = labels;
        merged
    }

    /// For each polygon, whether the file itself names one vertex twice in it (before any
    /// merging): a malformed face, not a tolerance artefact.
    pub fn literal_repeats(&self) -> Vec<bool> {
        self.polygons
            .iter()
            .map(|poly| poly.iter().enumerate().any(|(i, v)| poly[..i].contains(v)))
            .collect()
    }

    /// Removes the repeated corners that merging gave polygons not flagged in `keep`
    /// (consecutive equal corners, cyclically), then drops the polygons left with fewer
    /// than 3 corners (collapsed to an edge or a point). Returns how many were dropped.
    pub fn clean_polygons(&mut self, keep: &[bool]) -> usize {
        let mut polygons = Vec::with_capacity(self.polygons.len());
        let mut origins = Vec::with_capacity(self.origins.len());
        let mut dropped = 0;
        for ((mut poly, origin), &keep) in self
            .polygons
            .drain(..)
            .zip(self.origins.drain(..))
            .zip(keep)
        {
            if !keep {
                poly.dedup();
                while poly.len() > 1 && poly.first() == poly.last() {
                    poly.pop();
                }
                if poly.len() < 3 {
                    dropped += 1;
                    continue;
                }
            }
            polygons.push(poly);
            origins.push(origin);
        }
        self.polygons = polygons;
        self.origins = origins;
        dropped
    }
}
