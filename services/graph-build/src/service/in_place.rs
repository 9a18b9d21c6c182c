//! A small job's graph built on the loop, from its grasps in place: the batch that
//! completed the job is read in its shared-memory sample, the earlier ones as converted
//! on arrival. The grasps are copied into the graph's own list only after the publish,
//! for its artifact, off the job's critical path.
use std::time::Instant;

use pingrip_planner::PreparedPart;
use pingrip_planner::graph::{ManipulationGraph, persist};
use pingrip_store::StoredJob;
use pingrip_wire::pipeline::{JobEvent, JobPhase};
use pingrip_wire_convert::{Item, to_grasps_here};
use tracing::debug;

use super::GraphBuild;

impl GraphBuild {
    /// Whether a job of `grasps` feasible grasps merged on the loop is built there: its
    /// graph's node bound, grasps × K² (each grasp has at most K² shifts), is at most
    /// [`loop_build_max`](crate::GraphBuildConfig::loop_build_max). The bound reads no
    /// grasp (counting the nodes would read each one, cold, first).
    pub(super) fn builds_here(&self, stored: &StoredJob, grasps: usize) -> bool {
        let k = stored.meta.gripper.grid as usize;
        grasps.saturating_mul(k * k) <= self.loop_build_max
    }

    /// Builds, publishes and queues for saving the graph of `job` from `items`, its
    /// feasible grasps in the unsharded order; a failure fails the job.
    pub(super) fn build_here(
        &mut self,
        job: u64,
        shard_count: u32,
        items: &[Item<'_>],
        stored: &StoredJob,
    ) {
        self.hook.point("build");
        let mut ev = JobEvent::new(JobPhase::Building, job);
        ev.count = shard_count;
        ev.total = shard_count;
        self.events.send(ev);
        let started = Instant::now();
        let gripper = &stored.meta.gripper;
        let prep = PreparedPart::new(&stored.part, gripper);
        let built = ManipulationGraph::build_from(&prep, items, gripper)
            .map_err(|e| e.to_string())
            .and_then(|b| {
                self.store
                    .mark_built(job)
                    .map(|()| b)
                    .map_err(|e| e.to_string())
            });
        let built = match built {
            Ok(b) => b,
            Err(e) => return self.failed(job, &e),
        };
        debug!(
            job,
            us = started.elapsed().as_micros() as u64,
            "graph built in place"
        );
        if let Err(e) = self.finish(job, &built.nodes, &built.edges, started) {
            self.store.clear_built(job);
            return self.failed(job, &e);
        }
        // On this thread only: the client that was just woken takes the other core.
        let graph = ManipulationGraph::from_built(to_grasps_here(items), built);
        let key = persist::artifact_key(&stored.part, gripper, false);
        self.to_save.push_back((job, graph, key));
    }
}
