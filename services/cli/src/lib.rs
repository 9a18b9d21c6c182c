//! `pingrip`, the operator command line of the pin-array grasp planner.
//!
//! `main.rs` only parses, sets up logging and calls [`run`]; everything else lives here
//! so tests can drive it in-process.
//!
//! - [`cli`]: the clap types (`pingrip <SUBCOMMAND>`).
//! - [`gripper_args`]: `--cell` (the cell file, read by [`pingrip_deployment`]) and the
//!   gripper flags every subcommand shares.
//! - [`part_args`]: `PART` and `--unit`.
//! - [`graph_args`]: `PART`, the gripper flags, `--paper` and `--artifact` of the graph
//!   subcommands; [`graph_source`] loads or builds the graph they name.
//! - [`node_spec`]: `NODE` (`17`, `g3@1,2`, `3:1,2`).
//! - [`ranking`]: `grasps --best`; [`reach`]: `plan --reach`.
//! - [`commands`]: one file per subcommand.
//! - [`report`]: the summary table and the JSON output.
//! - [`output_file`]: output files that appear whole or not at all; [`json_out`]:
//!   `--json FILE|-` of every subcommand.
//! - [`progress`]: the terminal progress bar.
//! - [`sim_args`]: the flags of `simulate` and `verify-graph` (the simulated gripper).
//!
//! Results go to stdout, everything for the operator's eyes to stderr. Log levels (on
//! stderr, `-v`/`-vv` or `RUST_LOG`): `warn` (default) something the operator should
//! act on; `info` each step with its counts and time; `debug` error details and the
//! planner's own messages.
#![warn(missing_docs)]

pub mod budget_args;
pub mod cli;
pub mod commands;
pub mod enumeration;
pub mod enumeration_args;
pub mod graph_args;
pub mod graph_source;
pub mod gripper_args;
pub mod json_out;
pub mod node_spec;
pub mod output_file;
pub mod part_args;
pub mod progress;
pub mod ranking;
pub mod reach;
pub mod render_args;
pub mod report;
pub mod robust_args;
pub mod robust_search;
pub mod sim_args;

use std::io::Write;

use cli::{Cli, Command};

/// Runs one parsed command line, writing results to `out` and the human summary to
/// `err` where `out` must stay machine-readable (`--json -`).
pub fn run(cli: &Cli, out: &mut dyn Write, err: &mut dyn Write) -> anyhow::Result<()> {
    match &cli.command {
        Command::Grasps(args) => {
            let _span =
                tracing::info_span!("grasps", part = %args.input.part.part.display()).entered();
            commands::grasps::run(args, out, err)
        }
        Command::Graph(args) => {
            let _span = tracing::info_span!("graph", part = %args.source.input.part.part.display())
                .entered();
            commands::graph::run(args, out, err)
        }
        Command::Plan(args) => {
            let _span = tracing::info_span!("plan", part = %args.source.input.part.part.display())
                .entered();
            commands::plan::run(args, out, err)
        }
        Command::Cell(args) => commands::cell::run(args, out),
        Command::Up(args) => commands::online::up(args),
        Command::Status(args) => commands::online::status(args, out),
        Command::Submit(args) => commands::online::submit(args, out),
        Command::Jobs(args) => commands::jobs::list(args, out),
        Command::Cancel(args) => commands::jobs::cancel(args, out),
        Command::Forget(args) => commands::jobs::forget(args, out),
        Command::Execute(args) => commands::online::execute(args, out),
        Command::Estop(args) => commands::online::estop(args, out),
        Command::Resume(args) => commands::online::resume(args, out),
        Command::Demo(args) => commands::online::demo(args),
        Command::Render(what) => commands::render::run(what, out),
        Command::Report(args) => commands::report::run(args, out),
        Command::Simulate(args) => {
            let _span =
                tracing::info_span!("simulate", part = %args.source.input.part.part.display())
                    .entered();
            commands::simulate::run(args, out)
        }
        Command::VerifyGraph(args) => {
            let _span =
                tracing::info_span!("verify-graph", part = %args.source.input.part.part.display())
                    .entered();
            commands::verify_graph::run(args, out, err)
        }
    }
}

/// The error and its causes, one per line, each cause once (a cause whose text the
/// message before it already contains is left out).
pub fn error_report(e: &anyhow::Error) -> String {
    let mut text = format!("pingrip: {e}");
    let mut last = e.to_string();
    for cause in e.chain().skip(1) {
        let c = cause.to_string();
        if !last.contains(&c) {
            text.push_str(&format!("\n  caused by: {c}"));
        }
        last = c;
    }
    text
}

/// True when the error comes from writing to a closed pipe.
pub fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}
