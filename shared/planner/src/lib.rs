//! pingrip planner: every immobilizing grasp of a polyhedral part on a pin-array gripper
//! (section 2 of Sudsang–Ponce), their inescapable configuration-space regions, the
//! manipulation graph and shortest in-hand manipulation plans (section 3).
//!
//! Internally every length is in grid units (pin pitch = 1); units, frames, what is
//! counted and when two grasps are the same are in `docs/CONVENTIONS.md`.
#![warn(missing_docs)]

pub mod artifact;
pub mod clearance;
pub mod dominance;
pub mod equilibrium;
pub mod equilibrium_bound;
pub mod frame;
pub mod graph;
pub mod grasp;
pub mod gripper;
pub mod ics;
pub mod pipeline;
pub mod plan;
pub mod prepared;
pub mod projection;
pub mod rank;
pub mod search;
pub mod shrunk;
pub mod spanning;

pub use grasp::{EnumerateOptions, Grasp, GraspSet, Pruning};
pub use gripper::Gripper;
pub use pipeline::{Objective, build_graph, plan};
pub use prepared::PreparedPart;
