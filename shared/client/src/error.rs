//! Client errors.
use std::time::Duration;

use pingrip_runtime::RuntimeError;
use pingrip_wire::{ErrorCode, WireError};

/// What went wrong on the client side of a request.
#[derive(Debug, thiserror::Error)]
pub enum ClientError {
    /// A service refused the request (its code and message).
    #[error("{service} refused: {message} ({code:?})")]
    Refused {
        /// The refusing service.
        service: &'static str,
        /// The error code.
        code: ErrorCode,
        /// The service's message.
        message: String,
    },
    /// The job was cancelled (`pingrip cancel`) before its graph was built.
    #[error("job {job} was cancelled")]
    Cancelled {
        /// The job.
        job: u64,
    },
    /// No (complete) answer within the timeout.
    #[error("{what}: no answer within {timeout:?}")]
    Timeout {
        /// What was awaited.
        what: String,
        /// The timeout.
        timeout: Duration,
    },
    /// A reply could not be decoded (schema, kind, gaps).
    #[error("bad reply from {service}: {message}")]
    BadReply {
        /// The replying service.
        service: &'static str,
        /// What is wrong.
        message: String,
    },
    /// iceoryx2 or runtime failure.
    #[error(transparent)]
    Runtime(#[from] RuntimeError),
    /// The cell could not be started or stopped.
    #[error("cell: {0}")]
    Cell(String),
    /// The status query failed.
    #[error(transparent)]
    Status(#[from] pingrip_runtime::StatusError),
}

impl ClientError {
    pub(crate) fn from_wire(service: &'static str, e: WireError) -> Self {
        match e {
            WireError::Remote { code, message } => Self::Refused {
                service,
                code,
                message,
            },
            other => Self::BadReply {
                service,
                message: other.to_string(),
            },
        }
    }

    /// The refusal code, if a service refused.
    pub fn code(&self) -> Option<ErrorCode> {
        match self {
            Self::Refused { code, .. } => Some(*code),
            _ => None,
        }
    }
}

/// Result of client calls.
pub type ClientResult<T> = Result<T, ClientError>;
