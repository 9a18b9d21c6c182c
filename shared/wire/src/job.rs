//! Job requests: the part file bytes travel as a `[u8]` slice on `pingrip/jobs`,
//! with [`JobHeader`] as the user header.
use iceoryx2::prelude::ZeroCopySend;

use crate::error::WireError;
use crate::gripper::GripperParams;
use crate::header::WireHeader;
use crate::kind::MessageKind;
use crate::text::ChildName;

/// File format of the part bytes (raw `u32` in [`JobHeader::part_format`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum PartFormat {
    /// Wavefront OBJ text, coordinates in mm.
    Obj = 1,
    /// STL, ASCII or binary, coordinates in mm.
    Stl = 2,
}

/// User header of a job on `pingrip/jobs`.
#[derive(Debug, Clone, Copy, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::JobHeader")]
pub struct JobHeader {
    /// Kind `Job`; `job_id` names the job; `shard_count` = grasp-enum instances.
    pub wire: WireHeader,
    /// Raw [`PartFormat`].
    pub part_format: u32,
    /// Zero.
    pub reserved: u32,
    /// Gripper geometry for this job.
    pub gripper: GripperParams,
    /// Part name for logs (e.g. the file stem).
    pub part_name: ChildName,
}

impl JobHeader {
    /// Checks the wire header and decodes the part format.
    pub fn check(&self) -> Result<PartFormat, WireError> {
        self.wire.check(MessageKind::Job)?;
        match self.part_format {
            1 => Ok(PartFormat::Obj),
            2 => Ok(PartFormat::Stl),
            v => Err(WireError::InvalidField {
                field: "part_format",
                value: u64::from(v),
            }),
        }
    }
}
