//! The `pingrip-supervisor` command line.
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use clap::{Parser, Subcommand};
use pingrip_deployment::DeployConfig;
use pingrip_runtime::{Shutdown, StatusError, query_status, write_status_table};

#[derive(Debug, Parser)]
#[command(
    name = "pingrip-supervisor",
    about = "Starts, watches and restarts the pingrip cell"
)]
struct Cli {
    /// The deployment file (`deploy/pingrip.toml` format): the services, their restart
    /// policy, the iceoryx2 domain and the cell file they run on.
    #[arg(
        long,
        short,
        env = "PINGRIP_DEPLOY",
        default_value = "/etc/pingrip/pingrip.toml"
    )]
    deploy: PathBuf,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Supervise the cell (the default).
    Run,
    /// Validate the configuration and exit.
    Check,
    /// Print the status table of the running supervisor.
    Status {
        /// Reply timeout in milliseconds.
        #[arg(long, default_value_t = 2000)]
        timeout_ms: u64,
    },
}

/// The whole `pingrip-supervisor` binary (also linked by the test fixture binary).
pub fn cli_main() -> ExitCode {
    let cli = Cli::parse();
    pingrip_runtime::init_tracing();
    let fail = |e: &dyn std::fmt::Display| {
        eprintln!("pingrip-supervisor: {e}");
        ExitCode::FAILURE
    };
    let cell = match DeployConfig::load(&cli.deploy) {
        Ok(c) => c,
        Err(e) => return fail(&e),
    };
    match cli.command.unwrap_or(Command::Run) {
        Command::Check => {
            println!(
                "{}: ok ({} services)",
                cli.deploy.display(),
                cell.services.len()
            );
            ExitCode::SUCCESS
        }
        Command::Status { timeout_ms } => {
            let timeout = Duration::from_millis(timeout_ms);
            let rows = cell
                .iceoryx_settings()
                .to_config()
                .map_err(StatusError::from)
                .and_then(|cfg| query_status(&cfg, timeout));
            match rows {
                Ok(rows) => match write_status_table(&mut std::io::stdout(), &rows) {
                    Ok(()) => ExitCode::SUCCESS,
                    Err(e) => fail(&e),
                },
                Err(e) => fail(&e),
            }
        }
        Command::Run => {
            let shutdown = Shutdown::with_signals();
            match crate::run(&cell, &shutdown) {
                Ok(_) => ExitCode::SUCCESS,
                Err(e) => fail(&e),
            }
        }
    }
}
