//! The regions (ICS/δ*) of a job's grasps, computed while its shards arrive.
//!
//! A grasp's region depends on that grasp alone, so the work can start with the first
//! complete shard. Its pieces (the batches) are queued here, and a background thread
//! works through the queue while the other shards still enumerate: with one shard in
//! and another still running, a core is free. When every shard is in, the build stops
//! the thread ([`JobRegions::take`]) and computes the rest on all its threads while it
//! writes the merged regions in place ([`regions_by`]). The regions are those of
//! [`regions`] on each piece, so the graph is the in-process one.
use std::collections::{BTreeMap, VecDeque};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};

use pingrip_grasp_enum::store::{JobStore, StoredJob};
use pingrip_planner::graph::nodes::regions;
#[cfg(doc)]
use pingrip_planner::graph::nodes::regions_by;
use pingrip_planner::ics::Ics;
use pingrip_planner::{Grasp, PreparedPart};

/// A complete shard's grasps, in pieces (shared with the shard collection).
pub type Pieces = Arc<Vec<Vec<Grasp>>>;

/// A job's part, read once from the store and prepared for the gripper of the job.
#[derive(Debug)]
pub struct Prepared {
    /// The stored job (part and meta).
    pub stored: StoredJob,
    /// The part prepared for the job's gripper.
    pub prep: PreparedPart,
}

/// The regions of one job's grasps, piece by piece.
#[derive(Debug, Clone)]
pub struct JobRegions {
    inner: Arc<Inner>,
}

#[derive(Debug)]
struct Inner {
    store: JobStore,
    job: u64,
    /// Read on first use; a failed read is retried by the next caller (the job may
    /// still be being stored when its first batches arrive).
    part: Mutex<Option<Arc<Prepared>>>,
    state: Mutex<State>,
    /// Signalled whenever the last running piece finishes.
    idle: Condvar,
}

#[derive(Debug, Default)]
struct State {
    /// (shard, piece) not yet claimed.
    queue: VecDeque<(u32, usize)>,
    pieces: BTreeMap<u32, Pieces>,
    done: BTreeMap<(u32, usize), Vec<Ics>>,
    /// Pieces claimed and not yet done.
    running: usize,
    /// Set by [`JobRegions::take`]: nothing more is claimed.
    stopped: bool,
    error: Option<String>,
}

/// Regions computed so far, per shard: per piece, `None` when not computed.
pub type ShardRegions = BTreeMap<u32, Vec<Option<Vec<Ics>>>>;

impl JobRegions {
    /// Nothing queued yet; the part of `job` is read from `store` when first needed.
    pub fn new(store: JobStore, job: u64) -> Self {
        Self {
            inner: Arc::new(Inner {
                store,
                job,
                part: Mutex::new(None),
                state: Mutex::new(State::default()),
                idle: Condvar::new(),
            }),
        }
    }

    /// Queues the pieces of a complete shard (a shard already queued is ignored).
    /// With a `pool`, one of its threads starts on the queue at once.
    pub fn add_shard(&self, shard: u32, pieces: Pieces, pool: Option<&rayon::ThreadPool>) {
        {
            let mut st = self.inner.lock();
            if st.pieces.contains_key(&shard) {
                return;
            }
            for (i, p) in pieces.iter().enumerate() {
                if !p.is_empty() {
                    st.queue.push_back((shard, i));
                }
            }
            st.pieces.insert(shard, pieces);
        }
        if let Some(pool) = pool {
            let inner = Arc::clone(&self.inner);
            pool.spawn(move || inner.work());
        }
    }

    /// The job's prepared part (waits while another thread reads it).
    pub fn prepared(&self) -> Result<Arc<Prepared>, String> {
        self.inner.prepared()
    }

    /// Stops the background work, waits for the piece it holds, and returns the
    /// regions computed so far, for every queued shard.
    pub fn take(&self) -> Result<ShardRegions, String> {
        let mut st = self.inner.lock();
        st.stopped = true;
        while st.running > 0 {
            st = self.inner.idle.wait(st).unwrap_or_else(|p| p.into_inner());
        }
        if let Some(e) = st.error.take() {
            return Err(e);
        }
        let st = &mut *st;
        let mut out = ShardRegions::new();
        for (&shard, pieces) in &st.pieces {
            let per_piece = (0..pieces.len())
                .map(|i| st.done.remove(&(shard, i)))
                .collect();
            out.insert(shard, per_piece);
        }
        Ok(out)
    }
}

impl Inner {
    fn lock(&self) -> MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn prepared(&self) -> Result<Arc<Prepared>, String> {
        let mut part = self.part.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(p) = &*part {
            return Ok(Arc::clone(p));
        }
        let stored = self.store.read_job(self.job).map_err(|e| e.to_string())?;
        let prep = PreparedPart::new(&stored.part, &stored.meta.gripper);
        let p = Arc::new(Prepared { stored, prep });
        *part = Some(Arc::clone(&p));
        Ok(p)
    }

