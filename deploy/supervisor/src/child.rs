//! One supervised child instance: spawn in its own process group, signal the group,
//! reap, and the bookkeeping behind its [`ChildStatus`].
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::process::{Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use pingrip_deployment::ResolvedService;
use pingrip_runtime::{IceoryxSettings, ServiceConfig, env, signal_group};
use pingrip_wire::{ChildState, ChildStatus, ExitKind};
use tracing::{info, warn};

use crate::cgroup::{CgroupError, Cgroups};
use crate::restart::RestartTracker;

/// A supervised child instance.
#[derive(Debug)]
pub struct Child {
    /// Index of its service in the resolved service list.
    pub service: usize,
    /// The child's service configuration (passed as environment).
    pub config: ServiceConfig,
    /// Status as reported.
    pub status: ChildStatus,
    process: Option<std::process::Child>,
    spawned_at: Option<Instant>,
    /// Last heartbeat of the current run.
    pub last_heartbeat: Option<Instant>,
    /// When a restart is due (state `Backoff`).
    pub restart_at: Option<Instant>,
    /// Crash-loop bookkeeping.
    pub tracker: RestartTracker,
    killed_as_hung: bool,
    /// The memory cgroup's OOM kills when the current run was spawned (cgroup mode).
    oom_kills_at_spawn: Option<u64>,
    /// The previous run was OOM-killed in its cgroup (told to the next run).
    killed_at_memory_limit: bool,
    /// Ladder: when the stop began, and which rungs were sent.
    stop_began: Option<Instant>,
    termed: bool,
    killed: bool,
}

/// How a run ended, as seen by the supervisor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Exit {
    /// Classification.
    pub kind: ExitKind,
    /// Code or signal.
    pub value: i32,
    /// Counts as a failure for `on-failure`.
    pub failed: bool,
    /// Duration of the run.
    pub ran_for: Duration,
}

impl Child {
    /// A pending child for instance `instance` of `svc`.
    pub fn new(
        service: usize,
        svc: &ResolvedService,
        instance: u32,
        iox: &IceoryxSettings,
    ) -> Self {
        let mut config = ServiceConfig::new(svc.name.clone());
        config.instance = instance;
        config.instance_count = svc.instances;
        config.iceoryx = iox.clone();
        config.heartbeat_period = svc.policy.heartbeat_period();
        config.spin_budget = Duration::from_micros(svc.policy.spin_budget_us);
        Self {
            service,
            status: ChildStatus::new(&svc.name, instance, svc.instances),
            config,
            process: None,
            spawned_at: None,
            last_heartbeat: None,
            restart_at: None,
            tracker: RestartTracker::new(),
            killed_as_hung: false,
            oom_kills_at_spawn: None,
            killed_at_memory_limit: false,
            stop_began: None,
            termed: false,
            killed: false,
        }
    }

    /// `name/instance`, for logs.
    pub fn label(&self) -> String {
        format!("{}/{}", self.config.name, self.config.instance)
    }

    /// Whether a process is running (not yet reaped).
    pub fn is_running(&self) -> bool {
        self.process.is_some()
    }

    /// The command line of this instance: the service's arguments, the runtime's
    /// `PINGRIP_*` environment, and the service's own (the cell file), in a new process
    /// group.
    fn command(&self, svc: &ResolvedService) -> Command {
        let mut cmd = Command::new(&svc.binary);
        cmd.args(&svc.args)
            .envs(self.config.to_env())
            .envs(svc.env.iter().map(|(k, v)| (k.as_str(), v.as_str())))
            .stdin(Stdio::null())
            .process_group(0);
        cmd
    }

    /// `name-instance`, the name of its memory cgroup.
    fn cgroup_name(&self) -> String {
        format!("{}-{}", self.config.name, self.config.instance)
    }

