//! Geometry types and mesh input for pingrip.
//!
//! - [`part`]: the validated part (convex planar faces, hull facets).
//! - [`mesh`]: reading OBJ, OFF, PLY and STL files into a [`part::Part`], with validation.
//! - [`distance3`]: point, segment and triangle distances in 3-D.
//! - [`polygon`]: 2-D convex polygons (clipping, containment, distances, lattice points).
#![warn(missing_docs)]

pub mod distance3;
pub mod mesh;
pub mod part;
pub mod polygon;

pub use part::{Face, HullFacet, LoadReport, Part, Repairs, SupportKind};
