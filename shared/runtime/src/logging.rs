//! Tracing setup; iceoryx2 logs are routed into the same subscriber.
use iceoryx2::prelude::{LogLevel, set_log_level_from_env_or};
use tracing_subscriber::EnvFilter;

/// Installs a compact `fmt` subscriber on stderr, filtered by `RUST_LOG` (default
/// `info`), and sets iceoryx2's own level from `IOX2_LOG_LEVEL` (default `warn`; its
/// events arrive with target `iceoryx2_bb_loggers::tracing`). Safe to call twice: a
/// second call (e.g. from another in-process test) keeps the first subscriber.
pub fn init_tracing() {
    set_log_level_from_env_or(LogLevel::Warn);
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("info"));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .with_target(false)
        .compact()
        .try_init();
}
