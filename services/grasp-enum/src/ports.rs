//! The pipeline services outside the runtime's catalogue
//! ([`pingrip_wire::pipeline`]): one function each, with the QoS every user passes, so
//! whoever opens first creates them identically.
use std::collections::HashSet;
use std::sync::Mutex;
use std::time::Duration;

use iceoryx2::port::{BackpressureAction, BackpressureInfo};
use iceoryx2::prelude::*;
use iceoryx2::service::port_factory::publish_subscribe as ps;
use pingrip_runtime::{Ipc, RuntimeError, iox_err, service_name};
use pingrip_wire::WireHeader;
use pingrip_wire::pipeline::{GRASP_DETAILS, GraspDetail, JOB_EVENTS, JobEvent};

/// `pingrip/grasp-details`.
pub type GraspDetailsService = ps::PortFactory<Ipc, [GraspDetail], WireHeader>;
/// `pingrip/job-events`.
pub type JobEventsService = ps::PortFactory<Ipc, JobEvent, ()>;

/// Queue depth of a grasp-details subscriber, in batches. The service has no safe
/// overflow: a publisher waits for a full queue (see [`bounded_backpressure`]). A batch
/// that is still discarded is not lost to graph-build, which then reads the shard file.
pub const GRASP_DETAILS_BUFFER: usize = 32;

/// How long a publisher waits for a full subscriber queue before it discards the batch
/// for that subscriber (well below any heartbeat deadline: the wait blocks the loop).
pub const BACKPRESSURE_WAIT: Duration = Duration::from_millis(250);
/// The wait for a subscriber that already made us discard (slow or dead: a dead
/// subscriber's port stays until the supervisor cleans its node).
pub const BACKPRESSURE_WAIT_STALLED: Duration = Duration::from_millis(5);

/// A backpressure handler for [`grasp_details`] publishers: retry for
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
                    "a grasp-details subscriber does not drain; discarding for it"
                );
            }
            BackpressureAction::DiscardData
        }
    }
}
/// Queue depth of a job-events subscriber.
pub const JOB_EVENTS_BUFFER: usize = 64;

/// Opens/creates `pingrip/grasp-details`.
pub fn grasp_details(node: &Node<Ipc>) -> Result<GraspDetailsService, RuntimeError> {
    node.service_builder(&service_name(GRASP_DETAILS)?)
        .publish_subscribe::<[GraspDetail]>()
        .user_header::<WireHeader>()
        .max_publishers(8)
        .max_subscribers(4)
        .subscriber_max_buffer_size(GRASP_DETAILS_BUFFER)
        .subscriber_max_borrowed_samples(2)
        .enable_safe_overflow(false)
        .max_nodes(32)
        .open_or_create()
        .map_err(iox_err(format!("open or create service `{GRASP_DETAILS}`")))
}

/// Opens/creates `pingrip/job-events`.
pub fn job_events(node: &Node<Ipc>) -> Result<JobEventsService, RuntimeError> {
    node.service_builder(&service_name(JOB_EVENTS)?)
        .publish_subscribe::<JobEvent>()
        .max_publishers(16)
        .max_subscribers(8)
        .subscriber_max_buffer_size(JOB_EVENTS_BUFFER)
        .subscriber_max_borrowed_samples(2)
        .enable_safe_overflow(true)
        .max_nodes(32)
        .open_or_create()
        .map_err(iox_err(format!("open or create service `{JOB_EVENTS}`")))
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
        let publisher = job_events(node)?
            .publisher_builder()
            .create()
            .map_err(iox_err("create job-events publisher"))?;
        let notifier = pingrip_runtime::catalog::event(node, JOB_EVENTS)?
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
