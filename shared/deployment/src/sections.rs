//! The `[iceoryx2]` and `[supervisor]` sections, with their defaults.
use std::path::PathBuf;

use serde::Deserialize;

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
    /// Root path. Default `/run/pingrip/iceoryx2/` (the unit's runtime directory, shared
    /// with the CLI through the `pingrip` group). Keep `prefix + root-path` ≤ 60 bytes.
    #[serde(default = "default_root")]
    pub root_path: PathBuf,
}

fn default_prefix() -> String {
    "pingrip_".into()
}
fn default_root() -> PathBuf {
    "/run/pingrip/iceoryx2/".into()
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
    /// Put each child with a `memory-max-mib` in its own cgroup v2 with `memory.max`
    /// (needs the supervisor's cgroup delegated to it: the unit's `Delegate=yes`);
    /// where that fails, and by default, the limit is `RLIMIT_AS`.
    #[serde(default)]
    pub memory_cgroups: bool,
}

fn default_tick() -> u64 {
    100
}

impl Default for SupervisorSection {
    fn default() -> Self {
        Self {
            tick_ms: default_tick(),
            bin_dir: None,
            memory_cgroups: false,
        }
    }
}
