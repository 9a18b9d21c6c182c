//! The repairs made before validation, and how the report tells them: equal positions
//! merged, vertices welded within the weld length, faces that collapsed by it dropped,
//! zero-area slivers removed, unused vertices dropped. Under strict loading only the
//! first and the last are made.

use super::error::{MeshError, mm};
use super::options::LoadOptions;
use super::plane::Tolerance;
use super::raw::RawMesh;
use super::tri_mesh::TriMesh;
use super::{slivers, topology, weld};
use crate::part::Repairs;

/// The triangle mesh of `raw` (in mm) after the repairs `opts` allows, and what they did
/// (`inverted_fixed` is left to the caller).
pub(crate) fn repaired_mesh(
    name: &str,
    mut raw: RawMesh,
    opts: &LoadOptions,
) -> Result<(TriMesh, Repairs), MeshError> {
    // A face that names one vertex twice in the file is malformed, whatever the mode.
    let literal = raw.literal_repeats();
    let mut repairs = Repairs {
        vertices_merged: raw.merge_duplicate_vertices(),
        weld_mm: opts.weld_length(Tolerance::diagonal(&raw.vertices)),
        ..Repairs::default()
    };
    if !opts.strict {
        repairs.vertices_welded = weld::weld_vertices(&mut raw, repairs.weld_mm);
        repairs.degenerate_dropped = raw.clean_polygons(&literal);
    }
    let (mut mesh, slivers) = TriMesh::from_raw(name, raw, opts.coplanar_tolerance, opts.strict)?;
    repairs.length_tolerance_mm = mesh.tol.length;
    repairs.unused_vertices = mesh.drop_unused_vertices();
    let Some(&first) = slivers.first() else {
        return Ok((mesh, repairs));
    };
    let before = mesh.clone();
    let fixed = slivers::repair_slivers(&mut mesh, &slivers)?;
    mesh.drop_unused_vertices();
    if let Err(after) = topology::check_topology(&mesh) {
        // Each step keeps what it touches sound, so this is a belt and braces: a surface
        // that was sound with its slivers and is not without them keeps them, refused.
        return Err(match topology::check_topology(&before) {
            Ok(_) => before.zero_area_error(before.triangles[first], before.origins[first]),
            Err(_) => after,
        });
    }
    repairs.slivers_collapsed = fixed.collapsed;
    repairs.slivers_flipped = fixed.flipped;
    repairs.slivers_removed = fixed.removed;
    Ok((mesh, repairs))
}

/// One note per kind of repair made, each naming the file.
pub(crate) fn notes(name: &str, r: &Repairs) -> Vec<String> {
    let mut notes = Vec::new();
    if r.vertices_merged > 0 {
        notes.push(format!(
            "{name}: {} vertices at repeated positions merged",
            r.vertices_merged
        ));
    }
    if r.vertices_welded > 0 {
        notes.push(format!(
            "{name}: {} vertices within {} welded",
            r.vertices_welded,
            mm(r.weld_mm)
        ));
    }
    if r.degenerate_dropped > 0 {
        notes.push(format!(
            "{name}: {} faces reduced to an edge or a point by merging dropped",
            r.degenerate_dropped
        ));
    }
    if r.slivers() > 0 {
        notes.push(format!(
            "{name}: {} zero-area slivers (height at most {}) removed: {} by collapsing a \
             short edge, {} by flipping a long edge, {} dropped outright",
            r.slivers(),
            mm(r.length_tolerance_mm),
            r.slivers_collapsed,
            r.slivers_flipped,
            r.slivers_removed
        ));
    }
    if r.unused_vertices > 0 {
        notes.push(format!(
            "{name}: {} vertices used by no face ignored",
            r.unused_vertices
        ));
    }
    if r.inverted_fixed {
        notes.push(format!(
            "{name}: every face pointed inward; orientation flipped"
        ));
    }
    notes
}
