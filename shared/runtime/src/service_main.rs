//! The `main` of a service binary: one command line for the runtime's [`ServiceArgs`]
//! and the handler's own configuration, tracing, signals, the exit status.
use std::process::ExitCode;

use tracing::error;

use crate::{Handler, RuntimeError, ServiceArgs, ServiceConfig, Shutdown, StopReason, run};

/// The whole `main` of a service binary: parse [`ServiceArgs`] and the handler's own
/// [`Handler::Config`] from one command line (`--help` lists both), set up tracing and
/// the signal handlers, [`run`](crate::run), map the result to an exit code (0 on a
/// graceful stop).
pub fn service_main<H: Handler>(name: &'static str, about: &'static str) -> ExitCode
where
    H::Config: clap::Args + clap::FromArgMatches,
{
    let (service, own) = parse_args::<H::Config>(name, about);
    serve(|shutdown| run::<H>(&service, own, shutdown))
}

/// Parses the runtime's [`ServiceArgs`] and a service's own `C` from the process's
/// command line (and environment); on a usage error prints it and exits (status 2).
pub fn parse_args<C: clap::Args + clap::FromArgMatches>(
    name: &'static str,
    about: &'static str,
) -> (ServiceConfig, C) {
    use clap::{Args, FromArgMatches};
    let cmd = C::augment_args(ServiceArgs::augment_args(
        clap::Command::new(name).about(about),
    ));
    let m = cmd.get_matches();
    let parsed = ServiceArgs::from_arg_matches(&m).and_then(|s| Ok((s, C::from_arg_matches(&m)?)));
    match parsed {
        Ok((service, own)) => (service.into(), own),
        Err(e) => e.exit(),
    }
}

/// The defaults of a service's own configuration: its command line with no arguments,
/// the environment ignored. The defaults are written once, on the `clap` attributes.
pub fn defaults<C: clap::Args + clap::FromArgMatches>() -> C {
    let cmd = C::augment_args(clap::Command::new("defaults")).mut_args(|a| a.env(None));
    let m = cmd
        .try_get_matches_from(["defaults"])
        .unwrap_or_else(|e| panic!("a service configuration needs every field defaulted: {e}"));
    C::from_arg_matches(&m)
        .unwrap_or_else(|e| panic!("a service configuration needs every field defaulted: {e}"))
}

/// The configuration of a service that has none of its own.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, clap::Args)]
pub struct NoConfig {}

/// The tail of every service `main`: tracing, signal-driven [`Shutdown`], `run`, and the
/// exit status (the error logged).
pub fn serve(run: impl FnOnce(&Shutdown) -> Result<StopReason, RuntimeError>) -> ExitCode {
    crate::init_tracing();
    let shutdown = Shutdown::with_signals();
    match run(&shutdown) {
        Ok(_) => ExitCode::SUCCESS,
        Err(e) => {
            error!("{e}");
            ExitCode::FAILURE
        }
    }
}