    /// Claims and computes queued pieces until the queue is empty or the work is
    /// stopped. A panic is kept for [`JobRegions::take`]; a part that cannot be read
    /// yet leaves the work to the build.
    fn work(&self) {
        let Ok(prepared) = self.prepared() else {
            return;
        };
        let step = prepared.stored.meta.gripper.step();
        loop {
            let (key, pieces) = {
                let mut st = self.lock();
                if st.stopped {
                    return;
                }
                let Some(key) = st.queue.pop_front() else {
                    return;
                };
                st.running += 1;
                (key, Arc::clone(&st.pieces[&key.0]))
            };
            let computed = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                regions(&prepared.prep, &pieces[key.1], step)
            }));
            let mut st = self.lock();
            match computed {
                Ok(r) => {
                    st.done.insert(key, r);
                }
                Err(_) => {
                    st.error.get_or_insert_with(|| {
                        format!(
                            "computing the regions of shard {} piece {} panicked",
                            key.0, key.1
                        )
                    });
                }
            }
            st.running -= 1;
            if st.running == 0 {
                self.idle.notify_all();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pingrip_grasp_enum::merge::merge_runs;
    use pingrip_grasp_enum::store::JobMeta;
    use pingrip_planner::graph::nodes::regions_by;
    use pingrip_planner::grasp::enumerate::enumerate;
    use pingrip_planner::{EnumerateOptions, Gripper, Pruning};

    const PART: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../deploy/parts/tetrahedron.obj"
    );

    #[test]
    fn regions_computed_early_in_pieces_are_the_regions_of_the_merged_grasps() {
        let dir = tempfile::tempdir().expect("temp dir");
        let store = JobStore::open(dir.path()).expect("store");
        let bytes = std::fs::read(PART).expect("the tetrahedron");
        let gripper = Gripper {
            grid: 4,
            ..Gripper::default()
        };
        let shards = 3u32;
        let meta = JobMeta {
            name: "tetrahedron".into(),
            format: "obj".into(),
            gripper: gripper.clone(),
            shard_count: shards,
        };
        store.write_job(7, &meta, &bytes).expect("write the job");
        let stored = store.read_job(7).expect("read the job");
        let prep = PreparedPart::new(&stored.part, &gripper);
        let shard = |s: u32| -> Vec<Grasp> {
            let opts = EnumerateOptions {
                pruning: Pruning::ProjectionShell,
                shard: Some((s, shards)),
            };
            enumerate(&prep, &gripper, &opts, false, None)
                .grasps
                .into_iter()
                .filter(|g| g.feasibility.feasible)
                .collect()
        };
        let all: Vec<Vec<Grasp>> = (0..shards).map(shard).collect();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("pool");
        // Piece lengths, cycled from a different start in each round (0: an empty piece).
        let lens = [0usize, 1, 37, 128, 299, 5, 64];
        for round in 0..6 {
            // Each shard cut into pieces, shards added in a rotated order, some with the
            // background thread, the rest only at the end.
            let mut k = round;
            let pieces: Vec<Pieces> = all
                .iter()
                .map(|s| {
                    let mut rest = s.as_slice();
                    let mut out = Vec::new();
                    while !rest.is_empty() {
                        k += 1;
                        let (a, b) = rest.split_at(lens[k % lens.len()].min(rest.len()));
                        out.push(a.to_vec());
                        rest = b;
                    }
                    Arc::new(out)
                })
                .collect();
            let r = JobRegions::new(store.clone(), 7);
            let mut order: Vec<u32> = (0..shards).collect();
            order.rotate_left(round % shards as usize);
            for &s in order.iter().take(2) {
                let bg = ((s as usize + round) % 2 == 0).then_some(&pool);
                r.add_shard(s, Arc::clone(&pieces[s as usize]), bg);
            }
            for (s, p) in pieces.iter().enumerate() {
                r.add_shard(s as u32, Arc::clone(p), None);
            }
            let mut early = r.take().expect("regions");
            let refs: Vec<&[Vec<Grasp>]> = pieces.iter().map(|p| p.as_slice()).collect();
            let runs = merge_runs(&refs).expect("shards in quadruple order");
            let merged = pingrip_grasp_enum::merge::gather(&runs, &refs);
            let early: Vec<Vec<Option<Vec<Ics>>>> = (0..shards)
                .map(|s| early.remove(&s).expect("every shard"))
                .collect();
            // Every computed piece holds the regions of its grasps.
            for (s, per_piece) in early.iter().enumerate() {
                for (p, r) in per_piece.iter().enumerate() {
                    if let Some(r) = r {
                        assert_eq!(r, &regions(&prep, &pieces[s][p], gripper.step()));
                    }
                }
            }
            let order: Vec<(usize, usize, usize)> = runs
                .iter()
                .flat_map(|r| (r.from..r.from + r.len).map(move |i| (r.shard, r.piece, i)))
                .collect();
            let got = regions_by(
                &prep,
                order.len(),
                gripper.step(),
                |i| &refs[order[i].0][order[i].1][order[i].2],
                |i| {
                    early[order[i].0][order[i].1]
                        .as_ref()
                        .map(|v| &v[order[i].2])
                },
            );
            assert!(!merged.is_empty());
            assert_eq!(
                got,
                regions(&prep, &merged, gripper.step()),
                "round {round}"
            );
        }
    }

    #[test]
    fn a_job_not_stored_yet_is_read_once_it_is() {
        let dir = tempfile::tempdir().expect("temp dir");
        let store = JobStore::open(dir.path()).expect("store");
        let r = JobRegions::new(store.clone(), 8);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("pool");
        r.add_shard(0, Arc::new(vec![]), Some(&pool));
        assert!(r.prepared().is_err(), "no job 8 yet");
        let meta = JobMeta {
            name: "tetrahedron".into(),
            format: "obj".into(),
            gripper: Gripper::default(),
            shard_count: 1,
        };
        store
            .write_job(8, &meta, &std::fs::read(PART).expect("the tetrahedron"))
            .expect("write the job");
        assert!(r.prepared().is_ok(), "read now");
        assert_eq!(r.take().expect("nothing failed").len(), 1);
    }
}
