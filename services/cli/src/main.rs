//! `pingrip`: parse, set up logging, dispatch to [`pingrip_cli::run`], report an error.
//! Exit status: 0 success, 1 failure, 2 usage (clap).

use std::io::{IsTerminal, Write};
use std::process::ExitCode;

use clap::Parser;
use pingrip_cli::cli::Cli;
use tracing_subscriber::EnvFilter;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let level = match cli.verbose {
        0 => "warn",
        1 => "info",
        _ => "debug",
    };
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new(level));
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal())
        .init();
    let (mut out, mut err) = (std::io::stdout().lock(), std::io::stderr());
    match pingrip_cli::run(&cli, &mut out, &mut err) {
        Ok(()) => ExitCode::SUCCESS,
        // The reader went away (`pingrip ... --json - | head`): not a failure of ours.
        Err(e) if pingrip_cli::is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            tracing::debug!(error = ?e, "command failed");
            // Not eprintln!: it panics when stderr is closed.
            let _ = writeln!(std::io::stderr(), "{}", pingrip_cli::error_report(&e));
            ExitCode::FAILURE
        }
    }
}
