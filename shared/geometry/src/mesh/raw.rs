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

    /// Merges vertices with exactly equal positions (`-0.0 == 0.0`), keeping the first.
    pub fn merge_duplicate_vertices(&mut self) {
        let mut first: HashMap<[u64; 3], usize> = HashMap::new();
        let mut remap = Vec::with_capacity(self.vertices.len());
        let mut vertices = Vec::new();
        let mut lines = Vec::new();
        let mut labels = Vec::new();
        for (i, p) in self.vertices.iter().enumerate() {
            // Adding 0.0 turns -0.0 into 0.0 so that the bit patterns agree.
            let key = [
                (p.x + 0.0).to_bits(),
                (p.y + 0.0).to_bits(),
                (p.z + 0.0).to_bits(),
            ];
            let j = *first.entry(key).or_insert_with(|| {
                vertices.push(*p);
                lines.push(self.vertex_lines[i]);
                labels.push(self.source_index[i]);
                vertices.len() - 1
            });
            remap.push(j);
        }
        for poly in &mut self.polygons {
            for v in poly.iter_mut() {
                *v = remap[*v];
            }
        }
        self.vertices = vertices;
        self.vertex_lines = lines;
        self.source_index = labels;
    }
}