    /// Spawns the binary in a new process group, in its memory cgroup when `cgroups`
    /// are set up (else under `RLIMIT_AS`). On error the state is left to the caller
    /// (it is reported as a `SpawnFailed` exit).
    pub fn spawn(
        &mut self,
        svc: &ResolvedService,
        cgroups: Option<&Cgroups>,
    ) -> std::io::Result<()> {
        let mut cmd = self.command(svc);
        if std::mem::take(&mut self.killed_at_memory_limit) {
            cmd.env(env::PREVIOUS_EXIT, env::MEMORY_LIMIT);
        }
        // If the supervisor dies (crash, SIGKILL), its children die with it, so a
        // restarted supervisor never finds orphans holding the services.
        // SAFETY (pre_exec): only async-signal-safe calls (prctl, getppid, _exit)
        // between fork and exec.
        // SAFETY: `getpid` has no preconditions.
        #[allow(unsafe_code, reason = "getpid(2)")]
        let parent = unsafe { libc::getpid() };
        #[allow(unsafe_code, reason = "PR_SET_PDEATHSIG needs a pre_exec hook")]
        unsafe {
            cmd.pre_exec(move || {
                if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL as libc::c_ulong) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                if libc::getppid() != parent {
                    libc::_exit(1);
                }
                Ok(())
            });
        }
        // The service kind's resource limits, set in the child before exec: its nice
        // value (raising it needs no privilege) and its address-space limit
        // (RLIMIT_AS), past which an allocation is refused.
        let nice = svc.policy.nice;
        let memory = svc.policy.memory_max_mib.saturating_mul(1 << 20);
        // In cgroup mode the child moves itself into its cgroup ("0" written to its
        // cgroup.procs is the writer); if that fails it falls back to RLIMIT_AS.
        let procs = match cgroups.filter(|_| memory > 0) {
            Some(cg) => match cg.child(&self.cgroup_name(), memory).and_then(|p| {
                std::fs::OpenOptions::new()
                    .write(true)
                    .open(&p)
                    .map_err(|error| CgroupError::Io { path: p, error })
            }) {
                Ok(f) => {
                    self.oom_kills_at_spawn = Some(cg.oom_kills(&self.cgroup_name()));
                    Some(f)
                }
                Err(e) => {
                    warn!(child = %self.label(), error = %e, "no memory cgroup; using RLIMIT_AS");
                    None
                }
            },
            None => None,
        };
        let procs_fd = procs.as_ref().map(std::os::fd::AsRawFd::as_raw_fd);
        // SAFETY (pre_exec): write(2), setpriority(2) and setrlimit(2) are
        // async-signal-safe; `procs` outlives the spawn.
        #[allow(unsafe_code, reason = "setpriority/setrlimit need a pre_exec hook")]
        unsafe {
            cmd.pre_exec(move || {
                if nice != 0 && libc::setpriority(libc::PRIO_PROCESS, 0, nice) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                let in_cgroup =
                    procs_fd.is_some_and(|fd| libc::write(fd, b"0".as_ptr().cast(), 1) == 1);
                if memory > 0 && !in_cgroup {
                    let lim = libc::rlimit {
                        rlim_cur: memory as libc::rlim_t,
                        rlim_max: memory as libc::rlim_t,
                    };
                    if libc::setrlimit(libc::RLIMIT_AS, &lim) != 0 {
                        return Err(std::io::Error::last_os_error());
                    }
                }
                Ok(())
            });
        }
        let child = cmd.spawn();
        drop(procs);
        let child = child?;
        let pid = child.id();
        info!(child = %self.label(), pid, binary = %svc.binary.display(),
              nice, memory_max_mib = svc.policy.memory_max_mib, "spawned");
        self.status.memory_limit_kib = memory >> 10;
        self.process = Some(child);
        self.spawned_at = Some(Instant::now());
        self.last_heartbeat = None;
        self.killed_as_hung = false;
        self.restart_at = None;
        self.status.state = ChildState::Starting;
        self.status.pid = pid;
        Ok(())
    }

    /// Records a heartbeat (Starting → Running).
    pub fn heartbeat(&mut self, now: Instant) {
        if self.process.is_none() {
            return;
        }
        self.last_heartbeat = Some(now);
        if self.status.state == ChildState::Starting {
            info!(child = %self.label(), "running");
            self.status.state = ChildState::Running;
        }
    }

    /// SIGKILLs the group if the child was silent for longer than allowed
    /// (`startup` before the first heartbeat, `deadline` after). Returns whether it did.
    pub fn kill_if_hung(&mut self, now: Instant, deadline: Duration, startup: Duration) -> bool {
        if self.process.is_none() || self.stop_began.is_some() || self.killed_as_hung {
            return false;
        }
        let (since, limit) = match (self.last_heartbeat, self.spawned_at) {
            (Some(hb), _) => (hb, deadline),
            (None, Some(sp)) => (sp, startup),
            (None, None) => return false,
        };
        let silent = now.saturating_duration_since(since);
        if silent <= limit {
            return false;
        }
        warn!(child = %self.label(), pid = self.status.pid, silent_ms = silent.as_millis() as u64,
              job = self.status.job, "missed heartbeat deadline; killing the process group");
        signal_group(self.status.pid, libc::SIGKILL);
        self.killed_as_hung = true;
        true
    }

    /// Reaps the process if it exited (`cgroups`: to tell an OOM kill in its cgroup).
    pub fn try_reap(&mut self, now: Instant, cgroups: Option<&Cgroups>) -> Option<Exit> {
        let proc = self.process.as_mut()?;
        let status = match proc.try_wait() {
            Ok(Some(s)) => s,
            Ok(None) => return None,
            Err(e) => {
                warn!(child = %self.label(), error = %e, "try_wait failed");
                return None;
            }
        };
        let pgid = self.status.pid;
        self.process = None;
        // Leftover grandchildren in the child's group go with it.
        signal_group(pgid, libc::SIGKILL);
        let ran_for = self
            .spawned_at
            .map(|s| now.saturating_duration_since(s))
            .unwrap_or_default();
        let exit = self.classify(status, ran_for);
        self.status.pid = 0;
        if let (Some(at_spawn), Some(cg)) = (self.oom_kills_at_spawn.take(), cgroups) {
            self.killed_at_memory_limit = cg.oom_kills(&self.cgroup_name()) > at_spawn;
            if self.killed_at_memory_limit {
                warn!(child = %self.label(), job = self.status.job, "killed at its memory limit (cgroup)");
            }
        }
        self.status.rss_kib = 0;
        self.status.last_exit_job = self.status.job;
        self.status.job = 0;
        self.status.last_exit = exit.kind;
        self.status.last_exit_value = exit.value;
        self.spawned_at = None;
        info!(child = %self.label(), kind = ?exit.kind, value = exit.value,
              ran_ms = ran_for.as_millis() as u64, job = self.status.last_exit_job, "exited");
        Some(exit)
    }

    fn classify(&self, status: ExitStatus, ran_for: Duration) -> Exit {
        let stopping = self.stop_began.is_some();
        let (kind, value) = if self.killed_as_hung {
            (ExitKind::Hung, libc::SIGKILL)
        } else if let Some(code) = status.code() {
            (ExitKind::Code, code)
        } else {
            (ExitKind::Signal, status.signal().unwrap_or(0))
        };
        let clean = kind == ExitKind::Code && value == 0;
        let failed = !stopping && !clean;
        Exit {
            kind,
            value,
            failed,
            ran_for,
        }
    }

    /// Records a failed spawn as an exit.
    pub fn spawn_failed(&mut self) -> Exit {
        self.status.last_exit = ExitKind::SpawnFailed;
        self.status.last_exit_value = 0;
        self.status.pid = 0;
        Exit {
            kind: ExitKind::SpawnFailed,
            value: 0,
            failed: true,
            ran_for: Duration::ZERO,
        }
    }

    /// Starts the stop ladder for this child (the stop event is broadcast by the caller).
    pub fn begin_stop(&mut self, now: Instant) {
        self.restart_at = None;
        if self.process.is_some() {
            self.stop_began = Some(now);
            self.status.state = ChildState::Stopping;
        } else if self.status.state != ChildState::GaveUp {
            self.status.state = ChildState::Stopped;
        }
    }

    /// Advances the ladder: SIGTERM at `term_after`, SIGKILL at `stop_timeout`.
    pub fn advance_stop(&mut self, now: Instant, term_after: Duration, stop_timeout: Duration) {
        let (Some(began), true) = (self.stop_began, self.process.is_some()) else {
            return;
        };
        let elapsed = now.saturating_duration_since(began);
        if !self.termed && elapsed >= term_after {
            info!(child = %self.label(), pid = self.status.pid, "stop ladder: SIGTERM");
            signal_group(self.status.pid, libc::SIGTERM);
            self.termed = true;
        }
        if !self.killed && elapsed >= stop_timeout {
            warn!(child = %self.label(), pid = self.status.pid, "stop ladder: SIGKILL after the stop timeout");
            signal_group(self.status.pid, libc::SIGKILL);
            self.killed = true;
        }
    }

    /// Kills the group now (supervisor error path).
    pub fn kill_now(&mut self) {
        if self.process.is_some() {
            signal_group(self.status.pid, libc::SIGKILL);
        }
    }

    /// Reads the resident memory of the running process (`/proc/<pid>/statm`).
    pub fn refresh_memory(&mut self) {
        if self.process.is_none() {
            return;
        }
        self.status.rss_kib = resident_kib(self.status.pid).unwrap_or(0);
    }

    /// Status with the current uptime filled in.
    pub fn snapshot(&self, now: Instant) -> ChildStatus {
        let mut s = self.status;
        s.uptime_ms = self
            .spawned_at
            .map(|t| now.saturating_duration_since(t).as_millis() as u64)
            .unwrap_or(0);
        s
    }
}

