//! Conversions between the planner's types (`pingrip_planner`) and the wire records
//! (`pingrip_wire`), which know nothing of each other: the gripper
//! ([`params_from_gripper`], [`gripper_from_params`]), plan steps ([`steps`]), the
//! merge of a job's shards into the unsharded grasp order ([`merge_feasible`]), and a
//! published graph's node and grasp records ([`graph_node`], [`graph_grasp`]) with the
//! planner's node table over them ([`PublishedTable`]). Grasps
//! need no conversion: the planner and the wire share `pingrip_types::Grasp`.
//!
//! ```
//! use pingrip_planner::Gripper;
//! use pingrip_wire_convert::{gripper_from_params, params_from_gripper};
//!
//! let g = Gripper::default();
//! let wire = params_from_gripper(&g);
//! assert_eq!(gripper_from_params(&wire), g);
//! ```
#![warn(missing_docs)]

mod graph;
mod gripper;
mod merge;
pub mod steps;

pub use graph::{PublishedTable, TableError, graph_grasp, graph_node};
pub use gripper::{gripper_from_params, params_from_gripper};
pub use merge::merge_feasible;
