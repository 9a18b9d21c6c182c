//! Service configuration: from CLI flags or the environment the supervisor sets.
use std::path::PathBuf;
use std::time::Duration;

/// Names of the environment variables the supervisor sets for each child.
pub mod env {
    /// Service name (e.g. `grasp-enum`).
    pub const NAME: &str = "PINGRIP_SERVICE_NAME";
    /// Instance index `0..count`.
    pub const INSTANCE: &str = "PINGRIP_INSTANCE";
    /// Number of instances.
    pub const INSTANCE_COUNT: &str = "PINGRIP_INSTANCE_COUNT";
    /// Path of an iceoryx2 TOML config file.
    pub const IOX2_CONFIG: &str = "PINGRIP_IOX2_CONFIG";
    /// iceoryx2 prefix (overrides the file).
    pub const IOX2_PREFIX: &str = "PINGRIP_IOX2_PREFIX";
    /// iceoryx2 root path (overrides the file).
    pub const IOX2_ROOT: &str = "PINGRIP_IOX2_ROOT";
    /// Heartbeat period in milliseconds.
    pub const HEARTBEAT_MS: &str = "PINGRIP_HEARTBEAT_MS";
    /// Spin budget in microseconds before blocking.
    pub const SPIN_US: &str = "PINGRIP_SPIN_US";
    /// `true`: the supervisor owns dead-node cleanup (see `IceoryxSettings::supervised`).
    pub const IOX2_SUPERVISED: &str = "PINGRIP_IOX2_SUPERVISED";
    /// How the previous run of this instance ended, when the supervisor knows more than
    /// its exit status: [`MEMORY_LIMIT`] (OOM-killed in its memory cgroup).
    pub const PREVIOUS_EXIT: &str = "PINGRIP_PREVIOUS_EXIT";
    /// [`PREVIOUS_EXIT`]: the kernel killed the previous run at its memory limit.
    pub const MEMORY_LIMIT: &str = "memory-limit";
}

/// Where the iceoryx2 configuration comes from. Without a file the iceoryx2 defaults are
/// used (never the global lookup); `prefix`/`root_path` override either.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct IceoryxSettings {
    /// iceoryx2 TOML config file.
    pub config_file: Option<PathBuf>,
    /// Prefix of every shm object and file (e.g. `pingrip_`).
    pub prefix: Option<String>,
    /// Root path for nodes/, services/ and event sockets.
    pub root_path: Option<PathBuf>,
    /// The domain has a supervisor that cleans dead nodes: this process turns off
    /// iceoryx2's automatic cleanup on node creation/destruction and service open, so
    /// two processes never clean the same dead node at once (the loser of that race
    /// falls back to iceoryx2's global config and fails).
    pub supervised: bool,
}

/// Configuration of one service instance.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ServiceConfig {
    /// Service name, used in the tracing span and the heartbeat service name.
    pub name: String,
    /// Instance index, `0..instance_count`.
    pub instance: u32,
    /// Number of instances of this service.
    pub instance_count: u32,
    /// iceoryx2 configuration source.
    pub iceoryx: IceoryxSettings,
    /// Heartbeat period (must be well below the supervisor's heartbeat deadline).
    pub heartbeat_period: Duration,
    /// How long the loop keeps polling after the last work before it blocks.
    /// Zero: block at once (idle services); e.g. 200 µs for the plan path.
    pub spin_budget: Duration,
}

impl ServiceConfig {
    /// Instance 0 of 1 of `name`, iceoryx2 defaults, heartbeat every 200 ms, no spinning.
    pub fn new(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            instance: 0,
            instance_count: 1,
            iceoryx: IceoryxSettings::default(),
            heartbeat_period: Duration::from_millis(200),
            spin_budget: Duration::ZERO,
        }
    }

    /// Checks the invariants.
    pub fn validate(&self) -> Result<(), crate::RuntimeError> {
        let bad = |m: String| Err(crate::RuntimeError::Config(m));
        if self.name.is_empty() || self.name.len() > 32 || !self.name.is_ascii() {
            return bad(format!(
                "service name `{}` must be 1..=32 ASCII bytes",
                self.name
            ));
        }
        if self.instance_count == 0 || self.instance >= self.instance_count {
            return bad(format!(
                "instance {} of {} is out of range",
                self.instance, self.instance_count
            ));
        }
        if self.heartbeat_period.is_zero() {
            return bad("heartbeat period must be > 0".into());
        }
        Ok(())
    }

    /// The environment a supervisor passes so that [`ServiceArgs`] rebuilds this config.
    pub fn to_env(&self) -> Vec<(&'static str, String)> {
        let mut v = vec![
            (env::NAME, self.name.clone()),
            (env::INSTANCE, self.instance.to_string()),
            (env::INSTANCE_COUNT, self.instance_count.to_string()),
            (
                env::HEARTBEAT_MS,
                self.heartbeat_period.as_millis().to_string(),
            ),
            (env::SPIN_US, self.spin_budget.as_micros().to_string()),
        ];
        if let Some(f) = &self.iceoryx.config_file {
            v.push((env::IOX2_CONFIG, f.display().to_string()));
        }
        if let Some(p) = &self.iceoryx.prefix {
            v.push((env::IOX2_PREFIX, p.clone()));
        }
        if let Some(r) = &self.iceoryx.root_path {
            v.push((env::IOX2_ROOT, r.display().to_string()));
        }
        v.push((env::IOX2_SUPERVISED, self.iceoryx.supervised.to_string()));
        v
    }
}

