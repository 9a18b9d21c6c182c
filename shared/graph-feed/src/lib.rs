//! A job's manipulation graph as the services that use it receive it. graph-build
//! publishes each graph as four samples: the CSR's offsets and targets on
//! `pingrip/graph`, the nodes on `pingrip/graph-nodes`, and what a plan needs of each
//! grasp (with the gripper) on `pingrip/graph-grasps`. A [`GraphFeed`] subscribes to the
//! three services and gathers a job's samples until all four are in ([`Arrivals`]); the
//! node and grasp samples are then read in place ([`Table::Published`]).
//!
//! A service that missed the samples (it restarted after they were published) reads the
//! graph back from the job's artifact in the store ([`Table::Artifact`], with
//! [`split_edges`]); that is the only time the artifact is read.
//!
//! path-search plans on the table and indexes the edges; the actuator checks each plan
//! against them and places its simulated gripper from the table.
#![warn(missing_docs)]

pub mod arrivals;
mod feed;
mod table;

pub use arrivals::{Arrivals, INCOMPLETE_AFTER, Published};
pub use feed::GraphFeed;
pub use table::{Table, split_edges};
