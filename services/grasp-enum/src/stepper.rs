//! A new job's shard enumerated on the service loop, quadruple by quadruple, for about
//! [`STEP`] per poll: no thread to start before the enumeration (median 0.13–0.15 ms
//! here, the new thread waiting for a core) and no wake-up of the loop before the
//! publish, while the loop still heartbeats, accepts jobs and sees a stop between
//! steps. An instance with an enumeration pool of more than one thread enumerates on
//! its worker instead (so does a restarted job, which may republish its stored shard).
use std::time::{Duration, Instant};

use pingrip_planner::grasp::enumerate::{quadruple_grasps, shard_quadruples};
use pingrip_planner::{EnumerateOptions, Grasp, PreparedPart, Pruning};

use crate::store::StoredJob;

/// How long one poll enumerates before it returns to the loop (at least one
/// quadruple).
pub const STEP: Duration = Duration::from_millis(20);

/// A shard being enumerated on the loop.
#[derive(Debug)]
pub struct Stepper {
    /// The job.
    pub job: u64,
    stored: StoredJob,
    shard: u32,
    /// Made at the first step, with the quadruples of the shard.
    prep: Option<(PreparedPart, Vec<usize>)>,
    next: usize,
    grasps: Vec<Grasp>,
    started: Instant,
}

impl Stepper {
    /// Shard `shard` of the accepted job `stored`.
    pub fn new(job: u64, shard: u32, stored: StoredJob) -> Self {
        Self {
            job,
            stored,
            shard,
            prep: None,
            next: 0,
            grasps: Vec::new(),
            started: Instant::now(),
        }
    }

    /// Enumerates quadruples for about `budget` (at least one); whether the shard is
    /// done.
    pub fn step(&mut self, budget: Duration) -> bool {
        let t = Instant::now();
        let gripper = &self.stored.meta.gripper;
        let opts = EnumerateOptions {
            pruning: Pruning::ProjectionShell,
            shard: Some((self.shard, self.stored.meta.shard_count)),
        };
        let (prep, picked) = self.prep.get_or_insert_with(|| {
            let prep = PreparedPart::new(&self.stored.part, gripper);
            let picked = shard_quadruples(&prep, &opts);
            (prep, picked)
        });
        while let Some(&qi) = picked.get(self.next) {
            self.grasps
                .extend(quadruple_grasps(prep, gripper, opts.pruning, qi, false));
            self.next += 1;
            if t.elapsed() >= budget {
                break;
            }
        }
        self.next == picked.len()
    }

    /// The shard count, the grasps in the shard's order and when the enumeration
    /// started.
    pub fn finish(self) -> (u32, Vec<Grasp>, Instant) {
        (self.stored.meta.shard_count, self.grasps, self.started)
    }
}
