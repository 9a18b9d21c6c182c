//! Errors: the local decode error and the error record that travels in replies.
use iceoryx2::prelude::ZeroCopySend;

use crate::kind::MessageKind;
use crate::text::{Message, message};

/// Why a received message was rejected.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum WireError {
    /// The sender speaks another wire schema (different build of pingrip).
    #[error("wire schema version {got} is not supported (this build speaks version {expected})")]
    SchemaMismatch {
        /// Version in the received header.
        got: u32,
        /// [`SCHEMA_VERSION`](crate::SCHEMA_VERSION) of this build.
        expected: u32,
    },
    /// The header kind is not the one this service carries.
    #[error("unexpected message kind {got} (expected {expected:?})")]
    UnexpectedKind {
        /// Raw kind received.
        got: u32,
        /// Kind expected on this service.
        expected: MessageKind,
    },
    /// `shard >= shard_count` or `shard_count == 0`.
    #[error("bad shard {shard} of {shard_count}")]
    BadShard {
        /// Received shard index.
        shard: u32,
        /// Received shard count.
        shard_count: u32,
    },
    /// The peer answered with an error record.
    #[error("remote error {code:?}: {message}")]
    Remote {
        /// Error code sent by the peer.
        code: ErrorCode,
        /// Message sent by the peer.
        message: String,
    },
    /// A field holds a value outside its documented range.
    #[error("field `{field}` has invalid value {value}")]
    InvalidField {
        /// Field name.
        field: &'static str,
        /// Offending raw value.
        value: u64,
    },
}

/// Error codes carried in [`ErrorResponse`] (raw `u32` on the wire).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[repr(u32)]
pub enum ErrorCode {
    /// No error.
    #[default]
    None = 0,
    /// The request used another schema version.
    SchemaMismatch = 1,
    /// The request is malformed (bad field, bad kind, bad shard).
    BadRequest = 2,
    /// The job/graph/node named in the request is unknown.
    NotFound = 3,
    /// The service is overloaded; retry later.
    Busy = 4,
    /// No plan exists between the requested nodes.
    Infeasible = 5,
    /// Internal failure; see the message and the service log.
    Internal = 6,
    /// An error code this build does not know.
    Unknown = 0xFFFF_FFFF,
}

impl ErrorCode {
    /// Decodes a raw code; unknown values map to [`ErrorCode::Unknown`].
    pub fn from_raw(raw: u32) -> Self {
        match raw {
            0 => Self::None,
            1 => Self::SchemaMismatch,
            2 => Self::BadRequest,
            3 => Self::NotFound,
            4 => Self::Busy,
            5 => Self::Infeasible,
            6 => Self::Internal,
            _ => Self::Unknown,
        }
    }
}

/// An error record: code plus a short ASCII message.
#[derive(Debug, Clone, Copy, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::ErrorResponse")]
pub struct ErrorResponse {
    /// A raw [`ErrorCode`].
    pub code: u32,
    /// Zero.
    pub reserved: u32,
    /// Human-readable detail (truncated to the capacity).
    pub message: Message,
}

impl ErrorResponse {
    /// An error with `code` and `msg`.
    pub fn new(code: ErrorCode, msg: &str) -> Self {
        Self {
            code: code as u32,
            reserved: 0,
            message: message(msg),
        }
    }

    /// The decoded code.
    pub fn error_code(&self) -> ErrorCode {
        ErrorCode::from_raw(self.code)
    }

    /// `Ok(())` for [`ErrorCode::None`], otherwise [`WireError::Remote`].
    pub fn to_result(&self) -> Result<(), WireError> {
        match self.error_code() {
            ErrorCode::None => Ok(()),
            code => Err(WireError::Remote {
                code,
                message: self.message.to_string(),
            }),
        }
    }
}

impl From<&WireError> for ErrorResponse {
    fn from(e: &WireError) -> Self {
        let code = match e {
            WireError::SchemaMismatch { .. } => ErrorCode::SchemaMismatch,
            WireError::Remote { code, .. } => *code,
            _ => ErrorCode::BadRequest,
        };
        Self::new(code, &e.to_string())
    }
}
