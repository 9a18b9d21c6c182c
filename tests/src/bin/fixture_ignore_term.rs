//! Fixture: a service that ignores SIGTERM and the stop event. Fakes a service stuck in
//! an uninterruptible job: it heartbeats normally (so it is not "hung"), but only the
//! last rung of the stop ladder (SIGKILL) ends it.
use std::time::Duration;

use clap::Parser;
use iceoryx2::prelude::EventId;
use pingrip_runtime::{ServiceArgs, ServiceConfig, catalog, create_node};
use pingrip_wire::services as names;

#[derive(Debug, Parser)]
struct Cli {
    #[command(flatten)]
    service: ServiceArgs,
}

fn main() -> anyhow::Result<()> {
    // SAFETY: setting a signal disposition to SIG_IGN has no memory-safety concerns.
    #[allow(unsafe_code, reason = "ignoring SIGTERM needs libc")]
    unsafe {
        libc::signal(libc::SIGTERM, libc::SIG_IGN);
    }
    let cfg: ServiceConfig = Cli::parse().service.into();
    let node = create_node(
        &format!("{}-{}", cfg.name, cfg.instance),
        &cfg.iceoryx.to_config()?,
    )?;
    let hb = catalog::heartbeat(&node, &cfg.name, cfg.instance, None)?
        .notifier_builder()
        .default_event_id(EventId::new(names::EVENT_HEARTBEAT))
        .create()
        .map_err(|e| anyhow::anyhow!("heartbeat notifier: {e:?}"))?;
    eprintln!("fixture-ignore-term: ignoring SIGTERM and the stop event");
    loop {
        let _ = hb.notify();
        std::thread::sleep(cfg.heartbeat_period.min(Duration::from_millis(100)));
    }
}