/// Command-line/environment form of [`ServiceConfig`]; `#[command(flatten)]` it into a
/// service's own clap parser, or use [`service_main`](crate::service_main).
#[derive(Debug, Clone, clap::Args)]
pub struct ServiceArgs {
    /// Service name.
    #[arg(long = "service-name", env = env::NAME)]
    pub name: String,
    /// Instance index.
    #[arg(long, env = env::INSTANCE, default_value_t = 0)]
    pub instance: u32,
    /// Number of instances.
    #[arg(long, env = env::INSTANCE_COUNT, default_value_t = 1)]
    pub instance_count: u32,
    /// iceoryx2 config file.
    #[arg(long = "iox2-config", env = env::IOX2_CONFIG)]
    pub iox2_config: Option<PathBuf>,
    /// iceoryx2 prefix.
    #[arg(long = "iox2-prefix", env = env::IOX2_PREFIX)]
    pub iox2_prefix: Option<String>,
    /// iceoryx2 root path.
    #[arg(long = "iox2-root", env = env::IOX2_ROOT)]
    pub iox2_root: Option<PathBuf>,
    /// The supervisor owns dead-node cleanup.
    #[arg(long = "iox2-supervised", env = env::IOX2_SUPERVISED, default_value_t = false, action = clap::ArgAction::Set)]
    pub iox2_supervised: bool,
    /// Heartbeat period in ms.
    #[arg(long = "heartbeat-ms", env = env::HEARTBEAT_MS, default_value_t = 200)]
    pub heartbeat_ms: u64,
    /// Spin budget in µs.
    #[arg(long = "spin-us", env = env::SPIN_US, default_value_t = 0)]
    pub spin_us: u64,
}

impl From<ServiceArgs> for ServiceConfig {
    fn from(a: ServiceArgs) -> Self {
        Self {
            name: a.name,
            instance: a.instance,
            instance_count: a.instance_count,
            iceoryx: IceoryxSettings {
                config_file: a.iox2_config,
                prefix: a.iox2_prefix,
                root_path: a.iox2_root,
                supervised: a.iox2_supervised,
            },
            heartbeat_period: Duration::from_millis(a.heartbeat_ms),
            spin_budget: Duration::from_micros(a.spin_us),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct Cli {
        #[command(flatten)]
        svc: ServiceArgs,
    }

    #[test]
    fn env_round_trips_through_the_cli_form() {
        let mut cfg = ServiceConfig::new("path-search");
        cfg.instance = 1;
        cfg.instance_count = 2;
        cfg.spin_budget = Duration::from_micros(150);
        cfg.iceoryx.prefix = Some("cell_".into());
        cfg.iceoryx.root_path = Some("/tmp/cell/".into());
        cfg.iceoryx.supervised = true;
        let mut argv = vec!["svc".to_string()];
        for (k, v) in cfg.to_env() {
            let flag = match k {
                env::NAME => "--service-name",
                env::INSTANCE => "--instance",
                env::INSTANCE_COUNT => "--instance-count",
                env::HEARTBEAT_MS => "--heartbeat-ms",
                env::SPIN_US => "--spin-us",
                env::IOX2_PREFIX => "--iox2-prefix",
                env::IOX2_ROOT => "--iox2-root",
                env::IOX2_SUPERVISED => "--iox2-supervised",
                _ => "--iox2-config",
            };
            argv.push(flag.into());
            argv.push(v);
        }
        let parsed: ServiceConfig = Cli::parse_from(argv).svc.into();
        assert_eq!(parsed, cfg);
        assert!(parsed.validate().is_ok());
    }

    #[test]
    fn invalid_instance_is_rejected() {
        let mut cfg = ServiceConfig::new("x");
        cfg.instance = 3;
        assert!(
            cfg.validate()
                .unwrap_err()
                .to_string()
                .contains("instance 3 of 1")
        );
    }
}
