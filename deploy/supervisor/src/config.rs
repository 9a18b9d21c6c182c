//! The cell configuration (`deploy/pingrip.toml`): serde, kebab-case, unknown fields
//! rejected, every default explicit. [`CellConfig::load`] reports a bad file as an
//! error naming the file and the field.
use std::path::{Path, PathBuf};
use std::time::Duration;

use pingrip_runtime::IceoryxSettings;
use serde::Deserialize;

use crate::policy::{Backoff, RestartPolicy};

/// A configuration error: the file and what is wrong with it.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct ConfigError {
    /// The config file.
    pub path: PathBuf,
    /// What is wrong (TOML errors include line, column and field).
    pub message: String,
}

/// The whole file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct CellConfig {
    /// iceoryx2 domain of the cell.
    #[serde(default)]
    pub iceoryx2: IceoryxSection,
    /// Supervisor settings.
    #[serde(default)]
    pub supervisor: SupervisorSection,
    /// Policy every service inherits unless it overrides a field.
    #[serde(default)]
    pub defaults: Policy,
    /// The supervised services (`[[service]]`).
    #[serde(default, rename = "service")]
    pub services: Vec<ServiceSpec>,
    /// Directory of the config file (relative paths resolve against it).
    #[serde(skip)]
    pub base_dir: PathBuf,
    /// The file this was loaded from.
    #[serde(skip)]
    pub path: PathBuf,
}

/// `[iceoryx2]`: which domain (prefix + root path) the cell lives in.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct IceoryxSection {
    /// iceoryx2 config file, relative to this file; none: iceoryx2 defaults.
    #[serde(default)]
    pub config_file: Option<PathBuf>,
    /// Prefix of all shm objects and files. Default `pingrip_`.
    #[serde(default = "default_prefix")]
    pub prefix: String,
    /// Root path. Default `/tmp/pingrip/`. Keep `prefix + root-path` ≤ 60 bytes.
    #[serde(default = "default_root")]
    pub root_path: PathBuf,
}

fn default_prefix() -> String {
    "pingrip_".into()
}
fn default_root() -> PathBuf {
    "/tmp/pingrip/".into()
}

impl Default for IceoryxSection {
    fn default() -> Self {
        Self {
            config_file: None,
            prefix: default_prefix(),
            root_path: default_root(),
        }
    }
}

/// `[supervisor]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct SupervisorSection {
    /// Period of the scan for exits, hung children, dead nodes and due restarts.
    /// Default 100 ms.
    #[serde(default = "default_tick")]
    pub tick_ms: u64,
    /// Where bare binary names resolve; default: the supervisor's own directory.
    #[serde(default)]
    pub bin_dir: Option<PathBuf>,
}

fn default_tick() -> u64 {
    100
}

impl Default for SupervisorSection {
    fn default() -> Self {
        Self {
            tick_ms: default_tick(),
            bin_dir: None,
        }
    }
}

/// Restart, heartbeat and stop policy of a service.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case", default)]
pub struct Policy {
    /// `never | on-failure | always`. Default `on-failure`.
    pub restart: RestartPolicy,
    /// Restarts allowed within `restart-window-ms`; one more exit gives up. Default 5.
    pub max_restarts: u32,
    /// Crash-loop window. A run longer than this also resets the backoff. Default 60 s.
    pub restart_window_ms: u64,
    /// Delay before a restart. Default 200 ms ×2 up to 10 s.
    pub backoff: Backoff,
    /// Stop ladder: stop event at 0, SIGTERM at `term-after-ms`, SIGKILL at
    /// `stop-timeout-ms`. Defaults 1500 ms and 3000 ms.
    pub term_after_ms: u64,
    /// See `term-after-ms`.
    pub stop_timeout_ms: u64,
    /// Heartbeat period of the child. Default 200 ms.
    pub heartbeat_period_ms: u64,
    /// Silence after which a running child counts as hung (SIGKILL, restart). Default 2 s.
    pub heartbeat_deadline_ms: u64,
    /// Silence allowed before the first heartbeat. Default 10 s.
    pub startup_timeout_ms: u64,
    /// Spin budget of the child's loop before it blocks. Default 0 µs.
    pub spin_budget_us: u64,
}

