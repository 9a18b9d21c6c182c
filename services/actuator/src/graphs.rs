//! The graphs plans are checked against: taken in as graph-build publishes them
//! ([`GraphFeed`]), the newest [`HELD_GRAPHS`] kept, and a graph read back from its
//! artifact after a restart kept the same way.
use std::collections::VecDeque;
use std::rc::Rc;

use pingrip_graph_feed::GraphFeed;
use pingrip_planner::Gripper;
use pingrip_runtime::{HandlerResult, Setup};
use tracing::{debug, warn};

use crate::device::HeldGraph;

/// Graphs kept for the plans that may come for them (the oldest is dropped).
pub const HELD_GRAPHS: usize = 4;

/// The actuator's graphs, by job.
#[derive(Debug)]
pub struct Graphs {
    /// The graphs' samples as they arrive.
    feed: GraphFeed,
    /// The newest graphs, oldest first.
    held: VecDeque<(u64, Rc<HeldGraph>, Gripper)>,
}

impl Graphs {
    /// Subscribes to the graph services (waking the loop on them); nothing held yet.
    pub fn new(setup: &mut Setup<'_>) -> HandlerResult<Self> {
        Ok(Self {
            feed: GraphFeed::new(setup)?,
            held: VecDeque::new(),
        })
    }

    /// Takes in the graph samples waiting and holds each graph that is complete;
    /// whether there was a sample.
    pub fn receive(&mut self) -> bool {
        let any = self.feed.receive();
        while let Some((job, p)) = self.feed.take_complete() {
            match HeldGraph::published(job, p) {
                Ok((graph, gripper)) => {
                    debug!(job, nodes = graph.edges.num_nodes(), "graph received");
                    self.hold(job, Rc::new(graph), gripper);
                }
                Err(e) => warn!(job, error = %e, "published graph dropped"),
            }
        }
        any
    }

    /// Keeps job `job`'s graph for its next plans, dropping the oldest one when
    /// [`HELD_GRAPHS`] are held.
    pub fn hold(&mut self, job: u64, graph: Rc<HeldGraph>, gripper: Gripper) {
        self.held.retain(|(j, ..)| *j != job);
        if self.held.len() >= HELD_GRAPHS {
            self.held.pop_front();
        }
        self.held.push_back((job, graph, gripper));
    }

    /// Job `job`'s graph and gripper, when held.
    pub fn get(&self, job: u64) -> Option<(Rc<HeldGraph>, Gripper)> {
        self.held
            .iter()
            .find(|(j, ..)| *j == job)
            .map(|(_, g, gr)| (Rc::clone(g), gr.clone()))
    }
}
