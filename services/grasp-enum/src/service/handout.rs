//! A job's work handed out on demand between the instances: each shard's units are cut
//! into [`CHUNKS_PER_SHARD`](crate::CHUNKS_PER_SHARD) chunks (`WorkPlan::chunks`), and the store's claims
//! (`pingrip_store::Claims`) say which instance took each. An instance redoes the chunks
//! it took before a restart, takes its own free chunks in order, then, on a first
//! attempt only, the other shards' free chunks from their end. So the instance that runs
//! faster (a faster core, a shard whose units were cheaper than estimated) takes on the
//! slower one's last chunks, and the job ends when the work is done, not when the slowest
//! shard is.
//!
//! The chunks an instance takes from another count against its own budget
//! (`jobs.max-seconds`, `max-grasps`, `max-memory-mib` are per instance), and the units
//! another instance's admission sampled in them are run again (at most its sample time).
//!
//! Why a resumed attempt takes no other shard's chunk: a shard published before its
//! restart (its file not yet written) publishes again, and graph-build keeps the first
//! copy of each batch; the second must hold the same grasps. Every own chunk was taken
//! (by this shard or another) before the first publish, so a resumed attempt finds
//! exactly the chunks it had.
use pingrip_planner::{Enumeration, Grasp, GraspSet, UnitRun, WorkPlan};
use pingrip_runtime::Hook;
use pingrip_store::{Claims, JobStore, StoreError};
use tracing::debug;

/// The chunks of `job`'s work and this shard's claims on them.
pub(super) struct Handout {
    chunks: Vec<Vec<usize>>,
    claims: Claims,
}

impl Handout {
    /// Opens the claims of shard `shard` of `shards` on `job`, planned by `plan`.
    pub(super) fn open(
        store: &JobStore,
        plan: &WorkPlan,
        (job, shard, shards): (u64, u32, u32),
    ) -> Result<Self, StoreError> {
        let chunks = plan.chunks(shards, crate::CHUNKS_PER_SHARD);
        let owners = chunks.iter().map(|c| c.shard).collect();
        let claims = store.claims(job, shards, owners, shard)?;
        let chunks = chunks.into_iter().map(|c| c.units).collect();
        Ok(Handout { chunks, claims })
    }

    /// Runs the chunks this shard takes, on the pool when `parallel`: those it took
    /// before, its own free ones, then (when `steal`) other shards' free ones. `known`
    /// holds units already run (by unit index). The test hook's point `chunk` is passed
    /// after each chunk taken.
    pub(super) fn run(
        &self,
        run: &Enumeration<'_>,
        (parallel, steal): (bool, bool),
        known: Vec<(usize, UnitRun)>,
        hook: &Hook,
    ) -> Result<GraspSet, StoreError> {
        let mut redo = self.claims.mine()?;
        redo.reverse();
        let before = redo.len();
        let (mut own, mut stolen) = (0usize, 0usize);
        let mut failed = None;
        let next = || {
            let taken = match redo.pop() {
                Some(c) => Ok(Some(c)),
                None => match self.claims.take_own() {
                    Ok(Some(c)) => {
                        own += 1;
                        Ok(Some(c))
                    }
                    Ok(None) if steal => self.claims.steal().inspect(|c| {
                        stolen += usize::from(c.is_some());
                    }),
                    other => other,
                },
            };
            match taken {
                Ok(c) => c.map(|c| {
                    hook.point("chunk");
                    self.chunks[c].clone()
                }),
                Err(e) => {
                    // The run ends here; the shard fails and is tried again.
                    failed = Some(e);
                    None
                }
            }
        };
        let set = run.run_chunks(parallel, known, next);
        if let Some(e) = failed {
            return Err(e);
        }
        debug!(before, own, stolen, "chunks run");
        Ok(set)
    }

    /// Of a share enumerated whole (by admission, on the static split), the grasps of the
    /// own chunks this shard holds: it takes every free one, and drops the grasps of
    /// those another shard took first.
    pub(super) fn keep_held(&self, grasps: Vec<Grasp>) -> Result<Vec<Grasp>, StoreError> {
        let held = self.claims.take_all_own()?;
        // Every unit is in one chunk.
        let mut unit_held = vec![false; self.chunks.iter().map(Vec::len).sum()];
        for c in held {
            for &u in &self.chunks[c] {
                unit_held[u] = true;
            }
        }
        Ok(grasps
            .into_iter()
            .filter(|g| {
                unit_held
                    .get(g.quadruple as usize)
                    .copied()
                    .unwrap_or(false)
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pingrip_planner::EnumerateOptions;

    type TestResult = Result<(), Box<dyn std::error::Error>>;

    /// Shard 1 took some of shard 0's chunks before shard 0's admission had enumerated
    /// its whole share: shard 0 keeps the grasps of the chunks it holds, shard 1 runs
    /// its own and the taken ones, and together they are the whole run. Shard 1 started
    /// again (a restart) runs exactly the same chunks.
    #[test]
    fn a_whole_share_keeps_what_it_holds_and_the_taker_runs_the_rest() -> TestResult {
        let dir = tempfile::tempdir()?;
        let store = JobStore::open(dir.path())?;
        let (g, prep) = pingrip_test_fixtures::prepared("poly10.obj", 4);
        let plan = WorkPlan::new(&prep, g.grid);
        let all = EnumerateOptions::default();
        let whole = Enumeration::new(&prep, &g, &plan, &all).run(false).grasps;
        let share0 = EnumerateOptions {
            shard: Some((0, 2)),
            ..all
        };
        let static0 = Enumeration::new(&prep, &g, &plan, &share0)
            .run(false)
            .grasps;
        let (a, b) = (
            Handout::open(&store, &plan, (1, 0, 2))?,
            Handout::open(&store, &plan, (1, 1, 2))?,
        );
        // Shard 1 takes shard 0's chunks from the end until one of them has grasps.
        let has_grasps = |c: usize| {
            static0
                .iter()
                .any(|g| a.chunks[c].contains(&(g.quadruple as usize)))
        };
        let mut taken = Vec::new();
        while let Some(c) = b.claims.steal()? {
            assert_eq!(plan.chunks(2, crate::CHUNKS_PER_SHARD)[c].shard, 0);
            taken.push(c);
            if has_grasps(c) {
                break;
            }
        }
        assert!(
            taken.last().is_some_and(|&c| has_grasps(c)),
            "a chunk with grasps taken"
        );
        let in_taken = |g: &Grasp| {
            taken
                .iter()
                .any(|&c| a.chunks[c].contains(&(g.quadruple as usize)))
        };
        let kept = a.keep_held(static0.clone())?;
        assert!(
            kept.iter().all(|g| !in_taken(g)),
            "no grasp of a taken chunk kept"
        );
        assert_eq!(
            kept.len() + static0.iter().filter(|g| in_taken(g)).count(),
            static0.len()
        );
        let run = Enumeration::new(&prep, &g, &plan, &all);
        let hook = Hook::default();
        let got_b = b.run(&run, (false, true), Vec::new(), &hook)?.grasps;
        let mut union: Vec<Grasp> = kept.into_iter().chain(got_b.iter().copied()).collect();
        union.sort_by_key(|g| g.quadruple);
        assert_eq!(union, whole);
        let again = Handout::open(&store, &plan, (1, 1, 2))?;
        assert_eq!(
            again.run(&run, (false, false), Vec::new(), &hook)?.grasps,
            got_b
        );
        Ok(())
    }
}
