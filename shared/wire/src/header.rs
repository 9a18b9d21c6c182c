//! The header every pingrip message carries, and the schema version.
use iceoryx2::prelude::ZeroCopySend;

use crate::error::{ErrorResponse, WireError};
use crate::kind::MessageKind;

/// Version of the wire format. Bump it on **any** layout or meaning change of a type in
/// this crate; `tests::schema_is_pinned` fails until you do.
pub const SCHEMA_VERSION: u32 = 8;

/// Bit flags in [`WireHeader::flags`].
pub mod flags {
    /// The last message of a stream (`seq + 1 == total` when the total is known).
    pub const LAST: u32 = 1 << 0;
    /// The sender cancelled the job; receivers drop partial state. On `pingrip/jobs`
    /// (a [`JobHeader`](crate::JobHeader) with no part): stop and abandon the job.
    pub const CANCELLED: u32 = 1 << 1;
}

/// Header in front of every pingrip message (40 bytes, no padding).
///
/// `job_id` ties all messages of one job together (and names the graph built for it);
/// `shard`/`shard_count` say which grasp-enum instance produced a batch; `seq`/`total`
/// order the messages of one stream (`total == 0`: not known yet; the last one has
/// [`flags::LAST`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::WireHeader")]
pub struct WireHeader {
    /// Must equal [`SCHEMA_VERSION`].
    pub schema_version: u32,
    /// A raw [`MessageKind`].
    pub kind: u32,
    /// The job this message belongs to (0: none).
    pub job_id: u64,
    /// Index of the producing shard, `0..shard_count`.
    pub shard: u32,
    /// Number of shards of this job (1 when not sharded).
    pub shard_count: u32,
    /// Position of this message in its stream.
    pub seq: u32,
    /// Number of messages in the stream, 0 when unknown.
    pub total: u32,
    /// Bit set of [`flags`].
    pub flags: u32,
    /// Zero; room for a later field without a layout change.
    pub reserved: u32,
}

impl Default for WireHeader {
    fn default() -> Self {
        Self {
            schema_version: SCHEMA_VERSION,
            kind: 0,
            job_id: 0,
            shard: 0,
            shard_count: 1,
            seq: 0,
            total: 0,
            flags: 0,
            reserved: 0,
        }
    }
}

impl WireHeader {
    /// A header of `kind` for `job_id`, current schema, unsharded, `seq = 0`.
    pub fn new(kind: MessageKind, job_id: u64) -> Self {
        Self {
            kind: kind as u32,
            job_id,
            ..Self::default()
        }
    }

    /// Sets the shard (`shard` of `shard_count`).
    pub fn with_shard(mut self, shard: u32, shard_count: u32) -> Self {
        self.shard = shard;
        self.shard_count = shard_count;
        self
    }

    /// Sets the stream position; marks [`flags::LAST`] when `seq + 1 == total`.
    pub fn with_seq(mut self, seq: u32, total: u32) -> Self {
        self.seq = seq;
        self.total = total;
        if total != 0 && seq.saturating_add(1) == total {
            self.flags |= flags::LAST;
        }
        self
    }

    /// Whether [`flags::LAST`] is set.
    pub fn is_last(&self) -> bool {
        self.flags & flags::LAST != 0
    }

    /// The decoded kind, if known to this build.
    pub fn message_kind(&self) -> Option<MessageKind> {
        MessageKind::from_raw(self.kind)
    }

    /// Checks the schema version and the kind. Call it before reading the payload.
    pub fn check(&self, expected: MessageKind) -> Result<(), WireError> {
        if self.schema_version != SCHEMA_VERSION {
            return Err(WireError::SchemaMismatch {
                got: self.schema_version,
                expected: SCHEMA_VERSION,
            });
        }
        if self.kind != expected as u32 {
            return Err(WireError::UnexpectedKind {
                got: self.kind,
                expected,
            });
        }
        if self.shard_count == 0 || self.shard >= self.shard_count {
            return Err(WireError::BadShard {
                shard: self.shard,
                shard_count: self.shard_count,
            });
        }
        Ok(())
    }
}

/// Response header of request-response services: the stream header plus an error.
/// `error.code == ErrorCode::None` means success; an error reply has an empty payload.
#[derive(Debug, Clone, Copy, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::ReplyHeader")]
pub struct ReplyHeader {
    /// Stream header (kind is the reply kind).
    pub wire: WireHeader,
    /// Error, if any.
    pub error: ErrorResponse,
}

impl ReplyHeader {
    /// A successful reply header.
    pub fn ok(kind: MessageKind, job_id: u64) -> Self {
        Self {
            wire: WireHeader::new(kind, job_id),
            error: ErrorResponse::default(),
        }
    }

    /// An error reply header.
    pub fn err(kind: MessageKind, job_id: u64, error: ErrorResponse) -> Self {
        Self {
            wire: WireHeader::new(kind, job_id),
            error,
        }
    }

    /// Checks the wire header, then turns a carried error into `Err`.
    pub fn check(&self, expected: MessageKind) -> Result<(), WireError> {
        self.wire.check(expected)?;
        self.error.to_result()
    }
}