/// Resident memory of `pid` (KiB), from `/proc/<pid>/statm`.
fn resident_kib(pid: u32) -> Option<u64> {
    let statm = std::fs::read_to_string(format!("/proc/{pid}/statm")).ok()?;
    let pages: u64 = statm.split_whitespace().nth(1)?.parse().ok()?;
    // SAFETY: sysconf(3) has no preconditions.
    #[allow(unsafe_code, reason = "sysconf(_SC_PAGESIZE)")]
    let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) };
    Some(pages * u64::try_from(page).ok()? / 1024)
}

#[cfg(test)]
mod tests {
    use std::ffi::OsStr;
    use std::path::Path;

    use pingrip_deployment::{CELL_ENV, DeployConfig, load_gripper};

    use super::*;

    #[test]
    fn resident_memory_of_this_process_is_read() {
        let kib = resident_kib(std::process::id()).expect("statm");
        assert!(kib > 100, "{kib} KiB");
        assert_eq!(resident_kib(u32::MAX), None);
    }

    #[test]
    fn every_child_runs_on_the_deployments_cell_file() {
        let dir = std::env::temp_dir().join(format!("pingrip-child-cell-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let cell =
            std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../cell.toml"))
                .unwrap()
                .replace("jaw-max = 120.0", "jaw-max = 55.0");
        std::fs::write(dir.join("narrow.toml"), cell).unwrap();
        std::fs::write(
            dir.join("pingrip.toml"),
            "cell = \"narrow.toml\"\n[[service]]\nname = \"actuator\"\nbinary = \"/bin/true\"\n",
        )
        .unwrap();
        let deploy = DeployConfig::load(&dir.join("pingrip.toml")).unwrap();
        let svc = &deploy.resolved_services()[0];
        let child = Child::new(0, svc, 0, &deploy.iceoryx_settings());
        let cmd = child.command(svc);
        let named = cmd
            .get_envs()
            .find(|(k, _)| *k == OsStr::new(CELL_ENV))
            .and_then(|(_, v)| v)
            .map(Path::new)
            .expect("the child is given the cell file");
        // What the actuator does with `$PINGRIP_CELL` (no `--cell`): this gripper.
        assert_eq!(load_gripper(Some(named)).unwrap().jaw_max, 55.0);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
