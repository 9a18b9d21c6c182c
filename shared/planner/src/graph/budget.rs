//! Limits of one graph build: wall time and memory, the enumeration's
//! [`Budget`](crate::grasp::budget::Budget) applied to the nodes and edges. The nodes
//! are counted before any edge is built; the edges are metered layer by layer, and once
//! a limit is passed the remaining layers are skipped and the build ends with an error
//! that says which limit and how far it got: never an abort or an OOM kill.

use super::csr::CsrError;
use crate::grasp::budget::{Budget, Limit};
use crate::ics::Ics;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;
use thiserror::Error;

/// Bytes one node takes in the graph (node, its CSR offset, its share of the layout).
pub const NODE_BYTES: u64 = std::mem::size_of::<super::nodes::Node>() as u64 + 8;

/// Bytes one edge takes while the rows are built and once they are concatenated.
pub const EDGE_BYTES: u64 = 8;

/// Bytes one grasp's region takes.
pub const REGION_BYTES: u64 = std::mem::size_of::<Ics>() as u64;

/// A graph build that ran past its budget.
#[derive(Debug, Clone, PartialEq, Error)]
#[error(
    "the manipulation graph stopped at the {limit}: {nodes} nodes, {edges} edges built \
     ({mib:.0} MiB) after {seconds:.1} s; raise the limit, use a smaller grid, or plan on \
     fewer grasps",
    mib = *bytes as f64 / (1u64 << 20) as f64
)]
pub struct OverBudget {
    /// The limit passed.
    pub limit: Limit,
    /// Nodes of the graph.
    pub nodes: u64,
    /// Edges built when it stopped.
    pub edges: u64,
    /// Bytes the nodes, regions and edges took.
    pub bytes: u64,
    /// Wall time of the build when it stopped.
    pub seconds: f64,
}

/// Why a graph could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GraphBuildError {
    /// The edges do not make a valid CSR.
    #[error(transparent)]
    Csr(#[from] CsrError),
    /// A limit of the budget was reached.
    #[error(transparent)]
    OverBudget(#[from] OverBudget),
    /// The grasps are those of a partial enumeration.
    #[error(
        "the enumeration stopped early ({} after {:.1} s, {} of {} work units): a graph over \
         part of the grasps would miss edges; raise the limit or use a smaller grid",
        .0.limit, .0.seconds, .0.units_done, .0.units_total
    )]
    Partial(crate::grasp::budget::Partial),
    /// More nodes than a 32-bit node index can name.
    #[error("the manipulation graph would have {0} nodes, more than 2^32 − 1")]
    TooManyNodes(u64),
}

/// Watches one build against a [`Budget`] (its grasp limit does not apply).
#[derive(Debug)]
pub struct GraphMeter {
    budget: Budget,
    start: Instant,
    fixed: u64,
    nodes: u64,
    edges: AtomicU64,
    stopped: AtomicBool,
}

impl GraphMeter {
    /// A meter from now on.
    pub fn new(budget: Budget) -> Self {
        GraphMeter {
            budget,
            start: Instant::now(),
            fixed: 0,
            nodes: 0,
            edges: AtomicU64::new(0),
            stopped: AtomicBool::new(false),
        }
    }

    /// Counts the nodes and regions before they are laid out; the error when they alone
    /// pass the memory limit.
    pub fn nodes(&mut self, nodes: u64, regions: u64) -> Result<(), OverBudget> {
        self.nodes = nodes;
        self.fixed = nodes * NODE_BYTES + regions * REGION_BYTES;
        match self.limit() {
            Some(limit) => Err(self.over(limit)),
            None => Ok(()),
        }
    }

    /// Counts `n` more edges; false (and every later call false) once a limit is passed.
    pub fn add_edges(&self, n: u64) -> bool {
        if self.stopped.load(Ordering::Relaxed) {
            return false;
        }
        self.edges.fetch_add(n, Ordering::Relaxed);
        if self.limit().is_some() {
            self.stopped.store(true, Ordering::Relaxed);
            return false;
        }
        true
    }

