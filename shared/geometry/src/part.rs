//! The validated part: planar convex faces, hull facets and what loading did.

use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

/// A validated, closed, consistently outward-oriented polyhedral part, in millimetres,
/// in the frame of the mesh file.
#[derive(Debug, Clone)]
pub struct Part {
    /// Name used in messages (usually the file name).
    pub name: String,
    /// Vertex positions in mm (after unit conversion), mesh frame.
    pub vertices: Vec<Point3<f64>>,
    /// The validated triangles, every one oriented counter-clockwise seen from outside.
    pub triangles: Vec<[usize; 3]>,
    /// Convex planar faces (contact regions): coplanar adjacent triangles merged, then a
    /// non-convex planar face split into convex pieces.
    pub faces: Vec<Face>,
    /// Facets of the convex hull of the vertices (the possible bottom supports).
    pub hull: Vec<HullFacet>,
    /// What loading found and did.
    pub report: LoadReport,
}

/// One convex planar face of the part (a possible pin contact region).
#[derive(Debug, Clone, PartialEq)]
pub struct Face {
    /// Vertex indices into [`Part::vertices`], counter-clockwise seen from outside, no
    /// repeated and no collinear consecutive vertices.
    pub vertices: Vec<usize>,
    /// Outward unit normal.
    pub normal: Vector3<f64>,
    /// Index of the merged planar face this convex piece comes from (pieces of one
    /// non-convex planar face share it).
    pub planar_face: usize,
}

/// The kind of contact a hull facet makes with the bottom plate (the paper's three cases).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SupportKind {
    /// The facet is one face of the part.
    Face,
    /// The facet is not a face but contains at least one edge of the part.
    EdgeVertex,
    /// The facet touches the part only at isolated vertices.
    ThreeVertex,
}

impl SupportKind {
    /// The name used in JSON and tables.
    pub fn as_str(self) -> &'static str {
        match self {
            SupportKind::Face => "face",
            SupportKind::EdgeVertex => "edge_vertex",
            SupportKind::ThreeVertex => "three_vertex",
        }
    }
}

/// A facet of the convex hull of the part's vertices: a plane the part can rest on.
#[derive(Debug, Clone, PartialEq)]
pub struct HullFacet {
    /// Vertex indices into [`Part::vertices`] of the facet polygon (the convex hull of the
    /// part's vertices lying in the facet plane), counter-clockwise seen from outside.
    pub vertices: Vec<usize>,
    /// Outward unit normal.
    pub normal: Vector3<f64>,
    /// Face, edge-and-vertex or three-vertex contact.
    pub kind: SupportKind,
}

/// What loading a mesh found and did, for the operator.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LoadReport {
    /// Triangles of the validated part (polygons in the file are triangulated first;
    /// after the repairs of [`Self::repairs`]).
    pub triangles_in: usize,
    /// Planar faces after merging coplanar adjacent triangles.
    pub planar_faces: usize,
    /// Convex faces after splitting non-convex planar faces (equals `faces.len()`).
    pub convex_faces: usize,
    /// True when every triangle was inward-facing and the mesh was flipped.
    pub inverted_fixed: bool,
    /// What was repaired, counted.
    pub repairs: Repairs,
    /// Human-readable notes (each already names the file), one per repair made and per
    /// remark (several shells).
    pub notes: Vec<String>,
    /// The notes that are not repairs (the repairs are counted in [`Self::repairs`]).
    pub remarks: Vec<String>,
}

/// The repairs loading made, counted (all zero for a clean mesh).
///
/// Under [`crate::mesh::LoadOptions::strict`] only `vertices_merged`, `unused_vertices`
/// and `inverted_fixed` can be non-zero.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Repairs {
    /// The weld length used, in mm (0 under strict: only equal positions merge).
    pub weld_mm: f64,
    /// The length below which a triangle height counts as zero, in mm (the coplanarity
    /// tolerance times the bounding-box diagonal).
    pub length_tolerance_mm: f64,
    /// Vertex copies at exactly the position of an earlier vertex, merged into it.
    pub vertices_merged: usize,
    /// Vertex copies within `weld_mm` of another vertex (but not at its position), welded
    /// into the first of them in file order.
    pub vertices_welded: usize,
    /// Faces that merging or welding reduced to an edge or a point, dropped.
    pub degenerate_dropped: usize,
    /// Zero-area slivers removed by collapsing their short edge (two vertices merged).
    pub slivers_collapsed: usize,
    /// Zero-area slivers removed by flipping their long edge (the neighbour across it
    /// split at the sliver's third vertex).
    pub slivers_flipped: usize,
    /// Zero-area triangles dropped outright (the surface was closed without them).
    pub slivers_removed: usize,
    /// Vertices used by no face, ignored.
    pub unused_vertices: usize,
    /// True when every triangle pointed inward and the mesh was flipped.
    pub inverted_fixed: bool,
}

impl Repairs {
    /// Whether anything was repaired.
    ///
    /// ```
    /// assert!(!pingrip_geometry::Repairs::default().any());
    /// ```
    pub fn any(&self) -> bool {
        self.vertices_merged
            + self.vertices_welded
            + self.degenerate_dropped
            + self.slivers()
            + self.unused_vertices
            > 0
            || self.inverted_fixed
    }

    /// Zero-area slivers removed in any way.
    pub fn slivers(&self) -> usize {
        self.slivers_collapsed + self.slivers_flipped + self.slivers_removed
    }
}
