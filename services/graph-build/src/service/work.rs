//! What graph-build's threads do off the service loop: build a job's graph from its
//! merged grasps (or load it), save its artifact, prune the store.
use std::time::Instant;

use pingrip_planner::ManipulationGraph;
use pingrip_planner::persist;
use pingrip_planner::{Grasp, Gripper, PreparedPart};
use pingrip_store::{JobStore, StoredJob};
use pingrip_wire::GraphGrasp;
use pingrip_wire_convert::{graph_grasp, merge_feasible};
use tracing::{debug, warn};

use super::error::JobError;

/// A job whose shards are all in: their feasible grasps, batch by batch, for the worker
/// to merge into the unsharded order and build.
#[derive(Debug)]
pub(super) struct Merged {
    /// Per shard, its batches' feasible grasps in order.
    pub(super) shards: Vec<Vec<Vec<Grasp>>>,
    pub(super) shard_count: u32,
}

impl Merged {
    fn grasps(&self) -> Vec<Grasp> {
        let pieces: Vec<Vec<&[Grasp]>> = self
            .shards
            .iter()
            .map(|s| s.iter().map(Vec::as_slice).collect())
            .collect();
        merge_feasible(&pieces)
    }
}

/// A graph the worker built (to publish, then save) or loaded from its artifact (built
/// before a restart: to publish only).
#[derive(Debug)]
pub(super) struct Built {
    pub(super) graph: ManipulationGraph,
    /// The job's gripper (published with the graph's grasps).
    pub(super) gripper: Gripper,
    /// What plans need of each grasp, as published on `pingrip/graph-grasps`: made on
    /// the build thread, from the regions while they are still in its caches.
    pub(super) records: Vec<GraphGrasp>,
    /// `Some(key)`: built now, the artifact is still to be saved.
    pub(super) unsaved: Option<pingrip_planner::artifact::ArtifactKey>,
    pub(super) started: Instant,
}

/// Builds the graph of `job` from its merged feasible grasps and marks it built, or
/// (none: built before a restart) loads the artifact; runs on the worker thread. The
/// artifact is saved after publishing ([`save_graph`]), off the job's critical path.
pub(super) fn build_graph(
    store: &JobStore,
    job: u64,
    merged: Option<Merged>,
    stored: Option<StoredJob>,
) -> Result<Built, JobError> {
    let started = Instant::now();
    let grasps = merged.as_ref().map(Merged::grasps);
    let stored = match stored {
        Some(stored) => stored,
        None => store.read_job(job)?,
    };
    let read_us = started.elapsed().as_micros() as u64;
    let gripper = &stored.meta.gripper;
    let Some(grasps) = grasps else {
        let graph = store.load_graph(&stored)?.1;
        return Ok(Built {
            records: records(&graph),
            graph,
            gripper: gripper.clone(),
            unsaved: None,
            started,
        });
    };
    let prep = PreparedPart::new(&stored.part, gripper);
    let prepared_us = started.elapsed().as_micros() as u64;
    let graph = ManipulationGraph::build(&prep, grasps, gripper)?;
    store.mark_built(job)?;
    debug!(
        job,
        read_us,
        prepared_us,
        us = started.elapsed().as_micros() as u64,
        "graph built"
    );
    Ok(Built {
        records: records(&graph),
        graph,
        gripper: gripper.clone(),
        unsaved: Some(persist::artifact_key(&stored.part, gripper, false)),
        started,
    })
}

/// The graph's grasp records (on one thread: for the demo's 4 244 grasps that took
/// 0.12 ms, as long as on both cores).
fn records(graph: &ManipulationGraph) -> Vec<GraphGrasp> {
    graph
        .grasps
        .iter()
        .zip(&graph.regions)
        .map(|(g, r)| graph_grasp(g, r))
        .collect()
}

/// Saves the artifact of a published graph, then records the job as published; runs on
/// the save thread. On failure the `built` mark is withdrawn (path-search then answers
/// "not built yet" instead of waiting for the artifact).
pub(super) fn save_graph(
    store: &JobStore,
    job: u64,
    graph: &ManipulationGraph,
    key: &pingrip_planner::artifact::ArtifactKey,
) -> Result<(), JobError> {
    let t = Instant::now();
    let saved = persist::save(graph, &store.artifact_path(job), key)
        .map_err(JobError::from)
        .and_then(|()| Ok(store.mark_published(job)?));
    if saved.is_err() {
        store.clear_built(job);
    }
    debug!(
        job,
        us = t.elapsed().as_micros() as u64,
        ok = saved.is_ok(),
        "artifact saved"
    );
    saved
}

/// Removes the finished jobs beyond the newest `keep` from the store; runs on the save
/// thread after each saved artifact, and at a sweep while the store holds more than
/// `keep` jobs (grasp-enum writes its shard files after the artifact: the job finishes
/// then). A failure only costs space: logged, not fatal.
pub(super) fn prune_jobs(store: &JobStore, keep: usize) {
    match store.prune(keep) {
        Ok(removed) if !removed.is_empty() => {
            debug!(jobs = ?removed, keep, "finished jobs removed from the store");
        }
        Ok(_) => {}
        Err(e) => warn!(error = %e, "pruning the job store failed"),
    }
}