impl Default for Policy {
    fn default() -> Self {
        Self {
            restart: RestartPolicy::OnFailure,
            max_restarts: 5,
            restart_window_ms: 60_000,
            backoff: Backoff::default(),
            term_after_ms: 1_500,
            stop_timeout_ms: 3_000,
            heartbeat_period_ms: 200,
            heartbeat_deadline_ms: 2_000,
            startup_timeout_ms: 10_000,
            spin_budget_us: 0,
        }
    }
}

impl Policy {
    /// Crash-loop window.
    pub fn restart_window(&self) -> Duration {
        Duration::from_millis(self.restart_window_ms)
    }
    /// When SIGTERM follows the stop event.
    pub fn term_after(&self) -> Duration {
        Duration::from_millis(self.term_after_ms)
    }
    /// When SIGKILL follows.
    pub fn stop_timeout(&self) -> Duration {
        Duration::from_millis(self.stop_timeout_ms)
    }
    /// Child heartbeat period.
    pub fn heartbeat_period(&self) -> Duration {
        Duration::from_millis(self.heartbeat_period_ms)
    }
    /// Heartbeat deadline.
    pub fn heartbeat_deadline(&self) -> Duration {
        Duration::from_millis(self.heartbeat_deadline_ms)
    }
    /// Startup timeout.
    pub fn startup_timeout(&self) -> Duration {
        Duration::from_millis(self.startup_timeout_ms)
    }
}

/// One `[[service]]`. Policy fields left out come from `[defaults]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct ServiceSpec {
    /// Unique name, 1..=32 of `[a-z0-9-]` (used in service names and logs).
    pub name: String,
    /// Executable: a bare name resolves in `bin-dir` (default: next to the
    /// supervisor), a relative path against this file, an absolute path as is.
    pub binary: PathBuf,
    /// Arguments.
    #[serde(default)]
    pub args: Vec<String>,
    /// Number of instances (each gets `PINGRIP_INSTANCE=i`, `PINGRIP_INSTANCE_COUNT=n`).
    #[serde(default = "one")]
    pub instances: u32,
    /// Override of `defaults.restart`.
    pub restart: Option<RestartPolicy>,
    /// Override of `defaults.max-restarts`.
    pub max_restarts: Option<u32>,
    /// Override of `defaults.restart-window-ms`.
    pub restart_window_ms: Option<u64>,
    /// Override of `defaults.backoff`.
    pub backoff: Option<Backoff>,
    /// Override of `defaults.term-after-ms`.
    pub term_after_ms: Option<u64>,
    /// Override of `defaults.stop-timeout-ms`.
    pub stop_timeout_ms: Option<u64>,
    /// Override of `defaults.heartbeat-period-ms`.
    pub heartbeat_period_ms: Option<u64>,
    /// Override of `defaults.heartbeat-deadline-ms`.
    pub heartbeat_deadline_ms: Option<u64>,
    /// Override of `defaults.startup-timeout-ms`.
    pub startup_timeout_ms: Option<u64>,
    /// Override of `defaults.spin-budget-us`.
    pub spin_budget_us: Option<u64>,
}

fn one() -> u32 {
    1
}

/// A service after defaults and path resolution.
#[derive(Debug, Clone, PartialEq)]
pub struct ResolvedService {
    /// Name.
    pub name: String,
    /// Absolute (or as-given) executable path.
    pub binary: PathBuf,
    /// Arguments.
    pub args: Vec<String>,
    /// Instances.
    pub instances: u32,
    /// Effective policy.
    pub policy: Policy,
}

