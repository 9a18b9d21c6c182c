//! The service skeleton every pingrip process uses.
//!
//! A service implements [`Handler`] (open its ports in [`Handler::setup`], do all
//! available work in [`Handler::poll`]) and its `main.rs` is one line:
//!
//! ```no_run
//! # use pingrip_runtime::{Context, Handler, HandlerResult, Setup, Work};
//! # #[derive(Debug)] struct MyService;
//! # impl Handler for MyService {
//! #     type Config = MyConfig;
//! #     fn setup(_: MyConfig, _: &mut Setup<'_>) -> HandlerResult<Self> { Ok(MyService) }
//! #     fn poll(&mut self, _: &Context<'_>) -> HandlerResult<Work> { Ok(Work::Idle) }
//! # }
//! /// The service's own options: one struct, its defaults on the attributes.
//! #[derive(Debug, clap::Args)]
//! struct MyConfig {
//!     /// Things per batch.
//!     #[arg(long, default_value_t = 64)]
//!     batch: usize,
//! }
//!
//! fn main() -> std::process::ExitCode {
//!     pingrip_runtime::service_main::<MyService>("my-service", "does my thing")
//! }
//! ```
//!
//! [`service_main`] parses [`ServiceArgs`] (CLI flags or the `PINGRIP_*` environment the
//! supervisor sets) and the handler's [`Handler::Config`] from one command line, sets
//! up tracing ([`init_tracing`]), installs the SIGTERM/SIGINT
//! handlers ([`Shutdown::with_signals`]) and calls [`run`], which tests call in-process.
//!
//! The loop ([`run`]): create the node with an explicit iceoryx2 `Config` (no global
//! lookup), open the heartbeat notifier and the stop listener, then alternate a bounded
//! spin phase (`spin_budget`, polling the handler) with a blocking WaitSet wait on the
//! handler's wake-up listeners, the stop event and the heartbeat interval. It ends on
//! SIGTERM/SIGINT, on the supervisor's stop event, or on [`Shutdown::request`].
//!
//! Log levels: `error` = a request or message failed (the service keeps serving),
//! `warn` = degraded but working (missed heartbeat deadline, rejected message),
//! `info` = lifecycle (start, stop; a few lines per run), `debug` = per message,
//! `trace` = per poll. `RUST_LOG` selects; iceoryx2's own logs go to the same subscriber.
//!
//! What the pipeline services share besides the loop lives here too: their common
//! options ([`CommonArgs`]), the defaults of a service's own configuration
//! ([`defaults`]), the background [`Worker`], the
//! fault-injection test [`Hook`], and the ports every pipeline process uses alike
//! ([`JobEventSender`], [`bounded_backpressure`]). So does what a client of the
//! supervisor needs: [`query_status`], [`write_status_table`] and [`signal_group`].
#![warn(missing_docs)]

pub mod catalog;
mod common_args;
mod config;
mod error;
mod hook;
mod iox;
mod logging;
mod memory;
mod ports;
mod priority;
mod process_group;
mod received;
mod service;
mod service_main;
mod shutdown;
mod spin;
mod status_query;
mod status_table;
mod wake;
mod worker;

pub use common_args::CommonArgs;
pub use config::{IceoryxSettings, ServiceArgs, ServiceConfig, env};
pub use error::{HandlerError, HandlerResult, RuntimeError, iox_err};
pub use hook::{Action, Hook};
pub use iox::{create_node, remove_domain_leftovers, service_name};
pub use logging::init_tracing;
pub use memory::{
    ALLOCATION_FAILED, NotingAlloc, keep_freed_memory, note_allocation_failures_in,
    take_allocation_failure,
};
pub use ports::{
    BACKPRESSURE_WAIT, BACKPRESSURE_WAIT_STALLED, JobEventSender, bounded_backpressure,
};
pub use priority::{BACKGROUND_NICE, lower_this_thread, nice_this_thread};
pub use process_group::signal_group;
pub use received::{Leases, Received};
pub use service::{Context, Handler, PENDING_POLL, Setup, StopReason, Work, run};
pub use service_main::{NoConfig, defaults, parse_args, serve, service_main};
pub use shutdown::Shutdown;
pub use spin::{drain, spin_then_wait, wait_any};
pub use status_query::{StatusError, is_remote_error, query_status};
pub use status_table::write_status_table;
pub use wake::Waker;
pub use worker::{Worker, WorkerPanic, unwoken};

/// The iceoryx2 service type used by all pingrip processes.
pub type Ipc = iceoryx2::service::ipc::Service;
