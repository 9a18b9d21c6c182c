//! The service loop: setup, heartbeat, spin-then-block, graceful stop.
use std::time::{Duration, Instant};

use iceoryx2::port::listener::Listener;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::prelude::*;
use iceoryx2::waitset::WaitSetRunResult;
use pingrip_wire::services as names;
use tracing::{debug, error, info, info_span, warn};

use crate::{
    HandlerResult, Ipc, RuntimeError, ServiceConfig, Shutdown, Waker, catalog, create_node, iox_err,
};

/// What a [`Handler::poll`] call achieved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Work {
    /// Something was processed; poll again at once.
    Busy,
    /// Nothing to do; the loop spins until the budget is used, then blocks.
    Idle,
    /// Nothing to do now, but a background computation will finish without any event
    /// to wake the loop: block at most [`PENDING_POLL`] before polling again.
    Pending,
}

/// How long a loop whose handler reported [`Work::Pending`] blocks before it polls
/// again (a background result is picked up within this, not a heartbeat period).
pub const PENDING_POLL: Duration = Duration::from_millis(1);

/// Why [`run`] returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// SIGTERM or SIGINT (the number).
    Signal(i32),
    /// The supervisor's stop event on `pingrip/stop`.
    StopEvent,
    /// [`Shutdown::request`] in-process.
    Requested,
}

/// What a handler gets during [`Handler::setup`].
#[derive(Debug)]
pub struct Setup<'a> {
    node: &'a Node<Ipc>,
    config: &'a ServiceConfig,
    wake: Vec<(String, Listener<Ipc>)>,
    waker: &'a Waker,
}

impl<'a> Setup<'a> {
    /// The node; open ports with `catalog::*` and this node.
    pub fn node(&self) -> &'a Node<Ipc> {
        self.node
    }

    /// This instance's configuration.
    pub fn config(&self) -> &'a ServiceConfig {
        self.config
    }

    /// Wakes the loop whenever the event service `name` (the wake-up pair of a data
    /// service, e.g. [`names::PLAN`]) is notified.
    pub fn wake_on(&mut self, name: &str) -> Result<(), RuntimeError> {
        let listener = catalog::event(self.node, name)?
            .listener_builder()
            .create()
            .map_err(iox_err(format!("create wake-up listener on `{name}`")))?;
        self.wake.push((name.to_string(), listener));
        Ok(())
    }

    /// Wakes this loop from another thread (a background worker that finished), so
    /// the handler is polled at once.
    pub fn waker(&self) -> Waker {
        self.waker.clone()
    }

    /// A notifier on the event service `name` that sends
    /// [`EVENT_DATA`](names::EVENT_DATA): call `notify()` after each send on the data
    /// service of the same name so its receivers wake up.
    pub fn notifier(&self, name: &str) -> Result<Notifier<Ipc>, RuntimeError> {
        catalog::event(self.node, name)?
            .notifier_builder()
            .default_event_id(EventId::new(names::EVENT_DATA))
            .create()
            .map_err(iox_err(format!("create notifier on `{name}`")))
    }
}

/// What a handler gets on every [`Handler::poll`].
#[derive(Debug)]
pub struct Context<'a> {
    node: &'a Node<Ipc>,
    config: &'a ServiceConfig,
    started: Instant,
}

impl<'a> Context<'a> {
    /// The node.
    pub fn node(&self) -> &'a Node<Ipc> {
        self.node
    }

    /// This instance's configuration.
    pub fn config(&self) -> &'a ServiceConfig {
        self.config
    }

    /// Time since the loop started.
    pub fn uptime(&self) -> Duration {
        self.started.elapsed()
    }
}

/// A pingrip service: ports opened once, work done in non-blocking polls.
pub trait Handler: Sized {
    /// The service's own configuration, besides the runtime's [`ServiceConfig`]. A
    /// service binary parses it from its command line ([`service_main`] needs it to be
    /// `clap::Args`); tests build it in-process.
    type Config;

