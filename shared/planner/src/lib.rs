//! pingrip planner: every immobilizing grasp of a polyhedral part on a pin-array gripper
//! (section 2 of Sudsang–Ponce), their inescapable configuration-space regions, the
//! manipulation graph and shortest in-hand manipulation plans (section 3).
//!
//! Internally every length is in grid units (pin pitch = 1); units, frames, what is
//! counted and when two grasps are the same are in `docs/CONVENTIONS.md`.
//!
//! The API is at the root; each entry point has an example:
//! - a part on a gripper: [`PreparedPart::new`] (with a [`Gripper`]);
//! - its grasps: [`enumerate`] (or an [`Enumeration`] with progress and cancel), within
//!   a [`Budget`], with an [`estimate`] first for large parts;
//! - the graph: [`build_graph`] ([`ManipulationGraph`], its edges a [`Csr`]), saved and
//!   loaded by [`persist`];
//! - a plan between two nodes: [`plan`] by an [`Objective`], checked by [`check_limits`].
//!
//! Four modules stay namespaces of their own: [`ics`] (the inescapable regions of one
//! grasp), [`search`] (graph searches and the goal-tree cache), [`rank`] (grasp
//! scores) and [`artifact`] (the checksummed file format the graph is saved in).
#![warn(missing_docs)]

pub mod artifact;
mod clearance;
mod dominance;
mod equilibrium;
mod equilibrium_bound;
mod frame;
mod graph;
mod grasp;
mod gripper;
pub mod ics;
mod pipeline;
mod plan;
mod prepared;
mod projection;
pub mod rank;
pub mod search;
mod shrunk;
mod spanning;
#[doc(hidden)]
pub mod twins;

pub use graph::budget::{GraphBuildError, OverBudget};
pub use graph::csr::{Csr, CsrError};
pub use graph::nodes::{Layer, Node, NodeSet, ics_input, node_pose};
pub use graph::persist;
pub use graph::{BuildTimes, ManipulationGraph};
pub use grasp::budget::{Budget, GRASP_BYTES, Limit, Partial};
pub use grasp::enumerate::{Enumeration, UnitRun, enumerate};
pub use grasp::estimate::{Estimate, SAMPLE_SHARE, estimate};
pub use grasp::feasibility::{Feasibility, Reason};
pub use grasp::units::WorkPlan;
pub use grasp::{
    BottomSummary, Candidates, CanonicalKey, EnumerateOptions, Grasp, GraspSet, Pin, Pruning,
    Rejections,
};
pub use gripper::{Gripper, GripperError};
pub use pipeline::{Objective, build_graph, plan};
pub use plan::{
    LimitError, NodeGrasp, NodeTable, PinCommand, Plan, PlanStep, check_limits, node_placement,
    plan_from_path, step_seconds,
};
pub use prepared::PreparedPart;
