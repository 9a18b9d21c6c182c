//! The status service (`pingrip/supervisor/status`): the supervisor's server side.
//! The query side is [`pingrip_runtime::query_status`].
use iceoryx2::port::listener::Listener;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::server::Server;
use iceoryx2::prelude::*;
use pingrip_runtime::{Ipc, RuntimeError, catalog, iox_err};
use pingrip_wire::services as names;
use pingrip_wire::{ChildStatus, ErrorResponse, MessageKind, ReplyHeader, StatusQuery, WireHeader};
use tracing::{debug, warn};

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
