//! The gripper crate's integration tests, one binary: the simulator against an
//! independent brute-force distance check, against the planner's grasps and edges, and
//! the device's behaviour (jams, timeouts, emergency stop, timing).

mod common;

mod device;
mod edges;
mod motion_twin;
mod robust_twin;
mod settle_twin;
