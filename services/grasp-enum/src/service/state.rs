//! Every job this shard is working on, in one map: each job is in one [`JobState`],
//! from its admission to its shard file. A restarted instance finds the jobs it owes in
//! the store (`pending-<i>` marks) and queues them again ([`JobState::Queued`] without
//! the admitted job).
use std::collections::BTreeMap;
use std::time::Instant;

use pingrip_planner::Grasp;
use pingrip_store::StoredJob;

use super::compute::Computed;
use crate::admission::Admitted;

/// What this shard is doing with a job.
#[derive(Debug)]
pub(super) enum JobState {
    /// New and valid, waiting for the admission thread, with the bytes to store once
    /// admitted.
    ToAdmit { stored: StoredJob, bytes: Vec<u8> },
    /// On the admission thread.
    Admitting,
    /// Waiting for the worker: as just admitted (parsed and prepared once), or, resumed
    /// after a restart, to be read back from the store.
    Queued(Option<(StoredJob, Box<Admitted>)>),
    /// Enumerated whole by its admission (a small job), to publish.
    Ready(Computed),
    /// Enumerating on the worker.
    Running,
    /// On the worker, its result to be dropped: cancelled or abandoned while running,
    /// or its storing failed.
    Dropping,
    /// Published; its shard file is due at `due` at the latest (earlier once the job's
    /// graph is published).
    ToPersist {
        due: Instant,
        shards: u32,
        grasps: Vec<Grasp>,
    },
    /// Its shard file is being written.
    Persisting,
}

impl JobState {
    /// Waiting for admission or for the worker.
    pub(super) fn is_waiting(&self) -> bool {
        matches!(
            self,
            JobState::ToAdmit { .. } | JobState::Admitting | JobState::Queued(_)
        )
    }

    /// Holding the enumeration (the one job the worker or the publish is on).
    pub(super) fn is_current(&self) -> bool {
        matches!(
            self,
            JobState::Ready(_) | JobState::Running | JobState::Dropping
        )
    }

    /// Published, its file still to write.
    pub(super) fn is_published(&self) -> bool {
        matches!(self, JobState::ToPersist { .. } | JobState::Persisting)
    }
}

#[derive(Debug)]
struct Entry {
    /// Arrival order: jobs are admitted, enumerated and persisted first come first.
    seq: u64,
    state: JobState,
}

/// The jobs of this shard, by id, each with its state.
#[derive(Debug, Default)]
pub(super) struct Jobs {
    map: BTreeMap<u64, Entry>,
    next: u64,
}

impl Jobs {
    /// Adds `job` in `state` (a job already held keeps its place in the order).
    pub(super) fn insert(&mut self, job: u64, state: JobState) {
        let seq = self.map.get(&job).map_or_else(
            || {
                self.next += 1;
                self.next
            },
            |e| e.seq,
        );
        self.map.insert(job, Entry { seq, state });
    }

    /// The state of `job`.
    pub(super) fn get(&self, job: u64) -> Option<&JobState> {
        self.map.get(&job).map(|e| &e.state)
    }

    /// Whether `job` is held in a state `pred` accepts.
    pub(super) fn is(&self, job: u64, pred: impl Fn(&JobState) -> bool) -> bool {
        self.get(job).is_some_and(pred)
    }

    /// The first job (in arrival order) in a state `pred` accepts.
    pub(super) fn first(&self, pred: impl Fn(&JobState) -> bool) -> Option<u64> {
        self.map
            .iter()
            .filter(|(_, e)| pred(&e.state))
            .min_by_key(|(_, e)| e.seq)
            .map(|(j, _)| *j)
    }

    /// Every job with its state, in no particular order.
    pub(super) fn iter(&self) -> impl Iterator<Item = (u64, &JobState)> {
        self.map.iter().map(|(j, e)| (*j, &e.state))
    }

    /// Every job in a state `pred` accepts, in arrival order.
    pub(super) fn all(&self, pred: impl Fn(&JobState) -> bool) -> Vec<u64> {
        let mut v: Vec<(u64, u64)> = self
            .map
            .iter()
            .filter(|(_, e)| pred(&e.state))
            .map(|(j, e)| (e.seq, *j))
            .collect();
        v.sort_unstable();
        v.into_iter().map(|(_, j)| j).collect()
    }

    /// Puts `job` in `state`, returning its state before (`None`: not held; then it is
    /// added).
    pub(super) fn set(&mut self, job: u64, state: JobState) -> Option<JobState> {
        match self.map.get_mut(&job) {
            Some(e) => Some(std::mem::replace(&mut e.state, state)),
            None => {
                self.insert(job, state);
                None
            }
        }
    }

    /// Forgets `job`, returning its state.
    pub(super) fn remove(&mut self, job: u64) -> Option<JobState> {
        self.map.remove(&job).map(|e| e.state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jobs_come_out_in_arrival_order_whatever_their_ids() {
        let mut jobs = Jobs::default();
        for id in [90, 5, 70, 12] {
            jobs.insert(id, JobState::Queued(None));
        }
        jobs.set(5, JobState::Running);
        assert_eq!(jobs.first(|s| matches!(s, JobState::Queued(_))), Some(90));
        assert_eq!(
            jobs.all(|s| matches!(s, JobState::Queued(_))),
            vec![90, 70, 12]
        );
        assert_eq!(jobs.first(JobState::is_current), Some(5));
        // A job re-inserted keeps its place.
        jobs.insert(90, JobState::Admitting);
        jobs.insert(3, JobState::Admitting);
        assert_eq!(jobs.all(JobState::is_waiting), vec![90, 70, 12, 3]);
        assert!(matches!(jobs.remove(70), Some(JobState::Queued(None))));
        assert!(!jobs.is(70, |_| true));
    }
}
