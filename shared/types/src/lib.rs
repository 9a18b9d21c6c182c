//! The grasp record of pingrip: one `#[repr(C)]`, `Copy` type that the planner
//! produces, the artifact stores and the services ship on the wire as `[Grasp]`
//! without conversion (as `geo-types` is shared by `geo` and its users).
//!
//! - [`Grasp`] and its [`Pin`]s: a bottom support, three pins of a prototype with their
//!   normalised heights, and the continuous parameters they determine.
//! - [`Feasibility`] and [`Reason`]: the physical verdict on a grasp, with why it
//!   fails as a value (and its words through `Display`).
//! - [`CanonicalKey`]: the identity of a grasp independent of any indexing.
//!
//! Units: lengths in grid units (one pin pitch) unless a field says mm; angles in
//! radians (docs/CONVENTIONS.md).
#![warn(missing_docs)]

mod grasp;
mod reason;

pub use grasp::{CanonicalKey, Feasibility, Grasp, Pin};
pub use reason::Reason;
