//! Which job each child works on, from the job events (`pingrip/job-events`), for the
//! status table: a child killed as hung or by its memory limit then names the job it
//! was on (`last_exit_job`).
//!
//! grasp-enum shard `i` is on a job from its `Started` event until its `ShardDone`,
//! `Cancelled` or `Failed` of that job; graph-build from `Collecting`/`Building` until
//! `Ready` or `Failed`.
use iceoryx2::port::subscriber::Subscriber;
use pingrip_runtime::{Ipc, RuntimeError, catalog, iox_err};
use pingrip_wire::pipeline::{JobEvent, JobPhase};
use tracing::debug;

use crate::child::Child;

/// The service that enumerates (its instances are the shards).
pub const GRASP_ENUM: &str = "grasp-enum";
/// The service that builds the graphs.
pub const GRAPH_BUILD: &str = "graph-build";

/// Follows the job events.
#[derive(Debug)]
pub struct JobTracker {
    events: Subscriber<Ipc, JobEvent, ()>,
}

impl JobTracker {
    /// Subscribes to the job events.
    pub fn create(node: &iceoryx2::node::Node<Ipc>) -> Result<Self, RuntimeError> {
        let events = catalog::job_events(node)?
            .subscriber_builder()
            .buffer_size(catalog::JOB_EVENTS_BUFFER)
            .create()
            .map_err(iox_err("create job-events subscriber"))?;
        Ok(Self { events })
    }

    /// Applies every pending event to the children's current jobs.
    pub fn update(&self, children: &mut [Child]) {
        loop {
            match self.events.receive() {
                Ok(Some(s)) => apply(children, s.payload()),
                Ok(None) => break,
                Err(e) => {
                    debug!(error = ?e, "receiving job events failed");
                    break;
                }
            }
        }
    }
}

/// Applies one job event.
pub fn apply(children: &mut [Child], ev: &JobEvent) {
    let Ok(phase) = ev.check() else { return };
    let job = ev.wire.job_id;
    let named = |c: &Child, name: &str| c.config.name == name;
    for c in children.iter_mut().filter(|c| c.is_running()) {
        let shard = named(c, GRASP_ENUM) && c.config.instance == ev.wire.shard;
        let build = named(c, GRAPH_BUILD);
        match phase {
            JobPhase::Started if shard => c.status.job = job,
            JobPhase::Collecting | JobPhase::Building if build => c.status.job = job,
            JobPhase::ShardDone | JobPhase::Cancelled if shard && c.status.job == job => {
                c.status.job = 0
            }
            JobPhase::Ready if build && c.status.job == job => c.status.job = 0,
            JobPhase::Failed if (shard || build) && c.status.job == job => c.status.job = 0,
            _ => {}
        }
    }
}
