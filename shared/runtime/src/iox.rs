//! iceoryx2 configuration and node creation.
use iceoryx2::config::Config;
use iceoryx2::prelude::*;

use crate::config::IceoryxSettings;
use crate::{Ipc, RuntimeError, iox_err};

impl IceoryxSettings {
    /// Builds the iceoryx2 `Config`: the file if given (else the iceoryx2 defaults, never
    /// the global lookup), then the prefix/root overrides.
    pub fn to_config(&self) -> Result<Config, RuntimeError> {
        let mut cfg = match &self.config_file {
            Some(file) => {
                let path = FilePath::new(file.as_os_str().as_encoded_bytes()).map_err(|e| {
                    RuntimeError::Config(format!("{}: not a valid path ({e:?})", file.display()))
                })?;
                Config::from_file(&path).map_err(|e| {
                    RuntimeError::Config(format!(
                        "{}: cannot load iceoryx2 config ({e:?})",
                        file.display()
                    ))
                })?
            }
            None => Config::default(),
        };
        if let Some(prefix) = &self.prefix {
            cfg.global.prefix = FileName::new(prefix.as_bytes()).map_err(|e| {
                RuntimeError::Config(format!("iceoryx2 prefix `{prefix}` is invalid ({e:?})"))
            })?;
        }
        if let Some(root) = &self.root_path {
            let mut s = root.display().to_string();
            if !s.ends_with('/') {
                s.push('/');
            }
            let p = Path::new(s.as_bytes()).map_err(|e| {
                RuntimeError::Config(format!("iceoryx2 root path `{s}` is invalid ({e:?})"))
            })?;
            cfg.global.set_root_path(&p);
        }
        if self.supervised {
            cfg.global.node.cleanup_dead_nodes_on_creation = false;
            cfg.global.node.cleanup_dead_nodes_on_destruction = false;
            cfg.global.service.cleanup_dead_nodes_on_open = false;
        }
        Ok(cfg)
    }
}

/// Creates a node named `name` with the explicit `cfg` and iceoryx2's signal handling
/// disabled (pingrip installs its own handlers, see [`Shutdown`](crate::Shutdown)).
pub fn create_node(name: &str, cfg: &Config) -> Result<Node<Ipc>, RuntimeError> {
    let node_name = NodeName::new(name).map_err(iox_err(format!("node name `{name}`")))?;
    NodeBuilder::new()
        .name(&node_name)
        .config(cfg)
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<Ipc>()
        .map_err(iox_err(format!("create node `{name}`")))
}

/// Parses a service name constant.
pub fn service_name(name: &str) -> Result<ServiceName, RuntimeError> {
    ServiceName::new(name).map_err(iox_err(format!("service name `{name}`")))
}

/// Removes what an iceoryx2 domain (prefix + root path) leaves behind after its last
/// node is gone: the per-prefix `global_mgmt` shm segment and the empty `nodes/`,
/// `services/` and root directories. Does nothing while any node of the domain is alive.
/// Returns whether the domain was removed.
pub fn remove_domain_leftovers(cfg: &Config) -> Result<bool, RuntimeError> {
    let mut alive = 0usize;
    Node::<Ipc>::list(cfg, |state| {
        if !matches!(state, NodeState::Dead(_)) {
            alive += 1;
        }
        CallbackProgression::Continue
    })
    .map_err(iox_err("list nodes"))?;
    if alive > 0 {
        return Ok(false);
    }
    // SAFETY: no node of this domain is alive (checked just above), which is the
    // documented precondition of this doc-hidden iceoryx2 API.
    #[allow(unsafe_code, reason = "documented precondition checked above")]
    let removed = unsafe { iceoryx2::testing::remove_global_mgmt_segment::<Ipc>(cfg) };
    removed.map_err(iox_err("remove global_mgmt segment"))?;
    let root = std::path::PathBuf::from(cfg.global.root_path().to_string());
    for dir in [root.join("nodes"), root.join("services"), root.clone()] {
        // Only empty directories go; a shared root with other files stays.
        let _ = std::fs::remove_dir(&dir);
    }
    Ok(true)
}
