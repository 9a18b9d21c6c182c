//! Publishing a built graph: the CSR slices on `pingrip/graph`, the nodes on
//! `pingrip/graph-nodes` and what plans need of the grasps on `pingrip/graph-grasps`,
//! copied into their loaned samples; the wake-ups follow the job's `Ready` event.
use std::mem::MaybeUninit;

use pingrip_wire::{GraphGraspsHeader, MessageKind, WireHeader};
use pingrip_wire_convert::{graph_node, params_from_gripper};
use tracing::debug;

use super::GraphBuild;
use super::error::JobError;
use super::work::Built;

impl GraphBuild {
    pub(super) fn publish(&self, job: u64, built: &Built) -> Result<(), JobError> {
        let graph = &built.graph;
        let (offsets, targets) = graph.edges.as_parts();
        let nodes = &graph.nodes.nodes;
        let loan = |kind: MessageKind, seq: u32, len: usize| {
            let mut s = self
                .graph
                .loan_slice_uninit(len)
                .map_err(JobError::publish(format!("loan a graph slice of {len}")))?;
            *s.user_header_mut() = WireHeader::new(kind, job).with_seq(seq, 2);
            Ok::<_, JobError>(s)
        };
        let mut off = loan(MessageKind::GraphOffsets, 0, offsets.len())?;
        let mut tgt = loan(MessageKind::GraphTargets, 1, targets.len())?;
        let mut nod = self
            .nodes
            .loan_slice_uninit(nodes.len())
            .map_err(JobError::publish(format!(
                "loan a node slice of {}",
                nodes.len()
            )))?;
        *nod.user_header_mut() = WireHeader::new(MessageKind::GraphNodes, job).with_seq(0, 1);
        let mut gra =
            self.grasps
                .loan_slice_uninit(graph.grasps.len())
                .map_err(JobError::publish(format!(
                    "loan a grasp slice of {}",
                    graph.grasps.len()
                )))?;
        *gra.user_header_mut() = GraphGraspsHeader {
            wire: WireHeader::new(MessageKind::GraphGrasps, job).with_seq(0, 1),
            gripper: params_from_gripper(&built.gripper),
        };
        // The copy is most of the publish; on one thread it is as fast as split over
        // both cores (BENCHMARKS.md, section 5).
        let (o, t, n) = (off.payload_mut(), tgt.payload_mut(), nod.payload_mut());
        let g = gra.payload_mut();
        write_copy(t, targets);
        write_copy(g, &built.records);
        write_copy(o, offsets);
        for (d, s) in n.iter_mut().zip(nodes) {
            d.write(graph_node(s));
        }
        #[allow(unsafe_code, reason = "each slice was written whole just above")]
        // SAFETY: the two `write_copy`s and the loop wrote every element of the
        // three slices (each was loaned with its source's length).
        let sent = unsafe { [off.assume_init().send(), tgt.assume_init().send()] };
        for r in sent {
            r.map_err(JobError::publish("send a graph slice"))?;
        }
        #[allow(unsafe_code, reason = "the slice was written whole just above")]
        // SAFETY: as above, every node was written.
        unsafe { nod.assume_init() }
            .send()
            .map_err(JobError::publish("send the node slice"))?;
        #[allow(unsafe_code, reason = "the slice was written whole just above")]
        // SAFETY: as above, every grasp record was written (the slice has their length).
        unsafe { gra.assume_init() }
            .send()
            .map_err(JobError::publish("send the grasp slice"))?;
        Ok(())
    }

    /// Wakes the graph's readers (path-search, clients) and `graph-ready`: after the
    /// job's `Ready` event, so the client that waits for the job has what it needs
    /// before path-search starts taking the graph in beside it.
    pub(super) fn wake_graph_readers(&self) {
        for n in [
            &self.graph_wake,
            &self.nodes_wake,
            &self.grasps_wake,
            &self.ready,
        ] {
            if let Err(e) = n.notify() {
                debug!(error = ?e, "graph notify failed");
            }
        }
    }
}

/// Copies `src` into the loaned `dst` of the same length.
fn write_copy<T: Copy>(dst: &mut [MaybeUninit<T>], src: &[T]) {
    debug_assert_eq!(dst.len(), src.len());
    for (d, s) in dst.iter_mut().zip(src) {
        d.write(*s);
    }
}
