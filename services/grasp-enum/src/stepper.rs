//! A new job's shard enumerated on the service loop, work unit by work unit, for about
//! [`STEP`] per poll: no thread to start before the enumeration (a new thread waits for
//! a core) and no wake-up of the loop before the publish, while the loop still
//! heartbeats, accepts jobs and sees a stop between steps. An instance with an
//! enumeration pool of more than one thread enumerates on its worker instead (so does a
//! restarted job, which may republish its stored shard).
//!
//! Both shards' loops wake on the same job notification and could land on one core, the
//! second then waiting for the first's enumeration or the next load balance. So shard i
//! first hops onto core i ([`pingrip_runtime::hop_to_cpu`]: not a pin, the scheduler may
//! move it on). What both choices bought is in BENCHMARKS.md ("The demo job: what each
//! design choice bought").
use std::time::{Duration, Instant};

use pingrip_planner::Enumeration;
use pingrip_planner::WorkPlan;
use pingrip_planner::{EnumerateOptions, Grasp, PreparedPart, Pruning};

use pingrip_store::StoredJob;

/// How long one poll enumerates before it returns to the loop (at least one unit).
pub const STEP: Duration = Duration::from_millis(20);

/// A shard being enumerated on the loop.
#[derive(Debug)]
pub struct Stepper {
    /// The job.
    pub job: u64,
    stored: StoredJob,
    shard: u32,
    /// Made at the first step, with the work plan and the units of the shard.
    prep: Option<(PreparedPart, WorkPlan, Vec<usize>)>,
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

    /// The same, with the prepared part and work plan admission already made.
    pub fn with_prepared(mut self, prep: PreparedPart, plan: WorkPlan) -> Self {
        let opts = EnumerateOptions {
            pruning: Pruning::ProjectionShell,
            shard: Some((self.shard, self.stored.meta.shard_count)),
            ..EnumerateOptions::default()
        };
        let picked = Enumeration::new(&prep, &self.stored.meta.gripper, &plan, &opts).units();
        self.prep = Some((prep, plan, picked));
        self
    }

    /// Whether a step ran.
    pub fn begun(&self) -> bool {
        self.next > 0
    }

    /// Enumerates units for about `budget` (at least one); whether the shard is done.
    pub fn step(&mut self, budget: Duration) -> bool {
        let t = Instant::now();
        let gripper = &self.stored.meta.gripper;
        let opts = EnumerateOptions {
            pruning: Pruning::ProjectionShell,
            shard: Some((self.shard, self.stored.meta.shard_count)),
            ..EnumerateOptions::default()
        };
        if self.next == 0 {
            // Shard i starts on core i (mod the cores): both shards of a job are woken by
            // one notification, and two that share a core run one after the other.
            pingrip_runtime::hop_to_cpu(self.shard as usize);
        }
        let (prep, plan, picked) = self.prep.get_or_insert_with(|| {
            let prep = PreparedPart::new(&self.stored.part, gripper);
            let plan = WorkPlan::new(&prep, gripper.grid);
            let picked = Enumeration::new(&prep, gripper, &plan, &opts).units();
            (prep, plan, picked)
        });
        let run = Enumeration::new(prep, gripper, plan, &opts);
        while let Some(&u) = picked.get(self.next) {
            self.grasps.extend(run.unit_grasps(u));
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

#[cfg(test)]
mod tests {
    use super::*;
    use pingrip_geometry::mesh::{LoadOptions, load_part};
    use pingrip_planner::Gripper;
    use pingrip_planner::WorkPlan;
    use pingrip_store::JobMeta;

    #[test]
    fn a_shard_stepped_one_unit_at_a_time_is_the_shards_enumeration() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../deploy/parts/poly10.obj");
        let part = load_part(&path, &LoadOptions::default()).expect("test part");
        let gripper = Gripper {
            grid: 4,
            ..Gripper::default()
        };
        let prep = PreparedPart::new(&part, &gripper);
        for (shard, shards) in [(0, 1), (1, 2), (2, 3)] {
            let stored = StoredJob {
                job: 7,
                meta: JobMeta {
                    name: "poly10".into(),
                    format: "obj".into(),
                    gripper: gripper.clone(),
                    shard_count: shards,
                },
                part: part.clone(),
            };
            let mut s = Stepper::new(7, shard, stored);
            // A zero budget: one unit per step, as a long shard goes.
            let mut steps = 1;
            while !s.step(Duration::ZERO) {
                steps += 1;
            }
            let (count, grasps, _) = s.finish();
            let opts = EnumerateOptions {
                pruning: Pruning::ProjectionShell,
                shard: Some((shard, shards)),
                ..EnumerateOptions::default()
            };
            let want =
                Enumeration::new(&prep, &gripper, &WorkPlan::new(&prep, gripper.grid), &opts)
                    .run(false)
                    .grasps;
            let plan = WorkPlan::new(&prep, gripper.grid);
            let units = Enumeration::new(&prep, &gripper, &plan, &opts).units();
            assert_eq!(count, shards);
            assert_eq!(steps, units.len().max(1));
            assert!(steps > 1, "shard {shard}/{shards}: several steps");
            assert_eq!(grasps, want, "shard {shard}/{shards}");
        }
    }
}