impl CellConfig {
    /// Reads, parses and validates `path`.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        let err = |message: String| ConfigError {
            path: path.to_path_buf(),
            message,
        };
        let text = std::fs::read_to_string(path).map_err(|e| err(format!("cannot read: {e}")))?;
        let mut cfg = Self::parse(&text).map_err(|e| err(e.message))?;
        cfg.path = path.to_path_buf();
        cfg.base_dir = path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        Ok(cfg)
    }

    /// Parses and validates TOML text (paths stay unresolved; `path` is empty).
    pub fn parse(text: &str) -> Result<Self, ConfigError> {
        let err = |message: String| ConfigError {
            path: PathBuf::from("<config>"),
            message,
        };
        let cfg: CellConfig = toml::from_str(text).map_err(|e| err(e.to_string()))?;
        cfg.validate().map_err(err)?;
        Ok(cfg)
    }

    fn validate(&self) -> Result<(), String> {
        let pre = &self.iceoryx2.prefix;
        if pre.is_empty()
            || !pre
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-')
        {
            return Err(format!(
                "iceoryx2.prefix `{pre}` must be non-empty [A-Za-z0-9_-]"
            ));
        }
        let len = pre.len() + self.iceoryx2.root_path.as_os_str().len();
        if len > 60 {
            return Err(format!(
                "iceoryx2.prefix + iceoryx2.root-path is {len} bytes; keep it <= 60 (unix socket path limit)"
            ));
        }
        if self.supervisor.tick_ms == 0 {
            return Err("supervisor.tick-ms must be > 0".into());
        }
        check_policy("defaults", &self.defaults)?;
        let mut seen = std::collections::HashSet::new();
        for s in &self.services {
            let n = &s.name;
            if n.is_empty()
                || n.len() > 32
                || !n
                    .bytes()
                    .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-')
            {
                return Err(format!("service `{n}`: name must be 1..=32 of [a-z0-9-]"));
            }
            if !seen.insert(n.clone()) {
                return Err(format!("service `{n}`: name is used twice"));
            }
            if s.instances == 0 {
                return Err(format!("service `{n}`: instances must be >= 1"));
            }
            if s.binary.as_os_str().is_empty() {
                return Err(format!("service `{n}`: binary must not be empty"));
            }
            check_policy(&format!("service `{n}`"), &s.policy(&self.defaults))?;
        }
        Ok(())
    }

    /// The services with defaults applied and binaries resolved.
    pub fn resolved_services(&self) -> Vec<ResolvedService> {
        let bin_dir = self
            .supervisor
            .bin_dir
            .clone()
            .map(|d| self.base_dir.join(d))
            .unwrap_or_else(|| {
                std::env::current_exe()
                    .ok()
                    .and_then(|p| p.parent().map(Path::to_path_buf))
                    .unwrap_or_else(|| PathBuf::from("."))
            });
        self.services
            .iter()
            .map(|s| {
                let binary = if s.binary.is_absolute() {
                    s.binary.clone()
                } else if s.binary.components().count() == 1 {
                    bin_dir.join(&s.binary)
                } else {
                    self.base_dir.join(&s.binary)
                };
                ResolvedService {
                    name: s.name.clone(),
                    binary,
                    args: s.args.clone(),
                    instances: s.instances,
                    policy: s.policy(&self.defaults),
                }
            })
            .collect()
    }

    /// The iceoryx2 settings every child, client and the supervisor use (`supervised`:
    /// only the supervisor cleans dead nodes, explicitly).
    pub fn iceoryx_settings(&self) -> IceoryxSettings {
        IceoryxSettings {
            config_file: self
                .iceoryx2
                .config_file
                .as_ref()
                .map(|f| self.base_dir.join(f)),
            prefix: Some(self.iceoryx2.prefix.clone()),
            root_path: Some(self.iceoryx2.root_path.clone()),
            supervised: true,
        }
    }
}

impl ServiceSpec {
    fn policy(&self, d: &Policy) -> Policy {
        Policy {
            restart: self.restart.unwrap_or(d.restart),
            max_restarts: self.max_restarts.unwrap_or(d.max_restarts),
            restart_window_ms: self.restart_window_ms.unwrap_or(d.restart_window_ms),
            backoff: self.backoff.clone().unwrap_or_else(|| d.backoff.clone()),
            term_after_ms: self.term_after_ms.unwrap_or(d.term_after_ms),
            stop_timeout_ms: self.stop_timeout_ms.unwrap_or(d.stop_timeout_ms),
            heartbeat_period_ms: self.heartbeat_period_ms.unwrap_or(d.heartbeat_period_ms),
            heartbeat_deadline_ms: self
                .heartbeat_deadline_ms
                .unwrap_or(d.heartbeat_deadline_ms),
            startup_timeout_ms: self.startup_timeout_ms.unwrap_or(d.startup_timeout_ms),
            spin_budget_us: self.spin_budget_us.unwrap_or(d.spin_budget_us),
        }
    }
}

