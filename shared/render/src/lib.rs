//! Pictures of a grasp that a cell engineer can check it by: a top view of the plate
//! (grid, the three pins with their extensions, the part's outline at its pose, the
//! contact points, the bottom's support polygon and the centre of pressure) beside a side
//! view (both plates, the pins at their lengths, the part's silhouette).
//!
//! [`GraspScene`] computes what is drawn, in millimetres on the plate, from the planner's
//! numbers alone; [`grasp_svg`] draws it (every element carries its numbers as `data-`
//! attributes, so a test can read them back), [`plan_frames`] draws each step of a
//! manipulation plan, [`ics_svg`] a grasp's inescapable region, and [`svg_to_png`]
//! rasterises an SVG.

mod animate;
mod glb;
mod gltf_ics;
mod gltf_plan;
mod ics_svg;
mod plan_frames;
mod png;
mod scene;
mod svg_grasp;

pub use animate::animated_svg;
pub use gltf_ics::{RING, RINGS, ics_glb, ics_surface};
pub use gltf_plan::{node_mesh, plan_glb};
pub use ics_svg::{SLICES, ics_svg, slice, slice_thetas};
pub use plan_frames::{node_scene, plan_frames};
pub use png::{RenderError, png_colours, svg_to_png};
pub use scene::{GraspScene, PinView};
pub use svg_grasp::{PANEL_MARGIN, grasp_svg};
