//! Which gripper the actuator drives ([`DeviceSpec`]) and, for a motion controller
//! over Modbus TCP, the thread each step runs on ([`Controller`]): a controller runs in
//! real time and every request may wait for a timeout, so the service loop must not
//! block on it (it keeps heartbeating and answering while a step runs).

use std::fmt;
use std::net::SocketAddr;
use std::str::FromStr;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use pingrip_gripper::verify::on_branch;
use pingrip_gripper::{DeviceError, ExecuteError, GripperDevice, acquire, execute_step, holds};
use pingrip_gripper_modbus::{LinkSettings, ModbusGripper, emergency_stop_line};
use pingrip_planner::{Gripper, PinCommand, PlanStep};
use thiserror::Error;

use crate::device::{self, PlanError};
use crate::sim::SimGripper;

/// The `--device` option: the gripper the plans run on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DeviceSpec {
    /// `sim`: the simulated gripper in this process, holding the job's part.
    Simulated,
    /// `modbus://HOST:PORT`: a motion controller with the register map of
    /// `pingrip_gripper_modbus::registers`.
    Modbus(SocketAddr),
}

/// A `--device` value that names no device.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum DeviceSpecError {
    /// Neither `sim` nor `modbus://…`.
    #[error("{0:?}: expected `sim` or `modbus://HOST:PORT`")]
    Scheme(String),
    /// `modbus://` with something that is not `HOST:PORT`.
    #[error("{given:?}: not a socket address HOST:PORT ({why})")]
    Address {
        /// The whole value.
        given: String,
        /// What the address parser said.
        why: String,
    },
}

impl FromStr for DeviceSpec {
    type Err = DeviceSpecError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if s == "sim" {
            return Ok(DeviceSpec::Simulated);
        }
        let Some(addr) = s.strip_prefix("modbus://") else {
            return Err(DeviceSpecError::Scheme(s.to_owned()));
        };
        addr.parse()
            .map(DeviceSpec::Modbus)
            .map_err(|e: std::net::AddrParseError| DeviceSpecError::Address {
                given: s.to_owned(),
                why: e.to_string(),
            })
    }
}

impl fmt::Display for DeviceSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DeviceSpec::Simulated => f.write_str("sim"),
            DeviceSpec::Modbus(a) => write!(f, "modbus://{a}"),
        }
    }
}

/// Why a step on a controller did not complete.
#[derive(Debug, Error)]
pub enum StepFailure {
    /// The controller could not be reached (nothing moved in this step).
    #[error("cannot reach the controller at {addr}: {source}")]
    Connect {
        /// Its address.
        addr: SocketAddr,
        /// What the link said.
        source: DeviceError,
    },
    /// The step (or the acquisition of the first grasp) failed on the device.
    #[error(transparent)]
    Execute(#[from] ExecuteError),
    /// The thread running the step panicked; the device's state is unknown.
    #[error("the thread driving the device panicked")]
    Panicked,
}

/// What a step on a controller needs, moved to its thread.
#[derive(Debug, Clone)]
pub struct StepJob {
    /// Index of the step in its plan.
    pub index: usize,
    /// The step.
    pub step: PlanStep,
    /// The job's gripper.
    pub gripper: Gripper,
    /// The grasp to acquire first (pins, δ0) when the step is the first of a run: the
    /// device may hold the part elsewhere, or not at all.
    pub acquire: Option<(Vec<PinCommand>, f64)>,
    /// The step may already have ended on the device: the actuator was restarted while
    /// the controller ran it. When the device, once still, holds the step's end grasp,
    /// the step is not run again.
    pub maybe_done: bool,
    /// The state recorded before the step, kept when the device cannot be read after.
    pub before: SimGripper,
    /// Reset the device first (the first step after a resume from an emergency stop).
    pub reset: bool,
}

/// How a step on a controller ended.
#[derive(Debug)]
pub struct StepDone {
    /// The step's outcome.
    pub result: Result<(), StepFailure>,
    /// The device's state after it (pins, jaw, the part's pose: the device's where it
    /// reports one, else the planned pose after a completed step).
    pub state: Result<SimGripper, PlanError>,
}

/// A motion controller over Modbus TCP, connected on first use and kept connected
/// between plans (the client reconnects by itself after a dropped link).
#[derive(Debug)]
pub struct Controller {
    addr: SocketAddr,
    link: LinkSettings,
    /// The client, when no step thread holds it.
    device: Option<ModbusGripper>,
    /// The step under way.
    running: Option<JoinHandle<(Option<ModbusGripper>, StepDone)>>,
    /// A resume came after an emergency stop: the next step resets the device first.
    reset_pending: bool,
}

impl Controller {
    /// The controller at `addr`; nothing is connected yet.
    pub fn new(addr: SocketAddr, link: LinkSettings) -> Self {
        Controller {
            addr,
            link,
            device: None,
            running: None,
            reset_pending: false,
        }
    }