fn check_policy(what: &str, p: &Policy) -> Result<(), String> {
    if p.heartbeat_period_ms == 0 {
        return Err(format!("{what}: heartbeat-period-ms must be > 0"));
    }
    if p.heartbeat_deadline_ms <= p.heartbeat_period_ms {
        return Err(format!(
            "{what}: heartbeat-deadline-ms ({}) must exceed heartbeat-period-ms ({})",
            p.heartbeat_deadline_ms, p.heartbeat_period_ms
        ));
    }
    if p.term_after_ms > p.stop_timeout_ms {
        return Err(format!(
            "{what}: term-after-ms ({}) must not exceed stop-timeout-ms ({})",
            p.term_after_ms, p.stop_timeout_ms
        ));
    }
    if p.restart_window_ms == 0 {
        return Err(format!("{what}: restart-window-ms must be > 0"));
    }
    p.backoff
        .validate()
        .map_err(|e| format!("{what}: backoff.{e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_production_cell_config_parses() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../pingrip.toml");
        let cfg = CellConfig::load(&path).unwrap();
        let names: Vec<(String, u32)> = cfg
            .services
            .iter()
            .map(|s| (s.name.clone(), s.instances))
            .collect();
        assert_eq!(
            names,
            [
                ("grasp-enum".to_string(), 2),
                ("graph-build".to_string(), 1),
                ("path-search".to_string(), 1),
                ("actuator".to_string(), 1)
            ]
        );
        let exe_dir = std::env::current_exe()
            .unwrap()
            .parent()
            .unwrap()
            .to_path_buf();
        let r = cfg.resolved_services();
        assert_eq!(r[0].binary, exe_dir.join("pingrip-grasp-enum"));
        assert!(
            cfg.iceoryx_settings()
                .config_file
                .unwrap()
                .ends_with("iceoryx2.toml")
        );
    }

    #[test]
    fn the_production_iceoryx_config_loads() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../iceoryx2.toml");
        let s = IceoryxSettings {
            config_file: Some(path),
            ..Default::default()
        };
        let cfg = s.to_config().unwrap();
        assert_eq!(cfg.global.prefix.to_string(), "pingrip_");
        assert_eq!(cfg.defaults.publish_subscribe.max_subscribers, 8);
        assert!(cfg.global.node.cleanup_dead_nodes_on_creation);
    }

    #[test]
    fn unknown_field_names_field_and_line() {
        let e = CellConfig::parse("[defaults]\nmax-restart = 3\n").unwrap_err();
        let m = e.to_string();
        assert!(m.contains("unknown field `max-restart`"), "{m}");
        assert!(m.contains("line 2"), "{m}");
    }

    #[test]
    fn invalid_values_name_the_service_and_field() {
        let e = CellConfig::parse(
            "[[service]]\nname = \"x\"\nbinary = \"b\"\nheartbeat-deadline-ms = 100\nheartbeat-period-ms = 200\n",
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("service `x`: heartbeat-deadline-ms"),
            "{e}"
        );
        let e = CellConfig::parse("[[service]]\nname = \"x\"\nbinary = \"b\"\ninstances = 0\n")
            .unwrap_err();
        assert!(e.to_string().contains("instances must be >= 1"), "{e}");
        let e = CellConfig::parse("[defaults]\nrestart = \"sometimes\"\n").unwrap_err();
        assert!(e.to_string().contains("sometimes"), "{e}");
    }

    #[test]
    fn service_overrides_defaults() {
        let c = CellConfig::parse(
            "[defaults]\nmax-restarts = 7\n[[service]]\nname = \"a\"\nbinary = \"/bin/a\"\nrestart = \"always\"\n",
        )
        .unwrap();
        let r = &c.resolved_services()[0];
        assert_eq!(r.policy.restart, RestartPolicy::Always);
        assert_eq!(r.policy.max_restarts, 7);
        assert_eq!(r.binary, PathBuf::from("/bin/a"));
    }
}
