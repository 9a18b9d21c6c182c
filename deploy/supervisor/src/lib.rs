//! pingrip supervisor: starts, watches, restarts and stops the cell's services.
//!
//! * [`DeployConfig::load`](pingrip_deployment::DeployConfig::load) reads
//!   `deploy/pingrip.toml` (format documented on the types of `pingrip_deployment`).
//! * [`run`] supervises until a stop request (SIGTERM/SIGINT through
//!   [`Shutdown::with_signals`](pingrip_runtime::Shutdown::with_signals), or an
//!   in-process [`Shutdown::request`](pingrip_runtime::Shutdown::request)).
//! * [`StatusServer`] answers `pingrip/supervisor/status`;
//!   [`pingrip_runtime::query_status`] asks a running supervisor for its
//!   [`ChildStatus`](pingrip_wire::ChildStatus) table.
//! * [`cli_main`] is the whole `pingrip-supervisor` binary.
//!
//! Per child: spawned in its own process group with `PINGRIP_*` environment
//! ([`pingrip_runtime::ServiceConfig::to_env`], and `$PINGRIP_CELL`, the deployment's
//! cell file, checked at load); exits are seen by `try_wait` on every
//! tick; heartbeats arrive on `pingrip/heartbeat/<name>/<i>` (created here with a
//! deadline and attached with `attach_deadline`); a child silent past its deadline is
//! SIGKILLed and restarted; dead nodes are cleaned after every exit; restarts follow the
//! policy and backoff; more than `max-restarts` within `restart-window-ms` gives up on
//! that child while the rest keeps running.
//!
//! Log levels: `error` = a child gave up / spawn failed, `warn` = hung child, ladder
//! escalation to SIGKILL, `info` = spawn/exit/restart/stop, `debug` = cleanups, queries.
#![warn(missing_docs)]

mod cgroup;
mod child;
mod cli;
mod jobs;
mod restart;
mod status;
mod supervisor;

pub use cli::cli_main;
pub use restart::{Decision, RestartTracker};
pub use status::StatusServer;
pub use supervisor::{SupervisorError, run};
