//! pingrip supervisor: starts, watches, restarts and stops the cell's services.
//!
//! * [`CellConfig::load`] reads `deploy/pingrip.toml` (format documented on the types).
//! * [`run`] supervises until a stop request (SIGTERM/SIGINT through
//!   [`Shutdown::with_signals`](pingrip_runtime::Shutdown::with_signals), or an
//!   in-process [`Shutdown::request`](pingrip_runtime::Shutdown::request)).
//! * [`query_status`] / [`query_cell_status`] ask a running supervisor for its [`ChildStatus`](pingrip_wire::ChildStatus) table.
//! * [`cli_main`] is the whole `pingrip-supervisor` binary.
//!
//! Per child: spawned in its own process group with `PINGRIP_*` environment
//! ([`pingrip_runtime::ServiceConfig::to_env`]); exits are seen by `try_wait` on every
//! tick; heartbeats arrive on `pingrip/heartbeat/<name>/<i>` (created here with a
//! deadline and attached with `attach_deadline`); a child silent past its deadline is
//! SIGKILLed and restarted; dead nodes are cleaned after every exit; restarts follow the
//! policy and backoff; more than `max-restarts` within `restart-window-ms` gives up on
//! that child while the rest keeps running.
//!
//! Log levels: `error` = a child gave up / spawn failed, `warn` = hung child, ladder
//! escalation to SIGKILL, `info` = spawn/exit/restart/stop, `debug` = cleanups, queries.
#![warn(missing_docs)]

mod child;
mod cli;
mod config;
mod policy;
mod status;
mod supervisor;

pub use child::signal_group;
pub use cli::{cli_main, write_status_table};
pub use config::{
    CellConfig, ConfigError, IceoryxSection, Policy, ResolvedService, ServiceSpec,
    SupervisorSection,
};
pub use policy::{Backoff, Decision, RestartPolicy, RestartTracker};
pub use status::{StatusError, StatusServer, is_remote_error, query_cell_status, query_status};
pub use supervisor::{SupervisorError, run};