    /// The limit passed, if any.
    pub fn limit(&self) -> Option<Limit> {
        let bytes = self.bytes();
        if self.budget.max_memory.is_some_and(|m| bytes > m) {
            return Some(Limit::Memory);
        }
        let secs = self.start.elapsed().as_secs_f64();
        if self.budget.max_seconds.is_some_and(|s| secs > s) {
            return Some(Limit::Time);
        }
        None
    }

    /// The error for the limit passed, or `None` when the build stayed within budget.
    pub fn verdict(&self) -> Option<OverBudget> {
        self.stopped
            .load(Ordering::Relaxed)
            .then(|| self.limit().unwrap_or(Limit::Memory))
            .map(|l| self.over(l))
    }

    fn bytes(&self) -> u64 {
        self.fixed + self.edges.load(Ordering::Relaxed) * EDGE_BYTES
    }

    fn over(&self, limit: Limit) -> OverBudget {
        OverBudget {
            limit,
            nodes: self.nodes,
            edges: self.edges.load(Ordering::Relaxed),
            bytes: self.bytes(),
            seconds: self.start.elapsed().as_secs_f64(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::ManipulationGraph;
    use crate::grasp::enumerate::enumerate;
    use crate::{EnumerateOptions, Gripper, PreparedPart};
    use pingrip_geometry::mesh::{LoadOptions, load_part};

    fn grasps() -> (PreparedPart, Gripper, Vec<crate::grasp::Grasp>) {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../deploy/parts/poly10.obj");
        let part = load_part(&path, &LoadOptions::default()).expect("bundled part");
        let g = Gripper {
            grid: 5,
            ..Gripper::default()
        };
        let prep = PreparedPart::new(&part, &g);
        let set = enumerate(&prep, &g, &EnumerateOptions::paper());
        (prep, g, set.grasps)
    }

    fn memory(bytes: u64) -> Budget {
        Budget {
            max_memory: Some(bytes),
            ..Budget::UNLIMITED
        }
    }

    /// Within an ample budget the graph is the unlimited one; below the nodes' own size
    /// the build stops before any edge; between that and the whole graph it stops on the
    /// edges, having built fewer than all of them.
    #[test]
    fn the_memory_limit_stops_the_build_where_it_says() {
        let (prep, g, grasps) = grasps();
        let full = ManipulationGraph::build(&prep, grasps.clone(), &g).expect("builds");
        let (nodes, edges) = (u64::from(full.num_nodes()), full.edges.num_edges() as u64);
        assert!(edges > 1000, "{edges} edges: too few to test");
        let fixed = nodes * NODE_BYTES + grasps.len() as u64 * REGION_BYTES;
        let whole = fixed + edges * EDGE_BYTES;

        let ample = ManipulationGraph::build_within(&prep, grasps.clone(), &g, memory(whole))
            .expect("the whole graph fits its own size");
        assert_eq!(ample.edges, full.edges);

        let err = ManipulationGraph::build_within(&prep, grasps.clone(), &g, memory(fixed - 1))
            .expect_err("the nodes alone pass the limit");
        let GraphBuildError::OverBudget(over) = err else {
            panic!("{err}")
        };
        assert_eq!(
            (over.limit, over.nodes, over.edges),
            (Limit::Memory, nodes, 0)
        );

        let half = fixed + edges / 2 * EDGE_BYTES;
        let err = ManipulationGraph::build_within(&prep, grasps, &g, memory(half))
            .expect_err("half the edges' memory is not enough");
        let GraphBuildError::OverBudget(over) = err else {
            panic!("{err}")
        };
        assert_eq!(over.limit, Limit::Memory);
        assert!(over.edges > edges / 2 && over.edges < edges, "{over:?}");
        assert!(over.to_string().contains("memory limit"), "{over}");
    }

    /// A time limit already passed stops the build before its first layer of edges.
    #[test]
    fn a_passed_time_limit_stops_the_build() {
        let (prep, g, grasps) = grasps();
        let budget = Budget {
            max_seconds: Some(0.0),
            ..Budget::UNLIMITED
        };
        let err = ManipulationGraph::build_within(&prep, grasps, &g, budget).expect_err("0 s");
        assert!(
            matches!(
                err,
                GraphBuildError::OverBudget(OverBudget {
                    limit: Limit::Time,
                    edges: 0,
                    ..
                })
            ),
            "{err}"
        );
    }
}
