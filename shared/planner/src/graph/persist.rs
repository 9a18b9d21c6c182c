//! The grasp set and graph as a versioned binary artifact (see [`crate::artifact`]),
//! keyed by the part, the gripper and the algorithm version. A stale or corrupt file
//! is reported as such and the caller rebuilds: it is never trusted.
//!
//! Sections: `grasps` (the graph's grasps, postcard), `offsets` and `targets` (the CSR).
//! Nodes, layers and the regions (maximal ICS) are re-derived from the grasps: both are
//! deterministic, and computing the regions again is faster than decoding them (they
//! are most of the bytes; BENCHMARKS.md, "3. The manipulation graph"). The loaded CSR is
//! checked against the node count.

use super::ManipulationGraph;
use super::csr::Csr;
use super::nodes::NodeSet;
use crate::artifact::{
    ArtifactError, ArtifactFile, ArtifactKey, hash_bytes, u32s_to_bytes, write_artifact,
};
use crate::grasp::Grasp;
use crate::gripper::Gripper;
use crate::prepared::PreparedPart;
use pingrip_geometry::Part;
use std::path::Path;

/// Bumped whenever the planner's output for the same inputs, or the encoding of its
/// grasps in the artifact, may change (6: the infeasibility reason became a value).
pub const ALGORITHM_VERSION: u32 = 6;

/// The key of a part + gripper (+ `--paper`) graph.
pub fn artifact_key(part: &Part, gripper: &Gripper, paper: bool) -> ArtifactKey {
    let mut bytes = Vec::with_capacity(part.vertices.len() * 24 + part.triangles.len() * 24);
    for v in &part.vertices {
        for c in v.coords.iter() {
            bytes.extend_from_slice(&c.to_le_bytes());
        }
    }
    for t in &part.triangles {
        for i in t {
            bytes.extend_from_slice(&(*i as u64).to_le_bytes());
        }
    }
    ArtifactKey {
        part_hash: hash_bytes(&bytes),
        gripper_hash: gripper.stable_hash() ^ u64::from(paper),
        algorithm_version: ALGORITHM_VERSION,
    }
}

/// Writes the graph (atomically); [`load`] reads it back for the same key.
///
/// ```
/// use pingrip_planner::{Budget, EnumerateOptions, Gripper, PreparedPart, build_graph, enumerate, persist};
/// use pingrip_geometry::mesh::{LoadOptions, load_part};
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../deploy/parts/tetrahedron.obj");
/// let part = load_part(path.as_ref(), &LoadOptions::default()).unwrap();
/// let gripper = Gripper { grid: 4, ..Gripper::default() };
/// let prep = PreparedPart::new(&part, &gripper);
/// let set = enumerate(&prep, &gripper, &EnumerateOptions::default());
/// let graph = build_graph(&prep, set, &gripper, Budget::UNLIMITED).unwrap();
/// let key = persist::artifact_key(&part, &gripper, false);
/// let file = std::env::temp_dir().join(format!("pingrip-doc-{}.graph", std::process::id()));
/// persist::save(&graph, &file, &key).unwrap();
/// let back = persist::load(&file, &key, &prep, &gripper).unwrap();
/// assert_eq!((back.grasps, back.edges), (graph.grasps, graph.edges));
/// std::fs::remove_file(&file).unwrap();
/// ```
pub fn save(
    graph: &ManipulationGraph,
    path: &Path,
    key: &ArtifactKey,
) -> Result<(), ArtifactError> {
    let encode = |name: &str, r: Result<Vec<u8>, postcard::Error>| {
        r.map_err(|e| ArtifactError::Corrupt {
            path: path.to_path_buf(),
            section: format!("{name} (encoding: {e})"),
        })
    };
    let grasps = encode("grasps", postcard::to_stdvec(&graph.grasps))?;
    let (offsets, targets) = graph.edges.as_parts();
    write_artifact(
        path,
        key,
        &[
            ("grasps", &grasps),
            ("offsets", &u32s_to_bytes(offsets)),
            ("targets", &u32s_to_bytes(targets)),
        ],
    )
}

/// Reads a graph written by [`save`] for the same key.
pub fn load(
    path: &Path,
    key: &ArtifactKey,
    prep: &PreparedPart,
    gripper: &Gripper,
) -> Result<ManipulationGraph, ArtifactError> {
    let mut file = ArtifactFile::open(path, key)?;
    let corrupt = |section: String| ArtifactError::Corrupt {
        path: path.to_path_buf(),
        section,
    };
    let grasps_bytes = file.read_bytes("grasps")?;
    let grasps: Vec<Grasp> =
        postcard::from_bytes(&grasps_bytes).map_err(|e| corrupt(format!("grasps ({e})")))?;
    // The regions are computed from the grasps' faces: every face must be a pin face of
    // the grasp's bottom on this part (a valid checksum does not make a file sensible).
    let fits = |g: &Grasp| {
        prep.bottoms.get(g.bottom as usize).is_some_and(|b| {
            g.pins
                .iter()
                .all(|p| b.pin_faces.iter().any(|f| f.face as u32 == p.face))
        })
    };
    if !grasps.iter().all(fits) {
        return Err(corrupt("grasps (do not match the part)".into()));
    }
    // The regions (parallel) while the CSR is read and checked and the nodes laid out.
    let (regions, rest) = rayon::join(
        || super::nodes::regions(prep, &grasps, gripper.step()),
        || -> Result<(Csr, NodeSet), ArtifactError> {
            let offsets = file.read_u32s("offsets")?;
            let targets = file.read_u32s("targets")?;
            let edges = Csr::from_parts(offsets, targets)
                .map_err(|e| corrupt(format!("offsets/targets ({e})")))?;
            Ok((edges, NodeSet::new(&grasps, gripper.grid)))
        },
    );
    let (edges, nodes) = rest?;
    if edges.num_nodes() as usize != nodes.nodes.len() {
        return Err(corrupt("offsets (do not match the grasps)".into()));
    }
    Ok(ManipulationGraph {
        grasps,
        regions,
        nodes,
        edges,
        times: Default::default(),
    })
}

/// Where a graph came from.
#[derive(Debug, Clone, PartialEq)]
pub enum Provenance {
    /// Read from the artifact.
    Loaded,
    /// Built, because the artifact was missing, stale or corrupt (the reason).
    Built(String),
}
