//! The demo's job through the running cell: submitted, waited for until the graph is
//! received, then until the services have persisted it.

#[allow(clippy::wildcard_imports)] // the bench's own imports
use super::*;

/// One job through the cell: (job, graph CSR, total time, time to "accepted", phase times).
pub(crate) struct JobRun {
    pub(crate) job: u64,
    /// Grasps the shards reported.
    pub(crate) grasps: u64,
    pub(crate) offsets: Vec<u32>,
    pub(crate) targets: Vec<u32>,
    pub(crate) total: Duration,
    pub(crate) accepted: Duration,
    pub(crate) phases: Vec<(JobPhase, u32, Duration)>,
    /// Until path-search answered a first plan query on the job's graph (sent the
    /// moment the graph was received; since submit).
    pub(crate) first_plan: Duration,
    /// Until the job store records the graph as published and saved (after the graph
    /// was received: the services persist off the critical path). Not in `total`; the
    /// bench waits for it so that the in-process run that follows has the cores.
    pub(crate) persisted: Duration,
}

impl JobRun {
    /// Accepted, last `ShardDone`, `Building`, `Ready`, graph received (since submit).
    pub(crate) fn milestones(&self) -> [Duration; 5] {
        let last = |phase: JobPhase| {
            self.phases
                .iter()
                .filter(|(p, _, _)| *p == phase)
                .map(|(_, _, t)| *t)
                .max()
                .unwrap_or_default()
        };
        [
            self.accepted,
            last(JobPhase::ShardDone),
            last(JobPhase::Building),
            last(JobPhase::Ready),
            self.total,
        ]
    }
}

pub(crate) fn through_services(
    client: &mut Client,
    store: &JobStore,
    bytes: &[u8],
    gripper: &Gripper,
) -> JobRun {
    let spec = JobSpec {
        name: "tetrahedron",
        bytes,
        format: PartFormat::Obj,
        gripper,
    };
    let t = Instant::now();
    let job = client
        .submit(&spec, Duration::from_secs(60))
        .expect("submit");
    let accepted = t.elapsed();
    let mut phases = Vec::new();
    let result = client
        .wait_graph(job, Duration::from_secs(120), |p| {
            phases.push((p.phase, p.shard, accepted + p.elapsed))
        })
        .expect("the graph");
    let total = t.elapsed();
    // A first plan at once: one edge of the received graph (a one-step plan), so the
    // time is path-search having the graph, not the search.
    let (offsets, targets) = (&result.offsets, &result.targets);
    let from = (0..offsets.len().saturating_sub(1))
        .find(|&n| offsets[n + 1] > offsets[n])
        .expect("a graph with an edge");
    let to = targets[offsets[from] as usize];
    client
        .plan(job, from as u32, to, false, Duration::from_secs(60))
        .expect("the first plan");
    let first_plan = t.elapsed();
    let deadline = Instant::now() + Duration::from_secs(30);
    while !(store.is_published(job) && (0..2).all(|s| !store.is_pending(job, s))) {
        assert!(
            Instant::now() < deadline,
            "job {job} not persisted within 30 s"
        );
        std::thread::sleep(Duration::from_micros(500));
    }
    JobRun {
        job,
        grasps: result.grasp_count,
        offsets: result.offsets.to_vec(),
        targets: result.targets.to_vec(),
        total,
        accepted,
        phases,
        first_plan,
        persisted: t.elapsed(),
    }
}
