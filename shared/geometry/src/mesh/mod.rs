//! Mesh input: OBJ, OFF, PLY (ASCII and binary), STL (ASCII and binary) into a validated
//! [`crate::Part`].
//!
//! Loading reads the file ([`MeshFormat`] from its extension), converts to mm
//! ([`Unit`]) and merges vertices with equal positions. Unless
//! [`LoadOptions::strict`], it then welds vertices closer than the weld length
//! ([`LoadOptions::weld_length`]) and drops the faces that this reduces to an edge or a
//! point. It triangulates polygons (a fan, or ear clipping for a non-convex polygon)
//! and checks, each failure a [`MeshErrorKind`]: parse errors and non-finite
//! coordinates, an empty mesh, a face naming one vertex twice, zero-area faces (which,
//! unless strict, are first removed where the surface stays closed: dropped, or their
//! short edge collapsed, or their long edge flipped), then edge by edge in file order an
//! open surface, a non-manifold edge or inconsistent orientation, then non-manifold
//! vertices, then triangles sharing no vertex that cross (or, under strict, touch). A
//! mesh whose faces all point inward is flipped. Every repair is counted in
//! [`crate::Repairs`] and noted in [`crate::LoadReport`]. Coplanar
//! adjacent triangles are merged into planar faces, non-convex ones split into convex
//! pieces ([`crate::Face`]), and the facets of the convex hull are classified as bottom
//! supports ([`crate::HullFacet`]).
//!
//! ```
//! use pingrip_geometry::mesh::{parse_part, LoadOptions, MeshFormat};
//! use pingrip_geometry::SupportKind;
//! let tetra = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";
//! let part = parse_part("tetra.obj", tetra.as_bytes(), MeshFormat::Obj, &LoadOptions::default())?;
//! assert_eq!(part.faces.len(), 4);
//! assert!(part.hull.iter().all(|h| h.kind == SupportKind::Face));
//! # Ok::<(), pingrip_geometry::mesh::MeshError>(())
//! ```

mod convex_split;
mod distance_triangle_triangle;
mod error;
mod hull;
mod hull_facets;
mod options;
mod orientation;
mod parse_obj;
mod parse_off;
mod parse_ply;
mod parse_stl;
mod planar_regions;
mod plane;
mod raw;
mod repair;
mod self_touch;
mod slivers;
mod support_kind;
mod text;
mod topology;
mod tri_mesh;
mod triangle_crossing;
mod triangulate;
mod weld;

use std::path::Path;

use nalgebra::Point3;

pub use error::{MeshError, MeshErrorKind};
pub use hull::convex_hull;
pub use options::{LoadOptions, MeshFormat, ParseUnitError, Unit};

use crate::part::{Face, LoadReport, Part};
use raw::{Origin, RawMesh};

/// Reads and validates the mesh file at `path`, its format taken from the extension.
/// Messages name the file by its file name.
pub fn load_part(path: &Path, opts: &LoadOptions) -> Result<Part, MeshError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string());
    let format = MeshFormat::from_path(path)?;
    let bytes = std::fs::read(path).map_err(|e| MeshError::io(&name, e))?;
    parse_part(&name, &bytes, format, opts)
}

/// Parses and validates a mesh held in memory; `name` is used in messages.
pub fn parse_part(
    name: &str,
    bytes: &[u8],
    format: MeshFormat,
    opts: &LoadOptions,
) -> Result<Part, MeshError> {
    let mut raw = match format {
        MeshFormat::Obj => parse_obj::parse_obj(name, &String::from_utf8_lossy(bytes))?,
        MeshFormat::Off => parse_off::parse_off(name, &String::from_utf8_lossy(bytes))?,
        MeshFormat::Stl => parse_stl::parse_stl(name, bytes)?,
        MeshFormat::Ply => parse_ply::parse_ply(name, bytes)?,
    };
    let scale = opts.unit.to_mm();
    for p in &mut raw.vertices {
        *p *= scale;
    }
    build_part(name, raw, opts)
}

/// Validates a triangle mesh given in memory, vertices already in mm (`opts.unit` is not
/// applied). Triangle `i` is called "face i+1" in messages, vertices keep their 0-based
/// numbers.
///
/// ```
/// use nalgebra::Point3;
/// use pingrip_geometry::mesh::{part_from_triangles, LoadOptions};
/// let v = vec![
///     Point3::new(0.0, 0.0, 0.0),
///     Point3::new(10.0, 0.0, 0.0),
///     Point3::new(0.0, 10.0, 0.0),
///     Point3::new(0.0, 0.0, 10.0),
/// ];
/// let t = vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]];
/// let part = part_from_triangles("tetra", v, t, &LoadOptions::default()).unwrap();
/// assert_eq!(part.hull.len(), 4);
/// ```
pub fn part_from_triangles(
    name: &str,
    vertices: Vec<Point3<f64>>,
    triangles: Vec<[usize; 3]>,
    opts: &LoadOptions,
) -> Result<Part, MeshError> {
    let mut raw = RawMesh::new(Some(0));
    for (i, p) in vertices.iter().enumerate() {
        raw.push_vertex(name, None, &format!("vertex {i}"), [p.x, p.y, p.z])?;
    }
    for (i, t) in triangles.iter().enumerate() {
        if let Some(v) = t.iter().find(|&&v| v >= vertices.len()) {
            return Err(MeshError::new(
                MeshErrorKind::Parse,
                name,
                None,
                format!(
                    "face {}: vertex index {v} out of range ({} vertices)",
                    i + 1,
                    vertices.len()
                ),
            ));
        }
        raw.polygons.push(t.to_vec());
        raw.origins.push(Origin {
            line: None,
            face: i + 1,
        });
    }
    build_part(name, raw, opts)
}

/// Repairs, validation, orientation, planar faces and hull facets of a mesh read in mm.
fn build_part(name: &str, raw: RawMesh, opts: &LoadOptions) -> Result<Part, MeshError> {
    let (mut mesh, mut repairs) = repair::repaired_mesh(name, raw, opts)?;
    let mut adjacency = topology::check_topology(&mesh)?;
    self_touch::check_self_touch(&mesh, opts.strict)?;
    let inverted_fixed = orientation::orient_outward(&mut mesh);
    if inverted_fixed {
        adjacency = topology::check_topology(&mesh)?;
    }
    repairs.inverted_fixed = inverted_fixed;
    let mut remarks = Vec::new();
    let shells = topology::shell_count(&adjacency);
    if shells > 1 {
        remarks.push(format!("{name}: the mesh has {shells} separate shells"));
    }
    let mut notes = repair::notes(name, &repairs);
    notes.extend(remarks.iter().cloned());

    let (regions, region_of) = planar_regions::planar_regions(&mesh, &adjacency);
    let mut faces = Vec::new();
    for (id, region) in regions.iter().enumerate() {
        for vertices in convex_split::convex_pieces(&mesh, &adjacency, &regions, &region_of, id) {
            faces.push(Face {
                vertices,
                normal: region.normal,
                planar_face: id,
            });
        }
    }
    let hull = hull_facets::hull_facets(&mesh, &adjacency, &region_of, &faces);
    let report = LoadReport {
        triangles_in: mesh.triangles.len(),
        planar_faces: regions.len(),
        convex_faces: faces.len(),
        inverted_fixed,
        repairs,
        notes,
        remarks,
    };
    Ok(Part {
        name: name.to_owned(),
        vertices: mesh.vertices,
        triangles: mesh.triangles,
        faces,
        hull,
        report,
    })
}
