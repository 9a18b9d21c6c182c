//! `plan --reach NODE`: what one node can reach, and the weakly connected components of
//! every bottom support. Serialised as the schema `pingrip/reach@1`.

use std::collections::{BTreeMap, BTreeSet};

use pingrip_planner::ManipulationGraph;
use pingrip_planner::node_pose;
use pingrip_planner::search::reachable_from;
use serde::Serialize;

/// The schema name and version.
pub const SCHEMA: &str = "pingrip/reach@1";

/// The reachability report of one node.
#[derive(Debug, Clone, Serialize)]
pub struct Reach {
    /// Always [`SCHEMA`].
    pub schema: &'static str,
    /// The node.
    pub node: u32,
    /// Its bottom support (regrasps never change it).
    pub bottom: u32,
    /// Nodes it can reach, itself included.
    pub reachable: usize,
    /// Distinct poses (x, y, θ) among them (nodes of different grasps may share one).
    pub poses: usize,
    /// The size of its weakly connected component.
    pub component: usize,
    /// The reachable nodes, increasing.
    pub nodes: Vec<u32>,
    /// Every bottom support with nodes, increasing.
    pub per_bottom: Vec<BottomReach>,
}

/// The nodes and components of one bottom support.
#[derive(Debug, Clone, Serialize)]
pub struct BottomReach {
    /// Bottom index.
    pub bottom: u32,
    /// Its nodes.
    pub nodes: usize,
    /// Its weakly connected components.
    pub components: usize,
    /// Size of its largest component.
    pub largest: usize,
    /// Of its nodes, those the report's node reaches.
    pub reachable: usize,
}

impl Reach {
    /// The report of `start` (`labels` from [`pingrip_planner::search::components`]).
    pub fn new(graph: &ManipulationGraph, start: u32, labels: &[u32]) -> Reach {
        let nodes = reachable_from(&graph.edges, start);
        let bottom_of = |n: u32| graph.grasps[graph.nodes.nodes[n as usize].grasp as usize].bottom;
        // Poses quantised to 1e-9 grid units / radians so equal poses compare equal.
        let qz = |x: f64| (x * 1e9).round() as i64;
        let poses: BTreeSet<[i64; 3]> = nodes
            .iter()
            .map(|&n| node_pose(&graph.grasps, &graph.nodes.nodes[n as usize]).map(qz))
            .collect();
        let mut sizes: BTreeMap<u32, usize> = BTreeMap::new();
        for &l in labels {
            *sizes.entry(l).or_default() += 1;
        }
        let mut per: BTreeMap<u32, (usize, BTreeSet<u32>, usize)> = BTreeMap::new();
        for n in 0..graph.num_nodes() {
            let e = per.entry(bottom_of(n)).or_default();
            e.0 += 1;
            e.1.insert(labels[n as usize]);
        }
        for &n in &nodes {
            if let Some(e) = per.get_mut(&bottom_of(n)) {
                e.2 += 1;
            }
        }
        let per_bottom = per
            .into_iter()
            .map(|(bottom, (count, comps, reachable))| BottomReach {
                bottom,
                nodes: count,
                components: comps.len(),
                largest: comps.iter().map(|c| sizes[c]).max().unwrap_or(0),
                reachable,
            })
            .collect();
        Reach {
            schema: SCHEMA,
            node: start,
            bottom: bottom_of(start),
            reachable: nodes.len(),
            poses: poses.len(),
            component: sizes[&labels[start as usize]],
            nodes,
            per_bottom,
        }
    }
}
