//! The gripper as a device: the interface the actuator drives ([`GripperDevice`]), a
//! simulated gripper that moves the real part quasi-statically ([`sim`]), and plan
//! execution through any device ([`execute`]).
//!
//! The simulator is an independent check of the planner: it knows the part's faces,
//! the pins as capsules and the cell's dimensions, and none of the planner's
//! equilibrium, region or δ* formulas. A plan that works in it reaches its planned
//! poses; one that does not ends in another pose or jams.
//!
//! ```
//! use pingrip_gripper::sim::{Scene, SimulatedGripper, Timing};
//! use pingrip_gripper::{GripperDevice, JawLimit};
//! use std::time::Duration;
//!
//! let part = pingrip_test_fixtures::bundled("tetrahedron.obj");
//! let g = pingrip_planner::Gripper::default();
//! let scene = Scene::on_bottom(&part, 0).unwrap();
//! let mut dev = SimulatedGripper::new(scene, &g, Timing::of(&g, 0.05), 100.0, [30.0, 30.0, 0.0]);
//! let moved = dev.move_jaw(110.0, 20.0, JawLimit::Position, Duration::from_secs(2)).unwrap();
//! assert!(moved.reached);
//! assert!((dev.clock() - (10.0 / 20.0 + 0.05)).abs() < 1e-9);
//! ```
#![warn(missing_docs)]

pub mod device;
pub mod error;
pub mod execute;
pub mod robust;
pub mod sim;
pub mod verify;

pub use device::{DeviceState, GripperDevice, JawLimit, JawMove};
pub use error::{DeviceError, Fault};
pub use execute::{ExecuteError, acquire, check_plan, execute_plan, execute_step, holds};
