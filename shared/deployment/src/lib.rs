//! The deployment file (`deploy/pingrip.toml`): which services the supervisor runs, how
//! it restarts and stops them, and the iceoryx2 domain of the cell. Read by the
//! supervisor, the CLI and the client library alike.
//!
//! [`CellConfig::load`] reads, parses and validates the file; a bad file is a
//! [`ConfigError`] naming the file, line and field. Every type is serde with
//! `deny_unknown_fields` and `kebab-case`, every default explicit.
//!
//! ```
//! let cell = pingrip_deployment::CellConfig::parse(
//!     "[[service]]\nname = \"grasp-enum\"\nbinary = \"pingrip-grasp-enum\"\ninstances = 2\n",
//! )
//! .unwrap();
//! assert_eq!(cell.resolved_services()[0].instances, 2);
//! assert_eq!(cell.iceoryx2.prefix, "pingrip_");
//! ```
#![warn(missing_docs)]

mod cell;
mod error;
mod policy;
mod sections;
mod service;

pub use cell::CellConfig;
pub use error::ConfigError;
pub use policy::{Backoff, Policy, RestartPolicy};
pub use sections::{IceoryxSection, SupervisorSection};
pub use service::{ResolvedService, ServiceSpec};
