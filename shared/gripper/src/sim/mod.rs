//! The simulated gripper: the real part on the bottom plate (frictionless, or with
//! Coulomb friction μ), pins as
//! capsules, the part's motion found quasi-statically (no use of the planner's
//! equilibrium, region or δ* formulas), and the device timing of the cell.
//!
//! - [`scene`]: the part on one bottom support, in that bottom's frame (mm);
//! - [`closest`]: segment–segment and segment–polygon closest points;
//! - [`gaps`]: the actuator configuration and the pin–face gaps at a pose;
//! - [`project`]: the QP for the smallest pose change that clears every pin;
//! - [`motion`]: an actuator motion in increments, with jam detection;
//! - [`timing`]: how long motions take;
//! - [`device`]: [`SimulatedGripper`], the [`crate::GripperDevice`] on all of it.

pub mod closest;
pub mod device;
pub mod gaps;
pub mod motion;
pub mod project;
pub mod scene;
pub mod timing;

pub use device::{ActuatorError, SimulatedGripper};
pub use gaps::{Config, Contact, PinArray};
pub use motion::{
    JamReason, MotionOutcome, MotionSettings, TracePoint, drive_ratio, run_motion, settle,
};
pub use scene::{Scene, SceneError};
pub use timing::Timing;