    /// Opens the ports (via [`catalog`] and `setup.node()`) and registers wake-ups
    /// with [`Setup::wake_on`]. An error ends [`run`] with [`RuntimeError::Setup`].
    fn setup(config: Self::Config, setup: &mut Setup<'_>) -> HandlerResult<Self>;

    /// Processes everything that is available **without blocking**. An error is logged
    /// with context and the service keeps serving.
    fn poll(&mut self, ctx: &Context<'_>) -> HandlerResult<Work>;

    /// Called once before the ports are dropped on a graceful stop.
    fn on_stop(&mut self, _ctx: &Context<'_>) {}
}

struct Heartbeat {
    notifier: Notifier<Ipc>,
    period: Duration,
    last: Instant,
    beats: u64,
    missed: u64,
}

impl Heartbeat {
    fn beat(&mut self) {
        self.last = Instant::now();
        self.beats += 1;
        match self.notifier.notify() {
            Ok(_) => {}
            // The first beat after a restart is "late" relative to the dead predecessor.
            Err(e) if self.beats == 1 => debug!(error = ?e, "first heartbeat reported an error"),
            // A late heartbeat is still delivered; say so once in a while.
            Err(e) => {
                self.missed += 1;
                if self.missed.is_power_of_two() {
                    warn!(error = ?e, missed = self.missed, "heartbeat notify reported an error");
                }
            }
        }
    }

    /// Beats if the period elapsed; returns whether it did.
    fn beat_if_due(&mut self) -> bool {
        let due = self.last.elapsed() >= self.period;
        if due {
            self.beat();
        }
        due
    }

    fn time_to_next(&self) -> Duration {
        self.period
            .saturating_sub(self.last.elapsed())
            .max(Duration::from_millis(1))
    }
}

/// Runs the service `H` with its own configuration `own` until a stop (signal, stop
/// event, or `shutdown.request()`).
///
/// Tests call this in a thread with [`Shutdown::new`]; `main` goes through
/// [`service_main`].
pub fn run<H: Handler>(
    config: &ServiceConfig,
    own: H::Config,
    shutdown: &Shutdown,
) -> Result<StopReason, RuntimeError> {
    config.validate()?;
    let span = info_span!("service", name = %config.name, instance = config.instance);
    let _entered = span.enter();

    let iox = config.iceoryx.to_config()?;
    let node_name = format!("{}-{}", config.name, config.instance);
    let node = create_node(&node_name, &iox)?;

    let hb_service = catalog::heartbeat(&node, &config.name, config.instance, None)?;
    let mut heartbeat = Heartbeat {
        notifier: hb_service
            .notifier_builder()
            .default_event_id(EventId::new(names::EVENT_HEARTBEAT))
            .create()
            .map_err(iox_err("create heartbeat notifier"))?,
        period: config.heartbeat_period,
        last: Instant::now(),
        beats: 0,
        missed: 0,
    };
    let stop_listener = catalog::event(&node, names::STOP)?
        .listener_builder()
        .create()
        .map_err(iox_err("create stop listener"))?;

    let waker = Waker::new().map_err(|e| RuntimeError::Setup(Box::new(e)))?;
    let mut setup = Setup {
        node: &node,
        config,
        wake: Vec::new(),
        waker: &waker,
    };
    let mut handler = H::setup(own, &mut setup).map_err(RuntimeError::Setup)?;
    let wake = setup.wake;
    let ctx = Context {
        node: &node,
        config,
        started: Instant::now(),
    };

    let waitset = WaitSetBuilder::new()
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<Ipc>()
        .map_err(iox_err("create waitset"))?;
    let _stop_guard = waitset
        .attach_notification(&stop_listener)
        .map_err(iox_err("attach stop listener"))?;
    let mut _wake_guards = Vec::with_capacity(wake.len());
    for (name, l) in &wake {
        _wake_guards.push(
            waitset
                .attach_notification(l)
                .map_err(iox_err(format!("attach wake-up `{name}`")))?,
        );
    }
    let _waker_guard = waitset
        .attach_notification(waker.attachment())
        .map_err(iox_err("attach the loop's waker"))?;
    let _tick = waitset
        .attach_interval(config.heartbeat_period)
        .map_err(iox_err("attach heartbeat interval"))?;

    info!(
        pid = std::process::id(),
        spin_us = config.spin_budget.as_micros() as u64,
        "serving"
    );
    heartbeat.beat();

    let mut stop_event = false;
    let reason = 'outer: loop {
        // Work phase: poll until idle for `spin_budget`.
        let mut last_work = Instant::now();
        let mut pending = false;
        loop {
            let busy = match handler.poll(&ctx) {
                Ok(Work::Busy) => true,
                Ok(Work::Idle) => false,
                Ok(Work::Pending) => {
                    pending = true;
                    false
                }
                Err(e) => {
                    error!(error = %e, "poll failed; still serving");
                    false
                }
            };
            // A handler that is busy for long still sees the stop event once per period.
            if heartbeat.beat_if_due() {
                stop_event |= drain_stop(&stop_listener);
            }
            if let Some(r) = stop_reason(shutdown, stop_event) {
                break 'outer r;
            }
            if busy {
                last_work = Instant::now();
            } else if last_work.elapsed() >= config.spin_budget {
                break;
            } else {
                core::hint::spin_loop();
            }
        }

        // Block phase: wake-ups, stop event, heartbeat tick, or a signal (EINTR).
        let result = waitset.wait_and_process_once_with_timeout(
            |_| CallbackProgression::Continue,
            if pending {
                heartbeat.time_to_next().min(PENDING_POLL)
            } else {
                heartbeat.time_to_next()
            },
        );
        match result {
            Ok(WaitSetRunResult::AllEventsHandled | WaitSetRunResult::StopRequest) => {}
            Ok(WaitSetRunResult::Interrupt | WaitSetRunResult::TerminationRequest) => {
                debug!("wait interrupted by a signal");
            }
            Err(e) => {
                error!(error = ?e, "waitset wait failed; retrying");
                std::thread::sleep(Duration::from_millis(10));
            }
        }
        stop_event |= drain_stop(&stop_listener);
        waker.drain();
        for (name, l) in &wake {
            if let Err(e) = l.try_wait(|_| {}) {
                warn!(error = ?e, wake = %name, "draining a wake-up listener failed");
            }
        }
        heartbeat.beat_if_due();
        if let Some(r) = stop_reason(shutdown, stop_event) {
            break r;
        }
    };

    info!(?reason, "stopping");
    handler.on_stop(&ctx);
    Ok(reason)
}

/// Drains the stop listener; returns whether a stop event was among the notifications.
fn drain_stop(listener: &Listener<Ipc>) -> bool {
    let mut stop = false;
    if let Err(e) = listener.try_wait(|ev| stop |= ev.id.as_value() == names::EVENT_STOP) {
        warn!(error = ?e, "draining the stop listener failed");
    }
    stop
}

fn stop_reason(shutdown: &Shutdown, stop_event: bool) -> Option<StopReason> {
    if let Some(sig) = shutdown.signal() {
        Some(StopReason::Signal(sig))
    } else if stop_event {
        Some(StopReason::StopEvent)
    } else if shutdown.is_requested() {
        Some(StopReason::Requested)
    } else {
        None
    }
}
