//! The ports of the pipeline services ([`pingrip_wire::pipeline`], opened through
//! [`catalog`](crate::catalog)) that every pipeline process uses alike: the bounded
//! backpressure of grasps publishers and the job-event sender.
use std::collections::HashSet;
use std::sync::Mutex;
use std::time::Duration;

use crate::{Ipc, RuntimeError, catalog, iox_err};
use iceoryx2::port::{BackpressureAction, BackpressureInfo};
use iceoryx2::prelude::*;
use pingrip_wire::pipeline::{JOB_EVENTS, JobEvent};

/// How long a publisher waits for a full subscriber queue before it discards the batch
/// for that subscriber (well below any heartbeat deadline: the wait blocks the loop).
pub const BACKPRESSURE_WAIT: Duration = Duration::from_millis(250);
/// The wait for a subscriber that already made us discard (slow or dead: a dead
/// subscriber's port stays until the supervisor cleans its node).
pub const BACKPRESSURE_WAIT_STALLED: Duration = Duration::from_millis(5);

/// A backpressure handler for [`catalog::grasps`] publishers: retry for
/// [`BACKPRESSURE_WAIT`], then discard for that subscriber and from then on wait only
/// [`BACKPRESSURE_WAIT_STALLED`] for it.
pub fn bounded_backpressure() -> impl Fn(&BackpressureInfo) -> BackpressureAction + Send + 'static {
    let stalled = Mutex::new(HashSet::<u128>::new());
    move |info: &BackpressureInfo| {
        let mut stalled = stalled.lock().unwrap_or_else(|p| p.into_inner());
        let limit = if stalled.contains(&info.receiver_port_id) {
            BACKPRESSURE_WAIT_STALLED
        } else {
            BACKPRESSURE_WAIT
        };
        if info.elapsed_time < limit {
            std::thread::yield_now();
            BackpressureAction::Retry
        } else {
            if stalled.insert(info.receiver_port_id) {
                tracing::warn!(
                    receiver = info.receiver_port_id,
                    "a grasps subscriber does not drain; discarding for it"
                );
            }
            BackpressureAction::DiscardData
        }
    }
}

/// Publishes [`JobEvent`]s and wakes their listeners. Failures are logged, never fatal:
/// progress is advisory, the data travels elsewhere.
#[derive(Debug)]
pub struct JobEventSender {
    publisher: iceoryx2::port::publisher::Publisher<Ipc, JobEvent, ()>,
    notifier: iceoryx2::port::notifier::Notifier<Ipc>,
}

impl JobEventSender {
    /// Opens the service and creates the ports.
    pub fn create(node: &Node<Ipc>) -> Result<Self, RuntimeError> {
        let publisher = catalog::job_events(node)?
            .publisher_builder()
            .create()
            .map_err(iox_err("create job-events publisher"))?;
        let notifier = catalog::event(node, JOB_EVENTS)?
            .notifier_builder()
            .default_event_id(EventId::new(pingrip_wire::services::EVENT_DATA))
            .create()
            .map_err(iox_err("create job-events notifier"))?;
        Ok(Self {
            publisher,
            notifier,
        })
    }

    /// Sends `event`.
    pub fn send(&self, event: JobEvent) {
        if let Err(e) = self.publisher.send_copy(event) {
            tracing::warn!(error = ?e, job = event.wire.job_id, "sending a job event failed");
            return;
        }
        if let Err(e) = self.notifier.notify() {
            tracing::debug!(error = ?e, "job-events notify failed");
        }
    }
}
