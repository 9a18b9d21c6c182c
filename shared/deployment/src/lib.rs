//! The cell's two configuration files, read by the supervisor, the CLI, the client
//! library and the services alike:
//!
//! - the deployment file (`deploy/pingrip.toml`, [`DeployConfig`]): which services the
//!   supervisor runs, how it restarts and stops them, the iceoryx2 domain, and which
//!   cell file the services run on. [`DeployConfig::load`] reads, parses and validates
//!   it; a bad file is a [`ConfigError`] naming the file, line and field;
//! - the cell file (`deploy/cell.toml`, [`CellFile`]): the gripper, the planner's load
//!   options and the actuators' settle time. [`locate`] finds it (`--cell`,
//!   `$PINGRIP_CELL`, the built-in copy), [`load`] reads it, [`load_cell`] gives it
//!   validated, [`load_gripper`] its validated gripper; errors
//!   ([`CellError`]) name the file, line and key.
//!
//! Every type is serde with `deny_unknown_fields` and `kebab-case`, every default
//! explicit.
//!
//! ```
//! let deploy = pingrip_deployment::DeployConfig::parse(
//!     "[[service]]\nname = \"grasp-enum\"\nbinary = \"pingrip-grasp-enum\"\ninstances = 2\n",
//! )
//! .unwrap();
//! assert_eq!(deploy.resolved_services()[0].instances, 2);
//! assert_eq!(deploy.iceoryx2.prefix, "pingrip_");
//!
//! let cell = pingrip_deployment::parse(pingrip_deployment::EMBEDDED_CELL).unwrap();
//! assert_eq!(cell.gripper, pingrip_planner::Gripper::default());
//! ```
#![warn(missing_docs)]

mod cell_file;
mod cell_source;
mod deploy_config;
mod error;
mod jobs;
mod policy;
mod sections;
mod service;

pub use cell_file::{
    ActuationSection, CellFile, DEFAULT_COPLANAR_TOLERANCE, DEFAULT_SETTLE_S, PlannerSection, parse,
};
pub use cell_source::{
    CELL_ENV, CellError, CellSource, EMBEDDED_CELL, LoadedCell, load, load_cell, load_gripper,
    locate,
};
pub use deploy_config::{DATA_DIR_ENV, DeployConfig};
pub use error::{ConfigError, ConfigProblem, InvalidValue};
pub use jobs::{
    JobsSection, MAX_ATTEMPTS_ENV, MAX_FACES_ENV, MAX_GRASPS_ENV, MAX_MEMORY_ENV, MAX_SECONDS_ENV,
};
pub use policy::{Backoff, Policy, RestartPolicy};
pub use sections::{IceoryxSection, SupervisorSection};
pub use service::{ResolvedService, ServiceSpec};
