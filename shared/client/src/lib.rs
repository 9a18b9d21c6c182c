//! Client side of a pingrip cell, used by the operator CLI and the tests.
//!
//! * [`Cell`]: start a cell (spawn the supervisor with a config; the config names the
//!   iceoryx2 prefix and root), stop it by SIGTERM (the supervisor's stop ladder).
//! * [`Client`]: [`submit`](Client::submit) a part (waits until every grasp-enum shard
//!   accepted it), [`wait_graph`](Client::wait_graph) with progress callbacks,
//!   [`plan`](Client::plan), [`execute`](Client::execute) with per-step progress,
//!   [`status`](Client::status) of the supervisor's children.
//! * [`demo`]: the whole system on the bundled tetrahedron, phase by phase.
//!
//! Refusals come back as [`ClientError::Refused`] with the service's code and message.
//! Plans and executions are retried when the answering service vanishes (restart).
#![warn(missing_docs)]

mod cell;
mod client;
mod demo;
mod error;

pub use cell::{Cell, CellOptions, exe_dir, scratch_root};
pub use client::{
    Client, ConnectOptions, JobResult, JobSpec, Leases, NOTIFY_AFTER, Progress, RESUBMIT_AFTER,
    Received, new_job_id,
};
pub use demo::{
    DemoOptions, DemoReport, TETRAHEDRON, binaries_present, demo, farthest_from, pick_endpoints,
    wait_running,
};
pub use error::{ClientError, ClientResult};
