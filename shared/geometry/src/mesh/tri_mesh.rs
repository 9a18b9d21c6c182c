//! The triangle mesh under validation: fan-triangulated polygons, unused vertices dropped,
//! and what is needed to name a face, a vertex or a line in an error.

use nalgebra::Point3;

use super::error::{MeshError, MeshErrorKind, mm};
use super::plane::Tolerance;
use super::raw::{Origin, RawMesh};
use super::triangulate::{triangle_height, triangulate};

/// A triangle mesh in mm with the provenance of every triangle and vertex.
#[derive(Debug, Clone)]
pub(crate) struct TriMesh {
    /// File (or part) name for messages.
    pub file: String,
    /// Vertex positions (mm), every one used by a triangle.
    pub vertices: Vec<Point3<f64>>,
    /// Triangles (vertex indices).
    pub triangles: Vec<[usize; 3]>,
    /// Where each triangle came from.
    pub origins: Vec<Origin>,
    /// Tolerances of this load.
    pub tol: Tolerance,
    /// Line of each vertex in the file, where there is one.
    vertex_lines: Vec<Option<usize>>,
    /// Number of each vertex in the file's own numbering.
    vertex_numbers: Vec<Option<usize>>,
}

impl TriMesh {
    /// Triangulates the polygons of `raw` (already in mm and with merged vertices),
    /// rejecting polygons with a repeated vertex. A triangle of zero area (height at most
    /// the length tolerance) is refused when `refuse_slivers`, else kept and listed in the
    /// second result, for the sliver repair. Unused vertices are kept (see
    /// [`Self::drop_unused_vertices`]).
    pub fn from_raw(
        file: &str,
        raw: RawMesh,
        relative_tol: f64,
        refuse_slivers: bool,
    ) -> Result<(Self, Vec<usize>), MeshError> {
        let diagonal = Tolerance::diagonal(&raw.vertices);
        // A negative or non-finite tolerance means none.
        let relative = if relative_tol.is_finite() {
            relative_tol.max(0.0)
        } else {
            0.0
        };
        let tol = Tolerance::new(relative, diagonal);
        let vertex_numbers = raw
            .source_index
            .iter()
            .map(|&i| raw.first_index.map(|base| i + base))
            .collect();
        let mut mesh = TriMesh {
            file: file.to_owned(),
            vertices: raw.vertices,
            triangles: Vec::new(),
            origins: Vec::new(),
            tol,
            vertex_lines: raw.vertex_lines,
            vertex_numbers,
        };
        if raw.polygons.is_empty() {
            return Err(mesh.error(MeshErrorKind::Empty, None, "the mesh has no faces"));
        }
        let mut slivers = Vec::new();
        for (polygon, origin) in raw.polygons.iter().zip(&raw.origins) {
            if let Some(v) = repeated(polygon) {
                return Err(mesh.error(
                    MeshErrorKind::DegenerateFace,
                    origin.line,
                    format!(
                        "face {} has a repeated vertex ({})",
                        origin.face,
                        mesh.vertex_name(v)
                    ),
                ));
            }
            for t in triangulate(&mesh.vertices, polygon, tol.length) {
                if mesh.height(t) <= tol.length {
                    if refuse_slivers {
                        return Err(mesh.zero_area_error(t, *origin));
                    }
                    slivers.push(mesh.triangles.len());
                }
                mesh.triangles.push(t);
                mesh.origins.push(*origin);
            }
        }
        Ok((mesh, slivers))
    }

    /// "face N has zero area (height h)" for triangle `t` of the face at `origin`.
    pub fn zero_area_error(&self, t: [usize; 3], origin: Origin) -> MeshError {
        self.error(
            MeshErrorKind::DegenerateFace,
            origin.line,
            format!(
                "face {} has zero area (height {})",
                origin.face,
                mm(self.height(t))
            ),
        )
    }

    /// The smallest height of triangle `t`.
    pub fn height(&self, t: [usize; 3]) -> f64 {
        triangle_height(&self.vertices, t)
    }

    /// Removes vertices used by no triangle, renumbering the triangles; returns how many.
    pub fn drop_unused_vertices(&mut self) -> usize {
        let mut new_index = vec![usize::MAX; self.vertices.len()];
        for t in &self.triangles {
            for &v in t {
                new_index[v] = 0;
            }
        }
        let mut next = 0;
        for slot in new_index.iter_mut().filter(|s| **s == 0) {
            *slot = next;
            next += 1;
        }
        let dropped = self.vertices.len() - next;
        if dropped > 0 {
            self.vertices = filter_vec(&self.vertices, &new_index);
            self.vertex_lines = filter_vec(&self.vertex_lines, &new_index);
            self.vertex_numbers = filter_vec(&self.vertex_numbers, &new_index);
            for t in &mut self.triangles {
                *t = t.map(|v| new_index[v]);
            }
        }
        dropped
    }

    /// An error about this mesh.
    pub fn error(
        &self,
        kind: MeshErrorKind,
        line: Option<usize>,
        message: impl Into<String>,
    ) -> MeshError {
        MeshError::new(kind, &self.file, line, message)
    }

    /// The line of triangle `t`.
    pub fn line(&self, t: usize) -> Option<usize> {
        self.origins[t].line
    }

    /// "face N" (with "line L" if `with_line`) for triangle `t`, N the file's face number.
    pub fn face_name(&self, t: usize, with_line: bool) -> String {
        let origin = self.origins[t];
        match origin.line {
            Some(line) if with_line => format!("face {} (line {line})", origin.face),
            _ => format!("face {}", origin.face),
        }
    }

    /// A vertex as the file numbers it, with its position: "vertex 3 (1, 2, 3)".
    pub fn vertex_name(&self, v: usize) -> String {
        let p = self.vertices[v];
        match self.vertex_numbers[v] {
            Some(n) => format!("vertex {n} ({}, {}, {})", p.x, p.y, p.z),
            None => format!("vertex ({}, {}, {})", p.x, p.y, p.z),
        }
    }

    /// The line of vertex `v`, where there is one.
    pub fn vertex_line(&self, v: usize) -> Option<usize> {
        self.vertex_lines[v]
    }
}

/// The elements of `v` whose `new_index` is not `usize::MAX`, in order.
fn filter_vec<T: Clone>(v: &[T], new_index: &[usize]) -> Vec<T> {
    v.iter()
        .zip(new_index)
        .filter(|(_, n)| **n != usize::MAX)
        .map(|(x, _)| x.clone())
        .collect()
}

/// A vertex that appears twice in `polygon`.
fn repeated(polygon: &[usize]) -> Option<usize> {
    polygon
        .iter()
        .enumerate()
        .find(|(i, v)| polygon[..*i].contains(v))
        .map(|(_, &v)| v)
}
