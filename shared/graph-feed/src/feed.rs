//! The three graph subscribers of a service and what arrived on them.
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::ZeroCopySend;
use iceoryx2::sample::Sample;
use pingrip_runtime::{HandlerResult, Ipc, Setup, catalog, iox_err};
use pingrip_wire::services as names;
use pingrip_wire::{GraphGrasp, GraphGraspsHeader, GraphNode, WireError, WireHeader};
use tracing::{error, warn};

use crate::arrivals::{Arrivals, Published};

/// A service's subscriptions to `pingrip/graph`, `pingrip/graph-nodes` and
/// `pingrip/graph-grasps`, with the jobs whose samples are on their way.
#[derive(Debug)]
pub struct GraphFeed {
    graph: Subscriber<Ipc, [u32], WireHeader>,
    nodes: Subscriber<Ipc, [GraphNode], WireHeader>,
    grasps: Subscriber<Ipc, [GraphGrasp], GraphGraspsHeader>,
    arrivals: Arrivals,
}

impl GraphFeed {
    /// Subscribes to the three services, and wakes the service's loop on their events.
    pub fn new(setup: &mut Setup<'_>) -> HandlerResult<Self> {
        let node = setup.node();
        let graph = catalog::graph(node)?
            .subscriber_builder()
            .create()
            .map_err(iox_err("create graph subscriber"))?;
        let nodes = catalog::graph_nodes(node)?
            .subscriber_builder()
            .create()
            .map_err(iox_err("create graph-nodes subscriber"))?;
        let grasps = catalog::graph_grasps(node)?
            .subscriber_builder()
            .create()
            .map_err(iox_err("create graph-grasps subscriber"))?;
        for name in [names::GRAPH, names::GRAPH_NODES, names::GRAPH_GRASPS] {
            setup.wake_on(name)?;
        }
        Ok(Self {
            graph,
            nodes,
            grasps,
            arrivals: Arrivals::new(),
        })
    }

    /// Takes in every graph sample waiting; whether there was one.
    pub fn receive(&mut self) -> bool {
        let a = &mut self.arrivals;
        let csr = drain(&self.graph, "graph slice", |s| a.csr(&s));
        let nodes = drain(&self.nodes, "node slice", |s| a.nodes(s));
        let grasps = drain(&self.grasps, "grasp slice", |s| a.grasps(s));
        csr || nodes || grasps
    }

    /// A job whose four samples are in, taken out ([`Arrivals::take_complete`]).
    pub fn take_complete(&mut self) -> Option<(u64, Published)> {
        self.arrivals.take_complete()
    }

    /// Whether some of job `job`'s samples are in (the rest is on its way).
    pub fn is_arriving(&self, job: u64) -> bool {
        self.arrivals.is_arriving(job)
    }
}

/// Hands every sample waiting on `sub` to `take`; whether there was one.
fn drain<T, H>(
    sub: &Subscriber<Ipc, [T], H>,
    what: &str,
    mut take: impl FnMut(Sample<Ipc, [T], H>) -> Result<(), WireError>,
) -> bool
where
    T: ZeroCopySend + std::fmt::Debug + 'static,
    H: ZeroCopySend + std::fmt::Debug + 'static,
{
    let mut any = false;
    loop {
        match sub.receive() {
            Ok(Some(s)) => {
                any = true;
                if let Err(e) = take(s) {
                    warn!(error = %e, "{what} dropped");
                }
            }
            Ok(None) => return any,
            Err(e) => {
                error!(error = ?e, "receiving a {what} failed");
                return any;
            }
        }
    }
}
