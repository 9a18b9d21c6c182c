//! The whole deployment file (`deploy/pingrip.toml`), [`DeployConfig`]: serde,
//! kebab-case, unknown fields rejected, every default explicit. [`DeployConfig::load`]
//! reports a bad file as an error naming the file and the field.
use std::path::{Path, PathBuf};

use pingrip_runtime::IceoryxSettings;
use serde::Deserialize;

use crate::error::{ConfigError, ConfigProblem, InvalidValue, invalid};
use crate::jobs::JobsSection;
use crate::policy::{Policy, check_policy};
use crate::sections::{IceoryxSection, SupervisorSection};
use crate::service::{ResolvedService, ServiceSpec};

/// Environment variable of the job store's directory (the services' `--data-dir`).
pub const DATA_DIR_ENV: &str = "PINGRIP_DATA_DIR";

/// The whole file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct DeployConfig {
    /// The cell file (`deploy/cell.toml` format) whose gripper every service runs on,
    /// relative to this file; given to each child as `$PINGRIP_CELL`. None: the
    /// children's own default (the built-in cell).
    #[serde(default)]
    pub cell: Option<PathBuf>,
    /// The job store of every service, relative to this file; given to each child as
    /// `$PINGRIP_DATA_DIR` (a `--data-dir` in a service's `args` still wins). None: the
    /// services' default (`/var/tmp/pingrip`). `pingrip jobs`, `forget` read it.
    #[serde(default)]
    pub data_dir: Option<PathBuf>,
    /// What one job may cost, and how often its work may kill a worker.
    #[serde(default)]
    pub jobs: JobsSection,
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

