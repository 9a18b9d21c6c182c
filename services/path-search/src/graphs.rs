//! The graphs a replica holds: loaded from the job store on first use, kept with a
//! goal-tree cache for repeated goals.
use std::collections::HashMap;

use pingrip_grasp_enum::store::{JobStore, StoreError};
use pingrip_planner::Gripper;
use pingrip_planner::graph::ManipulationGraph;
use pingrip_planner::plan::{self, Plan};
use pingrip_planner::search::{TreeCache, dijkstra_path};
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
        dijkstra_path(&g.edges, from, to, |a, b| plan::step_seconds(g, gr, a, b)).map(|(_, p)| p)
    } else {
        l.cache.path(from, to)
    };
    let path = path.ok_or_else(|| {
        (
            ErrorCode::Infeasible,
            format!("no plan from node {from} to node {to}"),
        )
    })?;
    Ok(plan::plan_from_path(&l.graph, &l.gripper, path))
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

    /// The graph of job `id`, loaded from the store if needed.
    pub fn get(&mut self, id: u64) -> Result<&mut Loaded, QueryError> {
        if !self.graphs.contains_key(&id) {
            let loaded = self.load(id)?;
            if self.graphs.len() >= self.capacity
                && let Some(k) = self.graphs.keys().next().copied()
            {
                self.graphs.remove(&k);
            }
            self.graphs.insert(id, loaded);
        }
        self.graphs
            .get_mut(&id)
            .ok_or((ErrorCode::Internal, "graph vanished".into()))
    }

    fn load(&self, id: u64) -> Result<Loaded, QueryError> {
        if !self.store.has_job(id) {
            return Err((
                ErrorCode::NotFound,
                format!("graph {id} is unknown (no such job)"),
            ));
        }
        if !self.store.artifact_path(id).is_file() {
            return Err((ErrorCode::NotFound, format!("graph {id} is not built yet")));
        }
        let internal = |e: StoreError| (ErrorCode::Internal, e.to_string());
        let job = self.store.read_job(id).map_err(internal)?;
        let (_, graph) = self.store.load_graph(&job).map_err(internal)?;
        let cache = TreeCache::new(&graph.edges, 16);
        Ok(Loaded {
            graph,
            gripper: job.meta.gripper,
            cache,
        })
    }
}
