//! The graphs a replica holds: loaded from the job store on first use, kept with a
//! goal-tree cache for repeated goals.
use std::collections::HashMap;

use pingrip_planner::Gripper;
use pingrip_planner::ManipulationGraph;
use pingrip_planner::Plan;
use pingrip_planner::search::{TreeCache, dijkstra_path};
use pingrip_store::{JobStore, StoreError};
use pingrip_wire::ErrorCode;

/// A graph ready for queries.
#[derive(Debug)]
pub struct Loaded {
    /// The graph.
    pub graph: ManipulationGraph,
    /// Its gripper.
    pub gripper: Gripper,
    cache: TreeCache,
}

/// The graphs of this replica.
#[derive(Debug)]
pub struct Graphs {
    store: JobStore,
    graphs: HashMap<u64, Loaded>,
    capacity: usize,
}

/// A query that has no plan: the wire code and a message.
pub type QueryError = (ErrorCode, String);

/// How a plan is searched.
pub fn plan(l: &mut Loaded, from: u32, to: u32, fastest: bool) -> Result<Plan, QueryError> {
    let n = l.graph.num_nodes();
    for (what, v) in [("start", from), ("goal", to)] {
        if v >= n {
            return Err((
                ErrorCode::NotFound,
                format!("{what} node {v} is not in the graph ({n} nodes)"),
            ));
        }
    }
    let path = if fastest {
        let (g, gr) = (&l.graph, &l.gripper);
        dijkstra_path(&g.edges, from, to, |a, b| {
            pingrip_planner::step_seconds(g, gr, a, b)
        })
        .map(|(_, p)| p)
    } else {
        l.cache.path(from, to)
    };
    let path = path.ok_or_else(|| {
        (
            ErrorCode::Infeasible,
            format!("no plan from node {from} to node {to}"),
        )
    })?;
    Ok(pingrip_planner::plan_from_path(&l.graph, &l.gripper, path))
}

impl Graphs {
    /// Holds up to `capacity` graphs of `store`.
    pub fn new(store: JobStore, capacity: usize) -> Self {
        Self {
            store,
            graphs: HashMap::new(),
            capacity: capacity.max(1),
        }
    }

    /// The graph of job `id`, if held.
    pub fn get(&mut self, id: u64) -> Option<&mut Loaded> {
        self.graphs.get_mut(&id)
    }

    /// Holds `loaded` as graph `id` (evicting one when full).
    pub fn insert(&mut self, id: u64, loaded: Loaded) {
        if self.graphs.len() >= self.capacity
            && !self.graphs.contains_key(&id)
            && let Some(k) = self.graphs.keys().next().copied()
        {
            self.graphs.remove(&k);
        }
        self.graphs.insert(id, loaded);
    }

    /// The job store.
    pub fn store(&self) -> &JobStore {
        &self.store
    }
}

/// How long a load waits for the artifact of a graph that is built and published but
/// not yet saved (graph-build saves it right after publishing; longer only when
/// graph-build died in between and rebuilds it after its restart).
pub const ARTIFACT_WAIT: std::time::Duration = std::time::Duration::from_secs(30);

/// Loads graph `id` from `store` (slow: recomputes the regions; run it off the loop).
pub fn load(store: &JobStore, id: u64) -> Result<Loaded, QueryError> {
    if !store.has_job(id) {
        return Err((
            ErrorCode::NotFound,
            format!("graph {id} is unknown (no such job)"),
        ));
    }
    // graph-build publishes a graph before it saves the artifact (`built` marks that
    // window): wait for the file rather than answer "not built yet".
    let since = std::time::Instant::now();
    while !store.artifact_path(id).is_file() {
        if !store.is_built(id) || since.elapsed() > ARTIFACT_WAIT {
            return Err((ErrorCode::NotFound, format!("graph {id} is not built yet")));
        }
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    let internal = |e: StoreError| (ErrorCode::Internal, e.to_string());
    let job = store.read_job(id).map_err(internal)?;
    let (_, graph) = store.load_graph(&job).map_err(internal)?;
    let cache = TreeCache::new(&graph.edges, 16);
    Ok(Loaded {
        graph,
        gripper: job.meta.gripper,
        cache,
    })
}
