//! The graphs a replica holds, each with its search index: the node and grasp records
//! read in the samples graph-build published (kept borrowed, not copied), or, after a
//! restart of this replica, the graph read back from its artifact.
use std::collections::HashMap;

pub use pingrip_graph_feed::Table;
use pingrip_graph_feed::split_edges;
use pingrip_planner::search::{TreeCache, dijkstra_path};
use pingrip_planner::{Csr, Gripper, ManipulationGraph, NodeTable, Plan};
use pingrip_store::{JobStore, StoreError};
use pingrip_wire::ErrorCode;

/// A query that has no plan: the wire code and a message.
pub type QueryError = (ErrorCode, String);

/// Goal trees kept per graph.
const GOAL_TREES: usize = 16;

/// The search index of a graph: its edges (Dijkstra) and the goal-tree cache over their
/// reverse. Built off the loop ([`Index::new`]).
#[derive(Debug)]
pub struct Index {
    /// Edges s → s′.
    pub edges: Csr,
    cache: TreeCache,
}

impl Index {
    /// The index of `edges`.
    pub fn new(edges: Csr) -> Self {
        let cache = TreeCache::new(&edges, GOAL_TREES);
        Self { edges, cache }
    }
}

/// A graph ready for queries.
#[derive(Debug)]
pub struct Loaded {
    /// The nodes.
    pub table: Table,
    /// The gripper the graph was built for.
    pub gripper: Gripper,
    /// Edges and goal trees.
    pub index: Index,
}

/// A graph read back from its artifact, with its index (made on the worker).
#[derive(Debug)]
pub struct FromArtifact {
    /// The graph, its edges moved to the index.
    pub graph: ManipulationGraph,
    /// Its gripper.
    pub gripper: Gripper,
    /// Its index.
    pub index: Index,
}

impl From<FromArtifact> for Loaded {
    fn from(a: FromArtifact) -> Self {
        Loaded {
            table: Table::Artifact(Box::new(a.graph)),
            gripper: a.gripper,
            index: a.index,
        }
    }
}

/// Searches a plan from `from` to `to`: the fewest regrasps through the goal-tree cache,
/// or with `fastest` the shortest actuation time (Dijkstra).
pub fn plan(l: &mut Loaded, from: u32, to: u32, fastest: bool) -> Result<Plan, QueryError> {
    let n = l.table.num_nodes();
    for (what, v) in [("start", from), ("goal", to)] {
        if v >= n {
            return Err((
                ErrorCode::NotFound,
                format!("{what} node {v} is not in the graph ({n} nodes)"),
            ));
        }
    }
    let path = if fastest {
        let (t, gr) = (&l.table, &l.gripper);
        dijkstra_path(&l.index.edges, from, to, |a, b| {
            pingrip_planner::step_seconds(t, gr, a, b)
        })
        .map(|(_, p)| p)
    } else {
        l.index.cache.path(from, to)
    };
    let path = path.ok_or_else(|| {
        (
            ErrorCode::Infeasible,
            format!("no plan from node {from} to node {to}"),
        )
    })?;
    Ok(pingrip_planner::plan_from_path(&l.table, &l.gripper, path))
}

/// The graphs of this replica, by job.
#[derive(Debug)]
pub struct Graphs {
    graphs: HashMap<u64, Loaded>,
    /// Arrival order, oldest first (the one evicted when full).
    order: Vec<u64>,
    capacity: usize,
}

impl Graphs {
    /// Holds up to `capacity` graphs.
    pub fn new(capacity: usize) -> Self {
        Self {
            graphs: HashMap::new(),
            order: Vec::new(),
            capacity: capacity.max(1),
        }
    }

    /// The graph of job `id`, if held.
    pub fn get(&mut self, id: u64) -> Option<&mut Loaded> {
        self.graphs.get_mut(&id)
    }

    /// Whether graph `id` is held.
    pub fn contains(&self, id: u64) -> bool {
        self.graphs.contains_key(&id)
    }

    /// Holds `loaded` as graph `id`, evicting the oldest when full (its samples go back
    /// to the publisher).
    pub fn insert(&mut self, id: u64, loaded: Loaded) {
        self.order.retain(|&k| k != id);
        while self.graphs.len() >= self.capacity && !self.graphs.contains_key(&id) {
            let Some(oldest) = (!self.order.is_empty()).then(|| self.order.remove(0)) else {
                break;
            };
            self.graphs.remove(&oldest);
        }
        self.order.push(id);
        self.graphs.insert(id, loaded);
    }
}

/// How long a load waits for the artifact of a graph that is built and published but
/// not yet saved. Only a replica that missed the graph's samples loads it (it restarted
/// since); graph-build saves the artifact right after publishing, later only when it
/// died in between and rebuilds it after its restart.
pub const ARTIFACT_WAIT: std::time::Duration = std::time::Duration::from_secs(30);

/// Loads graph `id` from `store` and indexes it (slow: recomputes the regions; run it off
/// the loop).
pub fn load(store: &JobStore, id: u64) -> Result<FromArtifact, QueryError> {
    if !store.has_job(id) {
        return Err((
            ErrorCode::NotFound,
            format!("graph {id} is unknown (no such job)"),
        ));
    }
    if !store.await_artifact(id, ARTIFACT_WAIT) {
        return Err((ErrorCode::NotFound, format!("graph {id} is not built yet")));
    }
    let internal = |e: StoreError| (ErrorCode::Internal, e.to_string());
    let job = store.read_job(id).map_err(internal)?;
    let (_, graph) = store.load_graph(&job).map_err(internal)?;
    // The table reads the graph's nodes and grasps; its edges move to the index.
    let (graph, edges) = split_edges(graph);
    Ok(FromArtifact {
        graph,
        gripper: job.meta.gripper,
        index: Index::new(edges),
    })
}
