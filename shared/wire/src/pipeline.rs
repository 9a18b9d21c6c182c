//! Messages of the job pipeline: the grasps (the planner's own [`Grasp`] record, so
//! graph-build builds the in-process graph bit for bit from what it receives) and the
//! per-job progress and error events. The
//! services are in the catalogue (`pingrip_runtime::catalog`) like the others.
//!
//! | name | pattern | payload / header |
//! |---|---|---|
//! | [`GRASPS`] | pub-sub | `[Grasp]` / [`WireHeader`] (kind `GraspBatch`) |
//! | [`JOB_EVENTS`] | pub-sub | [`JobEvent`] / none |
//!
//! Both have a paired event service of the same name (notify
//! [`EVENT_DATA`](crate::services::EVENT_DATA) after each send).
use iceoryx2::prelude::ZeroCopySend;

use crate::error::{ErrorResponse, WireError};
use crate::header::{SCHEMA_VERSION, WireHeader};
pub use pingrip_types::{Feasibility, Grasp, Pin, Reason};

/// Batches of grasps from the grasp-enum shards.
pub const GRASPS: &str = "pingrip/grasps";
/// Progress and errors of jobs (accepted, shard done, building, ready, failed).
pub const JOB_EVENTS: &str = "pingrip/job-events";

/// The order of [`JobEvent::infeasible`]: the [`Reason`] codes of an infeasible grasp.
pub const INFEASIBLE_REASONS: [&str; 3] =
    ["jaw-out-of-range", "part-reaches-pins", "pin-hits-part"];

/// The slot of `reason` in [`JobEvent::infeasible`] (`None` for a feasible grasp).
pub fn infeasible_slot(reason: &Reason) -> Option<usize> {
    match reason {
        Reason::Feasible => None,
        Reason::JawOutOfRange { .. } => Some(0),
        Reason::PartReachesPins { .. } => Some(1),
        Reason::PinHitsPart { .. } => Some(2),
    }
}

/// Raw [`WireHeader::kind`] of a [`JobEvent`] (outside the catalogue's
/// [`MessageKind`](crate::MessageKind) range).
pub const JOB_EVENT_KIND: u32 = 100;

/// Phase of a job (raw `u32` in [`JobEvent::phase`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum JobPhase {
    /// A grasp-enum shard accepted the job.
    Accepted = 1,
    /// A shard published its last batch (`count` grasps).
    ShardDone = 2,
    /// graph-build holds `count` of `total` shards.
    Collecting = 3,
    /// graph-build is building the graph.
    Building = 4,
    /// The graph is published (`count` nodes, `total` edges).
    Ready = 5,
    /// The job was rejected or failed; see [`JobEvent::error`].
    Failed = 6,
    /// A grasp-enum shard began an attempt at the job (`count`: the attempt's number,
    /// from 1); the supervisor shows the job as the shard's current one.
    Started = 7,
    /// The shard stopped the job on an operator's request (its share is dropped; the
    /// job is never resumed).
    Cancelled = 8,
    /// A shard's enumeration is under way: `count` parts per million of the whole
    /// job's estimated work done by this shard so far, out of `total` =
    /// [`PROGRESS_WHOLE`]; the shards' newest counts add up to the job's progress. Sent
    /// at most every half second while a share runs (receivers skip phases they do not
    /// know, so it needs no schema change).
    Progress = 9,
}

/// The `total` of a [`JobPhase::Progress`] event: its `count` is in parts per million
/// of the job.
pub const PROGRESS_WHOLE: u32 = 1_000_000;

impl JobPhase {
    /// Decodes a raw phase.
    pub fn from_raw(raw: u32) -> Option<Self> {
        Some(match raw {
            1 => Self::Accepted,
            2 => Self::ShardDone,
            3 => Self::Collecting,
            4 => Self::Building,
            5 => Self::Ready,
            6 => Self::Failed,
            7 => Self::Started,
            8 => Self::Cancelled,
            9 => Self::Progress,
            _ => return None,
        })
    }
}

/// Progress or error of one job, on [`JOB_EVENTS`].
#[derive(Debug, Clone, Copy, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::JobEvent")]
pub struct JobEvent {
    /// Header: kind [`JOB_EVENT_KIND`], the job, the reporting shard.
    pub wire: WireHeader,
    /// Raw [`JobPhase`].
    pub phase: u32,
    /// Phase-dependent count (feasible grasps published, shards, nodes).
    pub count: u32,
    /// Phase-dependent total (shards, edges).
    pub total: u32,
    /// `ShardDone`: every grasp the shard found, feasible or not (only the feasible
    /// ones travel as batches).
    pub found: u32,
    /// `ShardDone`: the infeasible grasps by reason, in the order of
    /// [`INFEASIBLE_REASONS`].
    pub infeasible: [u32; 3],
    /// Zero.
    pub reserved: u32,
    /// Microseconds the reporting service spent on this job so far.
    pub elapsed_us: u64,
    /// The error of a `Failed` event.
    pub error: ErrorResponse,
}

impl JobEvent {
    /// An event of `phase` for `job_id`.
    pub fn new(phase: JobPhase, job_id: u64) -> Self {
        let mut wire = WireHeader {
            job_id,
            ..WireHeader::default()
        };
        wire.kind = JOB_EVENT_KIND;
        Self {
            wire,
            phase: phase as u32,
            ..Self::default()
        }
    }

    /// Checks the schema version and kind; returns the phase.
    pub fn check(&self) -> Result<JobPhase, WireError> {
        if self.wire.schema_version != SCHEMA_VERSION {
            return Err(WireError::SchemaMismatch {
                got: self.wire.schema_version,
                expected: SCHEMA_VERSION,
            });
        }
        if self.wire.kind != JOB_EVENT_KIND {
            return Err(WireError::InvalidField {
                field: "kind",
                value: u64::from(self.wire.kind),
            });
        }
        JobPhase::from_raw(self.phase).ok_or(WireError::InvalidField {
            field: "phase",
            value: u64::from(self.phase),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts_are_pinned() {
        assert_eq!(core::mem::size_of::<JobEvent>(), 224);
    }

    #[test]
    fn every_infeasible_reason_has_its_slot() {
        let reasons = [
            Reason::JawOutOfRange {
                jaw_mm: 1.0,
                min_mm: 2.0,
                max_mm: 3.0,
            },
            Reason::PartReachesPins {
                top_mm: 1.0,
                tips_mm: 0.5,
            },
            Reason::PinHitsPart { pin: 1 },
        ];
        for (i, r) in reasons.iter().enumerate() {
            assert_eq!(infeasible_slot(r), Some(i));
            assert_eq!(INFEASIBLE_REASONS[i], r.code());
        }
        assert_eq!(infeasible_slot(&Reason::Feasible), None);
    }

    #[test]
    fn job_event_round_trips_its_phase() {
        let e = JobEvent::new(JobPhase::Ready, 7);
        assert_eq!(e.check(), Ok(JobPhase::Ready));
        let mut bad = e;
        bad.wire.schema_version = 99;
        assert!(matches!(
            bad.check(),
            Err(WireError::SchemaMismatch { got: 99, .. })
        ));
    }
}
