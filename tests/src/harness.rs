//! Test harness: isolated iceoryx2 domains, process guards, polling, a ping client.
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::{Duration, Instant};

use anyhow::{Context as _, anyhow};
use iceoryx2::config::Config;
use iceoryx2::prelude::*;
use pingrip_runtime::signal_group;
use pingrip_runtime::{IceoryxSettings, Ipc, create_node, env, service_name, spin_then_wait};
use pingrip_wire::ChildStatus;
use pingrip_wire::services as names;

/// Polls `condition` every 20 ms until it yields a value or `deadline` passes (then
/// panics naming `what`). The deadline guards against hangs; it is not a timing assert.
pub fn poll_until<T>(
    deadline: Duration,
    what: &str,
    mut condition: impl FnMut() -> Option<T>,
) -> T {
    let start = Instant::now();
    loop {
        if let Some(v) = condition() {
            return v;
        }
        if start.elapsed() > deadline {
            panic!("timed out after {deadline:?} waiting for: {what}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Generous deadline for conditions in multi-process tests (2 shared cores).
pub const DEADLINE: Duration = Duration::from_secs(30);

/// A per-test iceoryx2 domain: unique prefix **and** root path (root + prefix ≈ 35
/// bytes, well below the unix socket path limit). Dropping it kills every process that
/// still runs in the domain (found by its `PINGRIP_IOX2_PREFIX` environment), removes
/// the domain's `/dev/shm` objects (including `global_mgmt`) and the test directory.
#[derive(Debug)]
pub struct TestDomain {
    /// iceoryx2 prefix, e.g. `t4711_3_`.
    pub prefix: String,
    /// Test directory (config files), `/tmp/pgt/<prefix>/`.
    pub dir: PathBuf,
    /// iceoryx2 root path, `<dir>iox/`.
    pub root: PathBuf,
    /// The iceoryx2 config of the domain.
    pub config: Config,
}

impl TestDomain {
    /// A fresh domain for the test `tag` (used in log lines only).
    pub fn new(tag: &str) -> Self {
        static N: AtomicU32 = AtomicU32::new(0);
        let prefix = format!(
            "t{}_{}_",
            std::process::id() % 100_000,
            N.fetch_add(1, Ordering::Relaxed)
        );
        let dir = PathBuf::from(format!("/tmp/pgt/{prefix}/"));
        let root = dir.join("iox/");
        std::fs::create_dir_all(&dir).expect("create the test directory");
        let config = Self::settings_of(&prefix, &root)
            .to_config()
            .expect("isolated iceoryx2 config");
        eprintln!(
            "[{tag}] iceoryx2 domain prefix={prefix} root={}",
            root.display()
        );
        Self {
            prefix,
            dir,
            root,
            config,
        }
    }

    fn settings_of(prefix: &str, root: &Path) -> IceoryxSettings {
        IceoryxSettings {
            config_file: None,
            prefix: Some(prefix.to_string()),
            root_path: Some(root.to_path_buf()),
            supervised: true,
        }
    }

    /// The settings a child gets for this domain.
    pub fn settings(&self) -> IceoryxSettings {
        Self::settings_of(&self.prefix, &self.root)
    }

    /// `/dev/shm` entries of this domain.
    pub fn shm_leftovers(&self) -> Vec<String> {
        std::fs::read_dir("/dev/shm")
            .map(|rd| {
                rd.filter_map(|e| e.ok())
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .filter(|n| n.starts_with(&self.prefix))
                    .collect()
            })
            .unwrap_or_default()
    }

    /// Files (not directories) under the root path.
    pub fn root_files(&self) -> Vec<PathBuf> {
        fn walk(p: &Path, out: &mut Vec<PathBuf>) {
            let Ok(rd) = std::fs::read_dir(p) else { return };
            for e in rd.flatten() {
                let path = e.path();
                if path.is_dir() {
                    walk(&path, out);
                } else {
                    out.push(path);
                }
            }
        }
        let mut v = Vec::new();
        walk(&self.root, &mut v);
        v
    }

    /// Pids of live processes whose environment puts them in this domain.
    pub fn domain_processes(&self) -> Vec<u32> {
        let needle = format!("{}={}", env::IOX2_PREFIX, self.prefix);
        let Ok(rd) = std::fs::read_dir("/proc") else {
            return Vec::new();
        };
        rd.flatten()
            .filter_map(|e| e.file_name().to_str()?.parse::<u32>().ok())
            .filter(|pid| {
                std::fs::read(format!("/proc/{pid}/environ"))
                    .map(|env| env.split(|b| *b == 0).any(|kv| kv == needle.as_bytes()))
                    .unwrap_or(false)
            })
            .filter(|pid| !is_zombie(*pid))
            .collect()
    }

    /// Writes a cell config for this domain with test-friendly defaults
    /// (`extra_defaults` are appended to `[defaults]`) and the given `[[service]]` tables.
    pub fn write_cell(&self, extra_defaults: &str, services: &[String]) -> PathBuf {
        let mut text = format!(
            "[iceoryx2]\nprefix = \"{}\"\nroot-path = \"{}\"\n\n[supervisor]\ntick-ms = 20\n\n\
             [defaults]\nrestart = \"on-failure\"\nmax-restarts = 3\nrestart-window-ms = 60000\n\
             backoff = {{ initial-ms = 20, max-ms = 200, factor = 2.0 }}\n\
             heartbeat-period-ms = 50\nheartbeat-deadline-ms = 1000\nstartup-timeout-ms = 10000\n\
             term-after-ms = 300\nstop-timeout-ms = 1500\n{extra_defaults}\n",
            self.prefix,
            self.root.display()
        );
        for s in services {
            text.push('\n');
            text.push_str(s);
        }
        let path = self.dir.join("cell.toml");
        std::fs::write(&path, text).expect("write the cell config");
        path
    }

    /// A `[[service]]` table for a fixture binary path.
    pub fn service(name: &str, binary: &str, extra: &str) -> String {
        format!("[[service]]\nname = \"{name}\"\nbinary = \"{binary}\"\ninstances = 1\n{extra}\n")
    }
}

fn is_zombie(pid: u32) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .map(|s| {
            s.rsplit(')')
                .next()
                .is_some_and(|rest| rest.trim_start().starts_with('Z'))
        })
        .unwrap_or(true)
}

impl Drop for TestDomain {
    fn drop(&mut self) {
        for pid in self.domain_processes() {
            signal_group(pid, libc::SIGKILL);
            // SAFETY: kill(2) on a single pid; no memory involved.
            #[allow(unsafe_code, reason = "kill(2) needs libc")]
            unsafe {
                libc::kill(pid as i32, libc::SIGKILL);
            }
        }
        // SAFETY: every process of this test's domain was killed just above.
        #[allow(unsafe_code, reason = "doc-hidden iceoryx2 cleanup of the test domain")]
        let _ = unsafe { iceoryx2::testing::remove_global_mgmt_segment::<Ipc>(&self.config) };
        for name in self.shm_leftovers() {
            let _ = std::fs::remove_file(Path::new("/dev/shm").join(name));
        }
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// A supervisor process (the `fixture-supervisor` binary) in its own process group.
/// Dropping it SIGKILLs that group (children live in their own groups; the
/// [`TestDomain`] guard gets those).
#[derive(Debug)]
pub struct SupervisorProcess {
    child: Option<Child>,
    /// Its pid (= process group id).
    pub pid: u32,
}

impl SupervisorProcess {
    /// Starts `<binary> --deploy <cell> run`; `binary` is
    /// `fixture!("fixture-supervisor")` (only integration tests see `CARGO_BIN_EXE_*`).
    /// Logs at `warn` unless `PINGRIP_TEST_LOG` sets a `RUST_LOG` filter.
    pub fn start(binary: &str, cell: &Path) -> Self {
        let log = std::env::var("PINGRIP_TEST_LOG").unwrap_or_else(|_| "warn".into());
        let child = Command::new(binary)
            .arg("--deploy")
            .arg(cell)
            .arg("run")
            .env("RUST_LOG", log)
            .stdin(Stdio::null())
            .process_group(0)
            .spawn()
            .expect("spawn fixture-supervisor");
        let pid = child.id();
        Self {
            child: Some(child),
            pid,
        }
    }

    /// Sends `sig` to the supervisor process only.
    pub fn signal(&self, sig: i32) {
        // SAFETY: kill(2) on a single pid; no memory involved.
        #[allow(unsafe_code, reason = "kill(2) needs libc")]
        unsafe {
            libc::kill(self.pid as i32, sig);
        }
    }

    /// The exit status once it exited.
    pub fn try_wait(&mut self) -> Option<ExitStatus> {
        self.child.as_mut()?.try_wait().ok().flatten()
    }
}

impl Drop for SupervisorProcess {
    fn drop(&mut self) {
        if let Some(mut c) = self.child.take() {
            if c.try_wait().ok().flatten().is_none() {
                signal_group(self.pid, libc::SIGKILL);
            }
            let _ = c.wait();
        }
    }
}

/// Path of a fixture binary of this crate (use it in integration tests only).
#[macro_export]
macro_rules! fixture {
    ($name:literal) => {
        env!(concat!("CARGO_BIN_EXE_", $name))
    };
}

/// Sends `value` to the echo service `service` and waits up to `timeout` for the answer.
pub fn ping(cfg: &Config, service: &str, value: u64, timeout: Duration) -> anyhow::Result<u64> {
    static N: AtomicU32 = AtomicU32::new(0);
    let node = create_node(
        &format!(
            "ping-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ),
        cfg,
    )?;
    let name = service_name(service)?;
    let svc = node
        .service_builder(&name)
        .request_response::<u64, u64>()
        .open()
        .map_err(|e| anyhow!("open {service}: {e:?}"))?;
    let ev = node
        .service_builder(&name)
        .event()
        .open()
        .map_err(|e| anyhow!("open event {service}: {e:?}"))?;
    let wake = ev
        .listener_builder()
        .create()
        .map_err(|e| anyhow!("listener: {e:?}"))?;
    let notifier = ev
        .notifier_builder()
        .default_event_id(EventId::new(names::EVENT_DATA))
        .create()
        .map_err(|e| anyhow!("notifier: {e:?}"))?;
    let client = svc
        .client_builder()
        .create()
        .map_err(|e| anyhow!("client: {e:?}"))?;
    let pending = client
        .send_copy(value)
        .map_err(|e| anyhow!("send: {e:?}"))?;
    notifier.notify().map_err(|e| anyhow!("notify: {e:?}"))?;
    let reply = spin_then_wait(
        Duration::from_micros(50),
        timeout,
        Some(&wake),
        || match pending.receive().map_err(|e| anyhow!("receive: {e:?}"))? {
            Some(r) => Ok::<_, anyhow::Error>(Some(*r.payload())),
            None => Ok(None),
        },
    )?;
    reply.with_context(|| format!("no echo from {service} within {timeout:?}"))
}

/// Status of the supervisor of `cfg`'s domain, `None` while it does not answer.
pub fn status(cfg: &Config) -> Option<Vec<ChildStatus>> {
    pingrip_runtime::query_status(cfg, Duration::from_millis(500)).ok()
}

/// The status row of `name` instance 0.
pub fn row<'a>(table: &'a [ChildStatus], name: &str) -> Option<&'a ChildStatus> {
    table.iter().find(|s| s.name == name && s.instance == 0)
}

/// Whether a process with `pid` exists and is not a zombie.
pub fn process_alive(pid: u32) -> bool {
    Path::new(&format!("/proc/{pid}")).exists() && !is_zombie(pid)
}