    /// Writes the controller's emergency-stop line over a connection of its own, so it
    /// takes effect at once, also while a step's thread holds the client.
    pub fn emergency_stop(&self) -> Result<(), DeviceError> {
        emergency_stop_line(self.addr, self.link.io_timeout)
    }

    /// The explicit resume: the next step resets the device before it moves.
    pub fn resume(&mut self) {
        self.reset_pending = true;
    }

    /// Starts `job` on a thread of its own: connects when not connected, acquires the
    /// first grasp when asked, executes the step, reads the state. Returns `false` when
    /// a step is already under way (the caller waits for it first).
    pub fn start(&mut self, mut job: StepJob) -> bool {
        if self.running.is_some() {
            return false;
        }
        job.reset |= std::mem::take(&mut self.reset_pending);
        let (addr, link, device) = (self.addr, self.link, self.device.take());
        self.running = Some(std::thread::spawn(move || {
            run_step(addr, link, device, job)
        }));
        true
    }

    /// The finished step, if the one under way has ended.
    pub fn finished(&mut self) -> Option<StepDone> {
        if !self.running.as_ref()?.is_finished() {
            return None;
        }
        let handle = self.running.take()?;
        match handle.join() {
            Ok((device, done)) => {
                self.device = device;
                Some(done)
            }
            Err(_) => {
                // The client is lost with the thread; the next step connects anew.
                Some(StepDone {
                    result: Err(StepFailure::Panicked),
                    state: Err(PlanError::Device(DeviceError::Link(
                        "the device thread panicked".into(),
                    ))),
                })
            }
        }
    }
}

/// The body of a step's thread.
fn run_step(
    addr: SocketAddr,
    link: LinkSettings,
    device: Option<ModbusGripper>,
    job: StepJob,
) -> (Option<ModbusGripper>, StepDone) {
    let mut dev = match device {
        Some(d) => d,
        None => match ModbusGripper::connect(addr, link) {
            Ok(d) => d,
            Err(source) => {
                let done = StepDone {
                    result: Err(StepFailure::Connect { addr, source }),
                    state: Ok(job.before),
                };
                return (None, done);
            }
        },
    };
    let g = &job.gripper;
    let reset = if job.reset {
        dev.reset().map_err(|source| ExecuteError::Device {
            step: job.index,
            phase: "reset",
            source,
        })
    } else {
        Ok(())
    };
    let result = reset
        .and_then(|()| ended_before(&mut dev, &job))
        .and_then(|ended| {
            if ended {
                return Ok(());
            }
            job.acquire.as_ref().map_or(Ok(false), |(pins, close)| {
                acquire(&mut dev, g, job.index, pins, *close)
            })?;
            execute_step(&mut dev, g, job.index, &job.step)
        })
        .map_err(StepFailure::from);
    let planned = job.step.pose_after;
    let pose = match dev.part_pose() {
        Ok(Some(p)) => on_branch(p, planned[2]),
        // A device that cannot tell: the plan's pose after a completed step.
        _ if result.is_ok() => planned,
        _ => job.before.pose,
    };
    let state = device::record(&mut dev, g.height_step, pose);
    (Some(dev), StepDone { result, state })
}

/// Whether `job`'s step already ended on the device (asked only when it may have, see
/// [`StepJob::maybe_done`]): waits until the motion under way, if any, has ended, then
/// looks whether the device holds the step's end grasp.
fn ended_before(dev: &mut ModbusGripper, job: &StepJob) -> Result<bool, ExecuteError> {
    if !job.maybe_done {
        return Ok(false);
    }
    let fail = |source| ExecuteError::Device {
        step: job.index,
        phase: "read state",
        source,
    };
    let g = &job.gripper;
    // No motion lasts longer than a full jaw stroke or a full pin stroke.
    let longest =
        (g.jaw_max / g.jaw_speed).max(f64::from(g.height_levels) * g.height_step / g.pin_speed);
    let deadline = Instant::now() + Duration::from_secs_f64(2.0 * longest + 1.0);
    let mut state = dev.state().map_err(fail)?;
    while state.moving && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(5));
        state = dev.state().map_err(fail)?;
    }
    Ok(!state.moving && holds(&state, g, &job.step.set, job.step.close_to))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn device_specs_parse_and_print_back() {
        for s in ["sim", "modbus://127.0.0.1:1502", "modbus://[::1]:502"] {
            assert_eq!(s.parse::<DeviceSpec>().unwrap().to_string(), s);
        }
        assert!(matches!(
            "modbus://localhost".parse::<DeviceSpec>(),
            Err(DeviceSpecError::Address { .. })
        ));
        assert_eq!(
            "tcp://1.2.3.4:5".parse::<DeviceSpec>(),
            Err(DeviceSpecError::Scheme("tcp://1.2.3.4:5".into()))
        );
    }
}
