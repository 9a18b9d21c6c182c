//! The manipulation graph (section 3.2): nodes are grasps shifted over the plate, an
//! edge s → s′ means the pose of s lies in the maximal ICS of s′, so opening to δ*′,
//! swapping the pins and closing to δ′0 moves the part from s to s′.
//!
//! - [`nodes`]: node layout and layers, ICS of every grasp.
//! - [`build`]: edges by 3-D dominance, and the brute-force reference; `hits`: the
//!   edge blocks of the dominance pairs, written as rows.
//! - [`csr`]: compact adjacency; [`rows`]: the per-worker rows it is assembled from;
//!   [`concat`](mod@concat): their concatenation into the CSR.
//! - [`persist`]: the versioned artifact.
//! - [`budget`]: the time and memory limits of a build.

pub mod budget;
pub mod build;
pub mod concat;
pub mod csr;
mod hits;
pub mod nodes;
pub mod persist;
pub mod rows;

use crate::grasp::Grasp;
use crate::grasp::budget::Budget;
use crate::gripper::Gripper;
use crate::ics::Ics;
use crate::prepared::PreparedPart;
use budget::{GraphBuildError, GraphMeter};
use csr::Csr;
use nodes::NodeSet;
use std::time::{Duration, Instant};

/// How long each phase of a build took.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BuildTimes {
    /// δ* of every grasp.
    pub ics: Duration,
    /// Node layout and layers (laid out while the regions are computed).
    pub nodes: Duration,
    /// Dominance and CSR.
    pub edges: Duration,
}

/// The manipulation graph of a grasp set on one gripper.
#[derive(Debug, Clone)]
pub struct ManipulationGraph {
    /// The grasps the nodes refer to (the feasible ones unless built for `--paper`).
    pub grasps: Vec<Grasp>,
    /// The maximal ICS of each grasp.
    pub regions: Vec<Ics>,
    /// Nodes and layers.
    pub nodes: NodeSet,
    /// Edges s → s′.
    pub edges: Csr,
    /// Phase times of the build (zero when loaded).
    pub times: BuildTimes,
}

impl ManipulationGraph {
    /// Builds the graph: ICS of every grasp, every shift, every edge.
    pub fn build(
        prep: &PreparedPart,
        grasps: Vec<Grasp>,
        gripper: &Gripper,
    ) -> Result<Self, GraphBuildError> {
        Self::build_within(prep, grasps, gripper, Budget::UNLIMITED)
    }

    /// [`ManipulationGraph::build`] within `budget` (its time and memory limits; the
    /// memory counts the nodes, regions and edges): past a limit, the error says which
    /// and how far the build got.
    pub fn build_within(
        prep: &PreparedPart,
        grasps: Vec<Grasp>,
        gripper: &Gripper,
        budget: Budget,
    ) -> Result<Self, GraphBuildError> {
        let mut meter = GraphMeter::new(budget);
        let list = &grasps[..];
        let step = gripper.step();
        let count = NodeSet::count(list, gripper.grid);
        if count > u64::from(u32::MAX) {
            return Err(GraphBuildError::TooManyNodes(count));
        }
        meter.nodes(count, grasps.len() as u64)?;
        // The node layout does not need the regions: lay it out while they are computed.
        let ((regions, t_ics), (nodes, t_nodes)) = rayon::join(
            || {
                let t = Instant::now();
                let regions = nodes::regions(prep, list, step);
                (regions, t.elapsed())
            },
            || {
                let t = Instant::now();
                (NodeSet::new(list, gripper.grid), t.elapsed())
            },
        );
        let t = Instant::now();
        let edges = build::build_rows(list, &regions, &nodes, &meter)?.into_csr();
        let times = BuildTimes {
            ics: t_ics,
            nodes: t_nodes,
            edges: t.elapsed(),
        };
        Ok(ManipulationGraph {
            grasps,
            regions,
            nodes,
            edges,
            times,
        })
    }

    /// Number of nodes.
    pub fn num_nodes(&self) -> u32 {
        self.nodes.nodes.len() as u32
    }

    /// Distinct prototypes (layers).
    pub fn num_layers(&self) -> usize {
        self.nodes.layers.len()
    }
}