impl DeployConfig {
    /// Reads, parses and validates `path`.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        let err = |problem| ConfigError {
            path: path.to_path_buf(),
            problem: Box::new(problem),
        };
        let text = std::fs::read_to_string(path).map_err(|e| err(ConfigProblem::Read(e)))?;
        let mut cfg = Self::parse_text(&text).map_err(err)?;
        cfg.path = path.to_path_buf();
        cfg.base_dir = path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        if let Some(cell) = cfg.cell_file() {
            crate::load_gripper(Some(&cell)).map_err(|e| err(ConfigProblem::Cell(e)))?;
        }
        Ok(cfg)
    }

    /// Parses and validates TOML text (paths stay unresolved; `path` is empty).
    pub fn parse(text: &str) -> Result<Self, ConfigError> {
        Self::parse_text(text).map_err(|problem| ConfigError {
            path: PathBuf::from("<config>"),
            problem: Box::new(problem),
        })
    }

    fn parse_text(text: &str) -> Result<Self, ConfigProblem> {
        let cfg: DeployConfig = toml::from_str(text).map_err(ConfigProblem::Toml)?;
        cfg.validate()?;
        Ok(cfg)
    }

    fn validate(&self) -> Result<(), InvalidValue> {
        let pre = &self.iceoryx2.prefix;
        if pre.is_empty()
            || !pre
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-')
        {
            return invalid(
                "iceoryx2.prefix",
                format!("`{pre}`"),
                "must be non-empty [A-Za-z0-9_-]",
            );
        }
        let len = pre.len() + self.iceoryx2.root_path.as_os_str().len();
        if len > 60 {
            return invalid(
                "iceoryx2.prefix + iceoryx2.root-path",
                format!("{len} bytes"),
                "must be <= 60 (the unix socket path limit)",
            );
        }
        if self.supervisor.tick_ms == 0 {
            return invalid("supervisor.tick-ms", 0, "must be > 0");
        }
        check_policy("defaults", &self.defaults)?;
        self.jobs.validate()?;
        let mut seen = std::collections::HashSet::new();
        for s in &self.services {
            let n = &s.name;
            let scope = format!("service `{n}`");
            if n.is_empty()
                || n.len() > 32
                || !n
                    .bytes()
                    .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-')
            {
                return invalid(
                    format!("{scope}.name"),
                    format!("`{n}`"),
                    "must be 1..=32 of [a-z0-9-]",
                );
            }
            if !seen.insert(n.clone()) {
                return invalid(format!("{scope}.name"), format!("`{n}`"), "is used twice");
            }
            if s.instances == 0 {
                return invalid(format!("{scope}.instances"), 0, "must be >= 1");
            }
            if s.binary.as_os_str().is_empty() {
                return invalid(format!("{scope}.binary"), "\"\"", "must not be empty");
            }
            check_policy(&scope, &s.policy(&self.defaults))?;
        }
        Ok(())
    }

    /// The data directory (job store), resolved against this file's directory.
    pub fn data_dir(&self) -> Option<PathBuf> {
        self.data_dir.as_ref().map(|d| self.base_dir.join(d))
    }

    /// The cell file, resolved against this file's directory.
    pub fn cell_file(&self) -> Option<PathBuf> {
        self.cell.as_ref().map(|c| self.base_dir.join(c))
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
        let mut env: Vec<(String, String)> = self
            .cell_file()
            .map(|c| (crate::CELL_ENV.to_owned(), c.display().to_string()))
            .into_iter()
            .collect();
        if let Some(d) = self.data_dir() {
            env.push((DATA_DIR_ENV.to_owned(), d.display().to_string()));
        }
        env.extend(self.jobs.env());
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
                    env: env.clone(),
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::RestartPolicy;
    use pingrip_runtime::IceoryxSettings;

    #[test]
    fn the_production_deployment_parses() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../deploy/pingrip.toml");
        let cfg = DeployConfig::load(&path).unwrap();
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
        let cell = path.parent().unwrap().join("cell.toml");
        for s in &r {
            assert_eq!(
                s.env[0],
                (crate::CELL_ENV.to_owned(), cell.display().to_string()),
                "{} runs on deploy/cell.toml",
                s.name
            );
            assert!(
                s.env
                    .contains(&(crate::MAX_ATTEMPTS_ENV.to_owned(), "2".to_owned())),
                "{} is told the attempts: {:?}",
                s.name,
                s.env
            );
        }
        let ge = &r[0];
        assert!(
            ge.policy.memory_max_mib > 0,
            "grasp-enum has a memory limit"
        );
        assert!(ge.policy.nice > 0, "grasp-enum runs below the plan path");
        assert_eq!(r[2].policy.nice, 0, "path-search at normal priority");
    }

    #[test]
    fn a_bad_cell_file_is_an_error_at_load() {
        let dir = std::env::temp_dir().join(format!("pingrip-deploy-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("cell.toml"), "[gripper]\ngrid = 8\n").unwrap();
        std::fs::write(dir.join("pingrip.toml"), "cell = \"cell.toml\"\n").unwrap();
        let e = DeployConfig::load(&dir.join("pingrip.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("pingrip.toml") && e.contains("cell"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_production_iceoryx_config_loads() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../deploy/iceoryx2.toml");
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
        let e = DeployConfig::parse("[defaults]\nmax-restart = 3\n").unwrap_err();
        let m = e.to_string();
        assert!(m.contains("unknown field `max-restart`"), "{m}");
        assert!(m.contains("line 2"), "{m}");
    }

    #[test]
    fn invalid_values_name_the_service_and_field() {
        let e = DeployConfig::parse(
            "[[service]]\nname = \"x\"\nbinary = \"b\"\nheartbeat-deadline-ms = 100\nheartbeat-period-ms = 200\n",
        )
        .unwrap_err();
        assert!(
            e.to_string()
                .contains("service `x`.heartbeat-deadline-ms = 100: must exceed"),
            "{e}"
        );
        let e = DeployConfig::parse("[[service]]\nname = \"x\"\nbinary = \"b\"\ninstances = 0\n")
            .unwrap_err();
        assert!(
            e.to_string()
                .contains("service `x`.instances = 0: must be >= 1"),
            "{e}"
        );
        let e = DeployConfig::parse("[defaults]\nrestart = \"sometimes\"\n").unwrap_err();
        assert!(e.to_string().contains("sometimes"), "{e}");
    }

    #[test]
    fn jobs_and_limits_parse_and_bad_ones_are_named() {
        let c = DeployConfig::parse(
            "data-dir = \"store\"\n[jobs]\nmax-attempts = 3\nmax-seconds = 1.5\n\
             [[service]]\nname = \"a\"\nbinary = \"/bin/a\"\nmemory-max-mib = 64\nnice = 5\n",
        )
        .unwrap();
        let r = &c.resolved_services()[0];
        assert_eq!((r.policy.memory_max_mib, r.policy.nice), (64, 5));
        assert!(
            r.env
                .contains(&(crate::MAX_ATTEMPTS_ENV.to_owned(), "3".into()))
        );
        assert!(
            r.env
                .contains(&(crate::MAX_SECONDS_ENV.to_owned(), "1.5".into()))
        );
        assert!(r.env.contains(&(DATA_DIR_ENV.to_owned(), "store".into())));
        let e = DeployConfig::parse("[jobs]\nmax-attempts = 0\n").unwrap_err();
        assert!(
            e.to_string()
                .contains("jobs.max-attempts = 0: must be >= 1"),
            "{e}"
        );
        assert!(
            matches!(*e.problem, ConfigProblem::Invalid(ref v) if v.key == "jobs.max-attempts")
        );
        let e = DeployConfig::parse("[defaults]\nnice = 40\n").unwrap_err();
        assert!(
            e.to_string()
                .contains("defaults.nice = 40: must be in -20..=19"),
            "{e}"
        );
    }

    #[test]
    fn service_overrides_defaults() {
        let c = DeployConfig::parse(
            "[defaults]\nmax-restarts = 7\n[[service]]\nname = \"a\"\nbinary = \"/bin/a\"\nrestart = \"always\"\n",
        )
        .unwrap();
        let r = &c.resolved_services()[0];
        assert_eq!(r.policy.restart, RestartPolicy::Always);
        assert_eq!(r.policy.max_restarts, 7);
        assert_eq!(r.binary, PathBuf::from("/bin/a"));
    }
}
