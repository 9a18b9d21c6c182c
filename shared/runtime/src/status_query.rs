//! The client side of the supervisor's status service (`pingrip/supervisor/status`):
//! [`query_status`], what the CLI, the client library and the tests call. The server
//! side is the supervisor's.
use std::time::Duration;

use iceoryx2::config::Config;
use iceoryx2::prelude::*;
use pingrip_wire::services as names;
use pingrip_wire::{
    ChildStatus, ErrorCode, MessageKind, ReplyHeader, StatusQuery, WireError, WireHeader,
};

use crate::{RuntimeError, create_node, iox_err, service_name, spin_then_wait};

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

/// Asks the supervisor of the iceoryx2 domain `cfg` for the status of every child.
///
/// `cfg` is the cell's iceoryx2 config (e.g. `DeployConfig::iceoryx_settings().to_config()`
/// of `pingrip_deployment`).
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

/// Convenience for callers holding an error code (keeps `ErrorCode` in the public API).
pub fn is_remote_error(e: &StatusError, code: ErrorCode) -> bool {
    matches!(e, StatusError::Wire(WireError::Remote { code: c, .. }) if *c == code)
}
