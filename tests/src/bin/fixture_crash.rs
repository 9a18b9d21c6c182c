//! Fixture: a service that always crashes at start. Fakes a broken deployment (bad
//! binary, missing calibration): it creates its iceoryx2 node and heartbeat notifier,
//! then exits with code 3 without running destructors, leaving a dead node behind for
//! the supervisor to clean up.
use clap::Parser;
use pingrip_runtime::{ServiceArgs, ServiceConfig, catalog, create_node};

#[derive(Debug, Parser)]
struct Cli {
    #[command(flatten)]
    service: ServiceArgs,
}

fn main() {
    let cfg: ServiceConfig = Cli::parse().service.into();
    if let Ok(iox) = cfg.iceoryx.to_config()
        && let Ok(node) = create_node(&format!("{}-{}", cfg.name, cfg.instance), &iox)
    {
        let _hb = catalog::heartbeat(&node, &cfg.name, cfg.instance, None);
        std::mem::forget(node);
    }
    eprintln!("fixture-crash: crashing at start (exit 3)");
    std::process::exit(3);
}
