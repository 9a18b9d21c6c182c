//! The status service (`pingrip/supervisor/status`): the supervisor's server side and
//! the [`query_status`] client the CLI uses.
use std::time::Duration;

use iceoryx2::config::Config;
use iceoryx2::port::listener::Listener;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::server::Server;
use iceoryx2::prelude::*;
use pingrip_runtime::{
    Ipc, RuntimeError, catalog, create_node, iox_err, service_name, spin_then_wait,
};
use pingrip_wire::services as names;
use pingrip_wire::{
    ChildStatus, ErrorCode, ErrorResponse, MessageKind, ReplyHeader, StatusQuery, WireError,
    WireHeader,
};
use tracing::{debug, warn};

/// Errors of [`query_status`].
#[derive(Debug, thiserror::Error)]
pub enum StatusError {
    /// No supervisor serves the status service in this iceoryx2 domain.
    #[error(
        "no supervisor is running in this iceoryx2 domain (cannot open `pingrip/supervisor/status`): {0}"
    )]
    NotRunning(String),
    /// iceoryx2 / runtime failure.
    #[error(transparent)]
    Runtime(#[from] RuntimeError),
    /// The reply was rejected (schema version, kind, remote error).
    #[error("bad status reply: {0}")]
    Wire(#[from] WireError),
    /// No reply within the timeout.
    #[error("the supervisor did not answer within {0:?}")]
    Timeout(Duration),
}

/// The supervisor's status server.
#[derive(Debug)]
pub struct StatusServer {
    server: Server<Ipc, StatusQuery, WireHeader, [ChildStatus], ReplyHeader>,
    /// Wake-up listener: attach it to the WaitSet.
    pub wake: Listener<Ipc>,
    notifier: Notifier<Ipc>,
}

impl StatusServer {
    /// Creates the server; `max_children` sizes the reply slices.
    pub fn create(
        node: &Node<Ipc>,
        service: &catalog::StatusService,
        max_children: usize,
    ) -> Result<Self, RuntimeError> {
        let server = service
            .server_builder()
            .initial_max_slice_len(max_children.max(1))
            .create()
            .map_err(iox_err("create status server"))?;
        let ev = catalog::event(node, names::SUPERVISOR_STATUS)?;
        Ok(Self {
            server,
            wake: ev
                .listener_builder()
                .create()
                .map_err(iox_err("create status listener"))?,
            notifier: ev
                .notifier_builder()
                .default_event_id(EventId::new(names::EVENT_DATA))
                .create()
                .map_err(iox_err("create status notifier"))?,
        })
    }

    /// Answers every pending query from `table`. Errors are logged; serving goes on.
    pub fn serve(&self, table: &[ChildStatus]) {
        let _ = self.wake.try_wait(|_| {});
        let mut answered = 0;
        loop {
            let active = match self.server.receive() {
                Ok(Some(a)) => a,
                Ok(None) => break,
                Err(e) => {
                    warn!(error = ?e, "receiving a status query failed");
                    break;
                }
            };
            let (header, rows): (ReplyHeader, Vec<ChildStatus>) =
                match active.user_header().check(MessageKind::StatusQuery) {
                    Ok(()) => {
                        let filter = active.payload().name;
                        let rows = table
                            .iter()
                            .filter(|s| filter.is_empty() || s.name == filter)
                            .copied()
                            .collect();
                        (ReplyHeader::ok(MessageKind::StatusReply, 0), rows)
                    }
                    Err(e) => {
                        warn!(error = %e, "rejected a status query");
                        (
                            ReplyHeader::err(MessageKind::StatusReply, 0, ErrorResponse::from(&e)),
                            Vec::new(),
                        )
                    }
                };
            let sent = active.loan_slice_uninit(rows.len()).map(|mut r| {
                *r.user_header_mut() = header;
                r.write_from_fn(|i| rows[i]).send()
            });
            match sent {
                Ok(Ok(())) => answered += 1,
                Ok(Err(e)) => warn!(error = ?e, "sending a status reply failed"),
                Err(e) => warn!(error = ?e, "loaning a status reply failed"),
            }
        }
        if answered > 0 {
            debug!(answered, "status queries answered");
            if let Err(e) = self.notifier.notify() {
                warn!(error = ?e, "status wake-up notify failed");
            }
        }
    }
}

/// Asks the supervisor of the iceoryx2 domain `cfg` for the status of every child.
///
/// `cfg` is the cell's iceoryx2 config (e.g. `CellConfig::iceoryx_settings().to_config()`).
pub fn query_status(cfg: &Config, timeout: Duration) -> Result<Vec<ChildStatus>, StatusError> {
    let node = create_node(&format!("pingrip-status-{}", std::process::id()), cfg)?;
    let service = node
        .service_builder(&service_name(names::SUPERVISOR_STATUS)?)
        .request_response::<StatusQuery, [ChildStatus]>()
        .request_user_header::<WireHeader>()
        .response_user_header::<ReplyHeader>()
        .open()
        .map_err(|e| StatusError::NotRunning(format!("{e:?}")))?;
    let ev = node
        .service_builder(&service_name(names::SUPERVISOR_STATUS)?)
        .event()
        .open()
        .map_err(|e| StatusError::NotRunning(format!("{e:?}")))?;
    let wake = ev
        .listener_builder()
        .create()
        .map_err(iox_err("create status listener"))?;
    let notifier = ev
        .notifier_builder()
        .default_event_id(EventId::new(names::EVENT_DATA))
        .create()
        .map_err(iox_err("create status notifier"))?;
    let client = service
        .client_builder()
        .create()
        .map_err(iox_err("create status client"))?;

    let mut req = client.loan_uninit().map_err(iox_err("loan status query"))?;
    *req.user_header_mut() = WireHeader::new(MessageKind::StatusQuery, 0);
    let pending = req
        .write_payload(StatusQuery::default())
        .send()
        .map_err(iox_err("send status query"))?;
    notifier.notify().map_err(iox_err("notify status query"))?;

    let reply = spin_then_wait(
        Duration::from_micros(100),
        timeout,
        Some(&wake),
        || match pending.receive().map_err(iox_err("receive status reply"))? {
            Some(resp) => {
                resp.user_header().check(MessageKind::StatusReply)?;
                Ok::<_, StatusError>(Some(resp.payload().to_vec()))
            }
            None => Ok(None),
        },
    )?;
    reply.ok_or(StatusError::Timeout(timeout))
}

/// [`query_status`] for the cell described by `cell` (what the CLI calls).
pub fn query_cell_status(
    cell: &crate::CellConfig,
    timeout: Duration,
) -> Result<Vec<ChildStatus>, StatusError> {
    let cfg = cell.iceoryx_settings().to_config()?;
    query_status(&cfg, timeout)
}

/// Convenience for callers holding an error code (keeps `ErrorCode` in the public API).
pub fn is_remote_error(e: &StatusError, code: ErrorCode) -> bool {
    matches!(e, StatusError::Wire(WireError::Remote { code: c, .. }) if *c == code)
}
