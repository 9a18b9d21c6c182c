//! Pictures of a grasp that a cell engineer can check it by: a top view of the plate
//! (grid, the three pins with their extensions, the part's outline at its pose, the
//! contact points, the bottom's support polygon and the centre of pressure) beside a side
//! view (both plates, the pins at their lengths, the part's silhouette).
//!
//! [`GraspScene`] computes what is drawn, in millimetres on the plate, from the planner's
//! numbers alone; [`grasp_svg`] draws it (every element carries its numbers as `data-`
//! attributes, so a test can read them back), [`plan_frames`] draws each step of a
//! manipulation plan, and [`svg_to_png`] rasterises an SVG.

mod plan_frames;
mod png;
mod scene;
mod svg_grasp;

pub use plan_frames::{node_scene, plan_frames};
pub use png::{RenderError, svg_to_png};
pub use scene::{GraspScene, PinView};
pub use svg_grasp::{PANEL_MARGIN, grasp_svg};
