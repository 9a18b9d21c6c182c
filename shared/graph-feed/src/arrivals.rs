//! A job's graph as its samples arrive on `pingrip/graph` (offsets, targets),
//! `pingrip/graph-nodes` and `pingrip/graph-grasps`, until all four are in. The CSR is
//! copied out (the search index owns it and its reverse); the node and grasp samples are
//! kept, within the borrow limit the catalogue gives each subscriber.
use std::collections::HashMap;
use std::time::{Duration, Instant};

use iceoryx2::sample::Sample;
use pingrip_planner::Gripper;
use pingrip_runtime::{Ipc, Leases, Received, catalog};
use pingrip_wire::{GraphGrasp, GraphGraspsHeader, GraphNode, MessageKind, WireError, WireHeader};
use pingrip_wire_convert::gripper_from_params;

/// An incomplete job is dropped this long after its first sample (a sample lost to a
/// full queue): a request for it then loads the artifact instead.
pub const INCOMPLETE_AFTER: Duration = Duration::from_secs(2);

/// The four parts of one published graph.
#[derive(Debug)]
pub struct Published {
    /// CSR offsets.
    pub offsets: Vec<u32>,
    /// CSR targets.
    pub targets: Vec<u32>,
    /// The node records.
    pub nodes: Received<GraphNode>,
    /// The grasp records.
    pub grasps: Received<GraphGrasp, GraphGraspsHeader>,
    /// The gripper of the grasps' header.
    pub gripper: Gripper,
}

#[derive(Debug)]
struct Partial {
    offsets: Option<Vec<u32>>,
    targets: Option<Vec<u32>>,
    nodes: Option<Received<GraphNode>>,
    grasps: Option<(Received<GraphGrasp, GraphGraspsHeader>, Gripper)>,
    since: Instant,
}

impl Partial {
    fn new() -> Self {
        Self {
            offsets: None,
            targets: None,
            nodes: None,
            grasps: None,
            since: Instant::now(),
        }
    }

    fn is_complete(&self) -> bool {
        self.offsets.is_some()
            && self.targets.is_some()
            && self.nodes.is_some()
            && self.grasps.is_some()
    }
}

/// The graphs arriving at this replica.
#[derive(Debug)]
pub struct Arrivals {
    jobs: HashMap<u64, Partial>,
    node_leases: Leases,
    grasp_leases: Leases,
}

impl Default for Arrivals {
    fn default() -> Self {
        Self::new()
    }
}

impl Arrivals {
    /// Nothing arrived yet. One borrow of each service stays free for the next receive.
    pub fn new() -> Self {
        Self {
            jobs: HashMap::new(),
            node_leases: Leases::new(catalog::GRAPH_BORROWED - 1),
            grasp_leases: Leases::new(catalog::GRAPH_BORROWED - 1),
        }
    }

    fn job(&mut self, job: u64) -> &mut Partial {
        self.jobs.entry(job).or_insert_with(Partial::new)
    }

    /// A CSR slice (offsets or targets), copied out.
    pub fn csr(&mut self, sample: &Sample<Ipc, [u32], WireHeader>) -> Result<(), WireError> {
        let h = *sample.user_header();
        let targets = h.kind == MessageKind::GraphTargets as u32;
        h.check(if targets {
            MessageKind::GraphTargets
        } else {
            MessageKind::GraphOffsets
        })?;
        let part = self.job(h.job_id);
        let slot = if targets {
            &mut part.targets
        } else {
            &mut part.offsets
        };
        *slot = Some(sample.payload().to_vec());
        Ok(())
    }

    /// A job's node records, kept in their sample while the borrow limit allows.
    pub fn nodes(&mut self, sample: Sample<Ipc, [GraphNode], WireHeader>) -> Result<(), WireError> {
        let h = *sample.user_header();
        h.check(MessageKind::GraphNodes)?;
        let kept = self.node_leases.keep(sample);
        self.job(h.job_id).nodes = Some(kept);
        Ok(())
    }

    /// A job's grasp records and gripper, kept in their sample while the borrow limit
    /// allows.
    pub fn grasps(
        &mut self,
        sample: Sample<Ipc, [GraphGrasp], GraphGraspsHeader>,
    ) -> Result<(), WireError> {
        let h = *sample.user_header();
        h.wire.check(MessageKind::GraphGrasps)?;
        let gripper = gripper_from_params(&h.gripper);
        let kept = self.grasp_leases.keep(sample);
        self.job(h.wire.job_id).grasps = Some((kept, gripper));
        Ok(())
    }

    /// A job whose four parts are in, taken out; jobs incomplete for longer than
    /// [`INCOMPLETE_AFTER`] are dropped on the way.
    pub fn take_complete(&mut self) -> Option<(u64, Published)> {
        self.jobs
            .retain(|_, p| p.is_complete() || p.since.elapsed() < INCOMPLETE_AFTER);
        let job = *self.jobs.iter().find(|(_, p)| p.is_complete())?.0;
        let p = self.jobs.remove(&job)?;
        let (grasps, gripper) = p.grasps?;
        Some((
            job,
            Published {
                offsets: p.offsets?,
                targets: p.targets?,
                nodes: p.nodes?,
                grasps,
                gripper,
            },
        ))
    }

    /// Whether some of job `job`'s samples are in (the rest is on its way).
    pub fn is_arriving(&self, job: u64) -> bool {
        self.jobs.contains_key(&job)
    }
}
