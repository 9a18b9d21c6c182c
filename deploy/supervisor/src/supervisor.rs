//! The supervision loop and the stop ladder.
use std::time::{Duration, Instant};

use iceoryx2::config::Config;
use iceoryx2::port::listener::Listener;
use iceoryx2::prelude::*;
use iceoryx2::waitset::WaitSetRunResult;
use pingrip_deployment::{ConfigError, ConfigProblem, DeployConfig, ResolvedService};
use pingrip_runtime::catalog::{self, Catalog};
use pingrip_runtime::{Ipc, RuntimeError, Shutdown, create_node, iox_err, remove_domain_leftovers};
use pingrip_wire::services as names;
use pingrip_wire::{ChildState, ChildStatus};
use tracing::{debug, error, info, info_span, warn};

use crate::cgroup::Cgroups;
use crate::child::Child;
use crate::jobs::JobTracker;
use crate::restart::Decision;
use crate::status::StatusServer;

/// How often the children's resident memory is read for the status table.
const MEMORY_EVERY: Duration = Duration::from_millis(250);

/// Why the supervisor could not run.
#[derive(Debug, thiserror::Error)]
pub enum SupervisorError {
    /// The configuration is invalid (file and field named).
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// iceoryx2 setup failed.
    #[error(transparent)]
    Runtime(#[from] RuntimeError),
}

/// Runs the cell until `shutdown` (SIGTERM/SIGINT with [`Shutdown::with_signals`]):
/// creates every service up front (QoS owner), spawns and watches the children, then
/// stops them by the ladder and removes the domain's iceoryx2 leftovers.
/// Returns the final status table.
///
/// **Stop ladder**, per child: t=0 stop event on `pingrip/stop`; t=`term-after-ms`
/// SIGTERM to its process group; t=`stop-timeout-ms` SIGKILL to its process group.
/// Then dead nodes are cleaned, the supervisor's own ports/services/node are dropped,
/// and the per-prefix `global_mgmt` segment plus the empty root directories are removed
/// (only if no other node of the domain is alive).
pub fn run(cell: &DeployConfig, shutdown: &Shutdown) -> Result<Vec<ChildStatus>, SupervisorError> {
    let services = cell.resolved_services();
    for s in &services {
        if !s.binary.is_file() {
            return Err(ConfigError {
                path: cell.path.clone(),
                problem: Box::new(ConfigProblem::MissingBinary {
                    service: s.name.clone(),
                    binary: s.binary.clone(),
                }),
            }
            .into());
        }
    }
    let settings = cell.iceoryx_settings();
    let iox = settings.to_config().map_err(|e| ConfigError {
        path: cell.path.clone(),
        problem: Box::new(ConfigProblem::Iceoryx(e)),
    })?;
    let span = info_span!("supervisor", prefix = %cell.iceoryx2.prefix);
    let _entered = span.enter();

    let result = supervise(cell, &services, &iox, shutdown);
    match remove_domain_leftovers(&iox) {
        Ok(true) => info!("iceoryx2 domain removed"),
        Ok(false) => warn!("other nodes are alive in the iceoryx2 domain; leaving it in place"),
        Err(e) => warn!(error = %e, "removing the iceoryx2 domain failed"),
    }
    result
}

fn cleanup_dead_nodes(node: &Node<Ipc>) {
    let c = node.try_cleanup_dead_nodes();
    if c.cleanups > 0 {
        debug!(cleanups = c.cleanups, "cleaned up dead nodes");
    }
    if c.failed_cleanups > 0 {
        warn!(
            failed = c.failed_cleanups,
            "some dead nodes could not be cleaned up"
        );
    }
}

fn supervise(
    cell: &DeployConfig,
    services: &[ResolvedService],
    iox: &Config,
    shutdown: &Shutdown,
) -> Result<Vec<ChildStatus>, SupervisorError> {
    let node = create_node("pingrip-supervisor", iox)?;
    cleanup_dead_nodes(&node);
    let catalog = Catalog::open_or_create(&node)?;
    let settings = cell.iceoryx_settings();

    let mut children = Vec::new();
    let mut hb_services = Vec::new();
    for (si, svc) in services.iter().enumerate() {
        for i in 0..svc.instances {
            children.push(Child::new(si, svc, i, &settings));
            hb_services.push(catalog::heartbeat(
                &node,
                &svc.name,
                i,
                Some(svc.policy.heartbeat_deadline()),
            )?);
        }
    }
    let mut hb_listeners: Vec<Listener<Ipc>> = Vec::new();
    for (c, s) in children.iter().zip(&hb_services) {
        hb_listeners.push(
            s.listener_builder()
                .create()
                .map_err(iox_err(format!("heartbeat listener of {}", c.label())))?,
        );
    }
    let stop_notifier = catalog::event(&node, names::STOP)?
        .notifier_builder()
        .default_event_id(EventId::new(names::EVENT_STOP))
        .create()
        .map_err(iox_err("create stop notifier"))?;
    let status = StatusServer::create(&node, &catalog.status, children.len())?;
    let tracker = JobTracker::create(&node)?;
    let mut memory_read = Instant::now();

    let waitset = WaitSetBuilder::new()
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<Ipc>()
        .map_err(iox_err("create waitset"))?;
    let mut guards = Vec::new();
    for (c, l) in children.iter().zip(&hb_listeners) {
        let deadline = services[c.service].policy.heartbeat_deadline();
        guards.push(
            waitset
                .attach_deadline(l, deadline)
                .map_err(iox_err(format!("attach heartbeat of {}", c.label())))?,
        );
    }
    let _status_guard = waitset
        .attach_notification(&status.wake)
        .map_err(iox_err("attach status listener"))?;
    let tick = Duration::from_millis(cell.supervisor.tick_ms);
    let _tick_guard = waitset
        .attach_interval(tick)
        .map_err(iox_err("attach tick"))?;

    let cgroups = memory_cgroups(cell);
    let cg = cgroups.as_ref();
    info!(
        children = children.len(),
        memory_cgroups = cg.is_some(),
        "starting the cell"
    );
    let start = Instant::now();
    for c in &mut children {
        spawn(c, &services[c.service], start, cg);
    }

    while !shutdown.is_requested() {
        match waitset.wait_and_process_once_with_timeout(|_| CallbackProgression::Continue, tick) {
            Ok(WaitSetRunResult::Interrupt | WaitSetRunResult::TerminationRequest) => {
                debug!("wait interrupted by a signal")
            }
            Ok(_) => {}
            Err(e) => {
                error!(error = ?e, "waitset wait failed; retrying");
                std::thread::sleep(tick);
            }
        }
        let now = Instant::now();
        for (c, l) in children.iter_mut().zip(&hb_listeners) {
            let mut beat = false;
            if let Err(e) = l.try_wait(|ev| beat |= ev.id.as_value() == names::EVENT_HEARTBEAT) {
                warn!(child = %c.label(), error = ?e, "draining heartbeats failed");
            }
            if beat {
                c.heartbeat(now);
            }
        }
        // Before the exits: a child that died names the job it was on.
        tracker.update(&mut children);
        if now.duration_since(memory_read) >= MEMORY_EVERY {
            memory_read = now;
            children.iter_mut().for_each(Child::refresh_memory);
        }
        let mut exited = false;
        for c in &mut children {
            if let Some(exit) = c.try_reap(now, cg) {
                exited = true;
                decide(c, &services[c.service], exit, now);
            }
        }
        if exited {
            cleanup_dead_nodes(&node);
        }
        for c in &mut children {
            let p = &services[c.service].policy;
            c.kill_if_hung(now, p.heartbeat_deadline(), p.startup_timeout());
        }
        for (c, l) in children.iter_mut().zip(&hb_listeners) {
            if c.status.state == ChildState::Backoff && c.restart_at.is_some_and(|t| t <= now) {
                let _ = l.try_wait(|_| {});
                c.status.restarts += 1;
                spawn(c, &services[c.service], now, cg);
            }
        }
        status.serve(&snapshot(&children, now));
    }

    info!(signal = ?shutdown.signal(), "stopping the cell");
    drop(guards);
    stop_all(&mut children, services, &stop_notifier, &status);
    cleanup_dead_nodes(&node);
    let table = snapshot(&children, Instant::now());
    info!("all children stopped");
    Ok(table)
}

fn snapshot(children: &[Child], now: Instant) -> Vec<ChildStatus> {
    children.iter().map(|c| c.snapshot(now)).collect()
}

/// The per-child memory cgroups, if the deployment asks for them and they can be set
/// up here (else the children's memory limits are `RLIMIT_AS`).
fn memory_cgroups(cell: &DeployConfig) -> Option<Cgroups> {
    if !cell.supervisor.memory_cgroups {
        return None;
    }
    let own = std::fs::read_to_string("/proc/self/cgroup").unwrap_or_default();
    match Cgroups::setup(std::path::Path::new("/sys/fs/cgroup"), &own) {
        Ok(cg) => Some(cg),
        Err(why) => {
            warn!(
                why = %why,
                "per-child memory cgroups unavailable; the limits are RLIMIT_AS"
            );
            None
        }
    }
}

fn spawn(c: &mut Child, svc: &ResolvedService, now: Instant, cgroups: Option<&Cgroups>) {
    if let Err(e) = c.spawn(svc, cgroups) {
        error!(child = %c.label(), binary = %svc.binary.display(), error = %e, "spawn failed");
        let exit = c.spawn_failed();
        decide(c, svc, exit, now);
    }
}

fn decide(c: &mut Child, svc: &ResolvedService, exit: crate::child::Exit, now: Instant) {
    let p = &svc.policy;
    match c.tracker.on_exit(now, exit.failed, exit.ran_for, p) {
        Decision::Restart(delay) => {
            info!(child = %c.label(), delay_ms = delay.as_millis() as u64, "restart scheduled");
            c.status.state = ChildState::Backoff;
            c.restart_at = Some(now + delay);
        }
        Decision::Stay => {
            c.status.state = ChildState::Stopped;
        }
        Decision::GiveUp => {
            error!(child = %c.label(), max_restarts = p.max_restarts, window_ms = p.restart_window_ms,
                   "crash loop: too many restarts within the window; giving up on this child");
            c.status.state = ChildState::GaveUp;
        }
    }
}

fn stop_all(
    children: &mut [Child],
    services: &[ResolvedService],
    stop_notifier: &iceoryx2::port::notifier::Notifier<Ipc>,
    status: &StatusServer,
) {
    let began = Instant::now();
    for c in children.iter_mut() {
        c.begin_stop(began);
    }
    if let Err(e) = stop_notifier.notify() {
        warn!(error = ?e, "stop event notify failed; the ladder goes on with signals");
    }
    let longest = services
        .iter()
        .map(|s| s.policy.stop_timeout())
        .max()
        .unwrap_or_default();
    loop {
        let now = Instant::now();
        for c in children.iter_mut() {
            if c.try_reap(now, None).is_some() && c.status.state != ChildState::GaveUp {
                c.status.state = ChildState::Stopped;
            }
        }
        if !children.iter().any(Child::is_running) {
            break;
        }
        for c in children.iter_mut() {
            let p = &services[c.service].policy;
            c.advance_stop(now, p.term_after(), p.stop_timeout());
        }
        if now.duration_since(began) > longest + Duration::from_secs(5) {
            error!("children survive SIGKILL; giving up waiting");
            for c in children.iter_mut() {
                c.kill_now();
            }
            break;
        }
        status.serve(&snapshot(children, now));
        std::thread::sleep(Duration::from_millis(10));
    }
}
