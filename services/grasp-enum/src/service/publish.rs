//! Publishing a computed shard as grasp batches, and choosing when its file is written.
use std::time::Instant;

use pingrip_wire::pipeline::{JobEvent, JobPhase, infeasible_slot};
use pingrip_wire::{MessageKind, WireHeader};
use tracing::{debug, info};

use super::GraspEnum;
use super::compute::{Computed, ShardError, ShardWrite};
use super::state::JobState;
use pingrip_runtime::iox_err;

impl GraspEnum {
    /// The first published shard whose file is due, now [`JobState::Persisting`]: its
    /// graph is published (the artifact is saved, graph-build and its clients are done
    /// with the job), or it waited
    /// [`GraspEnumConfig::persist_after`](crate::GraspEnumConfig::persist_after).
    pub(super) fn next_to_persist(&mut self) -> Option<ShardWrite> {
        let now = Instant::now();
        let job = self
            .work
            .all(|s| matches!(s, JobState::ToPersist { .. }))
            .into_iter()
            .find(|&j| {
                self.store.is_published(j)
                    || self.work.is(
                        j,
                        |s| matches!(s, JobState::ToPersist { due, .. } if now >= *due),
                    )
            })?;
        match self.work.set(job, JobState::Persisting) {
            Some(JobState::ToPersist { shards, grasps, .. }) => Some((job, shards, grasps)),
            _ => None,
        }
    }

    /// Whether a waiting shard's graph is built (graph-ready woke the loop): it is
    /// published within milliseconds, so poll again soon rather than at the next
    /// heartbeat.
    pub(super) fn persist_imminent(&self) -> bool {
        self.work
            .iter()
            .any(|(job, s)| matches!(s, JobState::ToPersist { .. }) && self.store.is_built(job))
    }

    /// Publishes a computed shard as batches. A stored shard's pending mark is cleared
    /// at once; a computed one is returned to be written (then its mark is cleared).
    pub(super) fn publish_shard(&mut self, c: Computed) -> Result<Option<ShardWrite>, ShardError> {
        let Computed {
            job,
            shards,
            grasps,
            stored,
            started,
        } = c;
        let t = Instant::now();
        // Only the feasible grasps travel (graph-build builds on them alone); the others
        // are counted by reason in the shard's `ShardDone` event, and the shard file keeps
        // them all.
        let mut infeasible = [0u32; 3];
        for g in &grasps {
            if let Some(i) = infeasible_slot(&g.feasibility.reason) {
                infeasible[i] += 1;
            }
        }
        let feasible = grasps.len() - infeasible.iter().sum::<u32>() as usize;
        // Batches are filled straight from the shard's list, feasible grasps in order.
        let mut next = grasps.iter().filter(|g| g.feasible());
        let batch = self.cfg.batch_size.max(1);
        let total = feasible.div_ceil(batch).max(1) as u32;
        for seq in 0..total {
            let lo = seq as usize * batch;
            let len = (lo + batch).min(feasible).saturating_sub(lo);
            let mut sample = self
                .batches
                .loan_slice_uninit(len)
                .map_err(iox_err(format!("loan a batch of {len}")))?;
            *sample.user_header_mut() = WireHeader::new(MessageKind::GraspBatch, job)
                .with_shard(self.shard, shards)
                .with_seq(seq, total);
            sample
                .write_from_fn(|_| next.next().copied().unwrap_or_default())
                .send()
                .map_err(iox_err(format!("send batch {seq}")))?;
            if let Err(e) = self.batches_wake.notify() {
                debug!(error = ?e, "grasps notify failed");
            }
            if seq == 0 {
                self.hook.point("batch");
            }
        }
        if stored {
            self.store.clear_pending(job, self.shard)?;
        }
        let mut ev = JobEvent::new(JobPhase::ShardDone, job);
        ev.wire = ev.wire.with_shard(self.shard, shards);
        ev.count = feasible as u32;
        ev.total = shards;
        ev.found = grasps.len() as u32;
        ev.infeasible = infeasible;
        ev.elapsed_us = started.elapsed().as_micros() as u64;
        self.events.send(ev);
        info!(
            job,
            grasps = grasps.len(),
            feasible,
            batches = total,
            ms = started.elapsed().as_millis() as u64,
            publish_us = t.elapsed().as_micros() as u64,
            "shard published"
        );
        Ok((!stored).then_some((job, shards, grasps)))
    }
}
