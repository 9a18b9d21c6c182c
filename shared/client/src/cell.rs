//! Starting and stopping a cell: the supervisor process in its own process group.
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use iceoryx2::config::Config;
use pingrip_deployment::DeployConfig;
use pingrip_runtime::signal_group;

use crate::error::{ClientError, ClientResult};

/// How to start a cell.
#[derive(Debug, Clone)]
pub struct CellOptions {
    /// The `pingrip-supervisor` binary.
    pub supervisor: PathBuf,
    /// The cell configuration (`deploy/pingrip.toml` format).
    pub config: PathBuf,
    /// Extra environment for the supervisor and (inherited) its children, e.g.
    /// `PINGRIP_DATA_DIR`.
    pub env: Vec<(String, String)>,
    /// `RUST_LOG` of the cell (`None`: inherit).
    pub log: Option<String>,
}

/// A running cell. Dropping it stops the cell ([`Cell::stop`]).
#[derive(Debug)]
pub struct Cell {
    child: Option<Child>,
    /// The cell configuration.
    pub config: DeployConfig,
    /// The iceoryx2 config of the cell's domain (what [`Client::connect`](crate::Client::connect) takes).
    pub iox: Config,
}

impl Cell {
    /// Validates the config and spawns `<supervisor> --deploy <config> run`.
    pub fn start(opts: &CellOptions) -> ClientResult<Self> {
        let config =
            DeployConfig::load(&opts.config).map_err(|e| ClientError::Cell(e.to_string()))?;
        let iox = config.iceoryx_settings().to_config()?;
        let mut cmd = Command::new(&opts.supervisor);
        cmd.arg("--deploy")
            .arg(&opts.config)
            .arg("run")
            .envs(opts.env.iter().map(|(k, v)| (k.as_str(), v.as_str())))
            .stdin(Stdio::null())
            .process_group(0);
        if let Some(log) = &opts.log {
            cmd.env("RUST_LOG", log);
        }
        let child = cmd
            .spawn()
            .map_err(|e| ClientError::Cell(format!("spawn {}: {e}", opts.supervisor.display())))?;
        Ok(Self {
            child: Some(child),
            config,
            iox,
        })
    }

    /// The supervisor's pid.
    pub fn pid(&self) -> Option<u32> {
        self.child.as_ref().map(Child::id)
    }

    /// Whether the supervisor still runs.
    pub fn is_running(&mut self) -> bool {
        self.child
            .as_mut()
            .is_some_and(|c| matches!(c.try_wait(), Ok(None)))
    }

    /// Stops the cell: SIGTERM to the supervisor (it runs the stop ladder on its
    /// children), SIGKILL to its group after `timeout`. Returns whether it exited
    /// by itself with success.
    pub fn stop_within(&mut self, timeout: Duration) -> bool {
        let Some(mut child) = self.child.take() else {
            return false;
        };
        if let Ok(pid) = i32::try_from(child.id()) {
            // SAFETY: kill(2) on a single pid; no memory involved.
            #[allow(unsafe_code, reason = "kill(2) needs libc")]
            unsafe {
                libc::kill(pid, libc::SIGTERM);
            }
        }
        let start = Instant::now();
        while start.elapsed() < timeout {
            if let Ok(Some(status)) = child.try_wait() {
                return status.success();
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        signal_group(child.id(), libc::SIGKILL);
        let _ = child.wait();
        false
    }

    /// [`Cell::stop_within`] 10 s.
    pub fn stop(&mut self) -> bool {
        self.stop_within(Duration::from_secs(10))
    }
}

impl Drop for Cell {
    fn drop(&mut self) {
        self.stop();
    }
}

/// The directory of the current executable (where `pingrip-supervisor` and the
/// service binaries are installed next to the CLI).
pub fn exe_dir() -> PathBuf {
    std::env::current_exe()
        .ok()
        .and_then(|p| p.parent().map(Path::to_path_buf))
        .unwrap_or_else(|| PathBuf::from("."))
}

/// Where a throwaway cell keeps its job store: `/dev/shm` (RAM, as the deployed cell's
/// `/run/pingrip`) when it exists, else the temporary directory. The store only has to
/// outlive the services' processes, and on disk its writes cost CPU that a 2-core cell
/// takes from the job itself.
pub fn scratch_root() -> PathBuf {
    let shm = Path::new("/dev/shm");
    if shm.is_dir() {
        shm.to_path_buf()
    } else {
        std::env::temp_dir()
    }
}
