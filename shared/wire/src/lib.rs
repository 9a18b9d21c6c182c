//! Wire messages and service names shared by every pingrip process.
//!
//! Everything here travels through iceoryx2 shared memory, so every type is
//! `#[repr(C)]`, derives [`ZeroCopySend`](iceoryx2::prelude::ZeroCopySend), carries a stable
//! `#[type_name("pingrip::...")]` and owns no heap memory. Variable-length data
//! (part files, grasp batches, graph slices, plans, status tables) travels as
//! loaned slices (`[u8]`, `[Grasp]`, ...) written in place, never serialised.
//!
//! Every message carries a [`WireHeader`] (directly or inside a bigger header); a
//! receiver calls [`WireHeader::check`] first and rejects an unknown
//! [`SCHEMA_VERSION`] with [`WireError::SchemaMismatch`].
//!
//! Rule for enums: header fields are read *before* the schema check, so headers store
//! enums as raw `u32` with typed accessors; payload records may hold `#[repr(C)]` enums.
//!
//! ```
//! use pingrip_wire::{MessageKind, WireHeader};
//! let hdr = WireHeader::new(MessageKind::PlanRequest, 42);
//! assert!(hdr.check(MessageKind::PlanRequest).is_ok());
//! assert!(hdr.check(MessageKind::Job).is_err());
//! ```
#![warn(missing_docs)]

mod error;
mod graph;
mod grasp;
mod gripper;
mod header;
mod job;
mod kind;
pub mod pipeline;
mod plan;
pub mod services;
mod supervisor;
mod text;

pub use error::{ErrorCode, ErrorResponse, WireError};
pub use graph::{GraphGrasp, GraphGraspsHeader, GraphNode};
pub use grasp::Pose2;
pub use gripper::{GripperParams, GripperState};
pub use header::{ReplyHeader, SCHEMA_VERSION, WireHeader, flags};
pub use job::{JobHeader, PartFormat};
pub use kind::MessageKind;
pub use plan::{MAX_STEP_PINS, PinRef, PinSetting, PlanRequest, PlanStep};
pub use supervisor::{ChildState, ChildStatus, ExitKind, StatusQuery};
pub use text::{ChildName, Message, child_name, message};
