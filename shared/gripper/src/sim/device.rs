//! [`SimulatedGripper`]: the [`GripperDevice`] backed by the quasi-static simulation.
//! It keeps the part's pose, advances a simulated clock by each motion's duration
//! ([`Timing`]) and, with a time scale, also sleeps for it.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use pingrip_planner::Gripper;
use pingrip_planner::PinCommand;

use super::gaps::{Config, Contact, PinArray};
use super::motion::{MotionOutcome, MotionSettings, TracePoint, run_motion};
use super::scene::Scene;
use super::timing::Timing;
use crate::device::{DeviceState, GripperDevice, JawLimit, JawMove};
use crate::error::{DeviceError, Fault};

/// The control period (s of device time): in real time a motion runs one period at a
/// time and an emergency stop halts it at the end of the current one.
pub const CONTROL_PERIOD_S: f64 = 0.01;

/// Jaw position tolerance of the simulated device (mm).
pub const JAW_TOLERANCE_MM: f64 = 1e-6;

/// How far the simulated actuators miss their commands: the jaw and each pin really go
/// this much further than told, while the device reports the commanded positions (a
/// controller knows its actuators only through their own encoders).
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorError {
    /// Added to every jaw target (mm): positive, the jaw stops above it.
    pub jaw_mm: f64,
    /// Added to each extended pin's extension (mm), row-major; missing entries are 0.
    pub pin_mm: Vec<f64>,
    /// In-position window of the jaw (mm): a force-limited close that stalls within it
    /// of its target counts as arrived and reports the target.
    pub in_position_mm: f64,
}

impl Default for ActuatorError {
    /// Exact actuators and the device's own jaw tolerance.
    fn default() -> Self {
        ActuatorError {
            jaw_mm: 0.0,
            pin_mm: Vec::new(),
            in_position_mm: JAW_TOLERANCE_MM,
        }
    }
}

impl ActuatorError {
    /// Exact actuators and a jaw in-position window of `window_mm`, never tighter than
    /// the device's own tolerance.
    pub fn in_position(window_mm: f64) -> Self {
        ActuatorError {
            in_position_mm: window_mm.max(JAW_TOLERANCE_MM),
            ..ActuatorError::default()
        }
    }

    fn pin(&self, i: usize, h: i32) -> f64 {
        if h > 0 {
            self.pin_mm.get(i).copied().unwrap_or(0.0)
        } else {
            0.0
        }
    }
}

/// A simulated pin-array gripper with a part on its plate.
#[derive(Debug)]
pub struct SimulatedGripper {
    scene: Scene,
    gripper: Gripper,
    pins: PinArray,
    timing: Timing,
    settings: MotionSettings,
    config: Config,
    pose: [f64; 3],
    contacts: Vec<Contact>,
    fault: Option<Fault>,
    estop: Arc<AtomicBool>,
    clock: f64,
    errors: ActuatorError,
    /// Pin extensions as commanded (the config holds where the pins really are).
    commanded: Vec<f64>,
    /// The last jaw target when the jaw is in position at it.
    jaw_in_position: Option<f64>,
    trace: Vec<(usize, TracePoint)>,
    motions: usize,
}

impl SimulatedGripper {
    /// A gripper with every pin retracted, the jaw at `jaw_mm` and the part at `pose`.
    pub fn new(
        scene: Scene,
        gripper: &Gripper,
        timing: Timing,
        jaw_mm: f64,
        pose: [f64; 3],
    ) -> Self {
        let n = (gripper.grid * gripper.grid) as usize;
        SimulatedGripper {
            scene,
            pins: PinArray::of(gripper),
            gripper: gripper.clone(),
            timing,
            settings: MotionSettings::default(),
            config: Config {
                jaw: jaw_mm,
                ext: vec![0.0; n],
            },
            pose,
            contacts: Vec::new(),
            fault: None,
            estop: Arc::new(AtomicBool::new(false)),
            clock: 0.0,
            errors: ActuatorError::default(),
            commanded: vec![0.0; n],
            jaw_in_position: Some(jaw_mm),
            trace: Vec::new(),
            motions: 0,
        }
    }

    /// The motion's numerical parameters and the plate's friction (builder style).
    pub fn with_settings(mut self, settings: MotionSettings) -> Self {
        self.settings = settings;
        self
    }

    /// The actuators' errors from the next command on (builder style).
    pub fn with_errors(mut self, errors: ActuatorError) -> Self {
        self.errors = errors;
        self
    }

    /// Every increment of every motion since the last [`Self::take_trace`], with the
    /// motion's number (counted from 0 since the device was made), when
    /// [`MotionSettings::trace`] is set.
    pub fn take_trace(&mut self) -> Vec<(usize, TracePoint)> {
        std::mem::take(&mut self.trace)
    }

    /// Where the actuators really are.
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// Motions run so far.
    pub fn motions(&self) -> usize {
        self.motions
    }

    /// Puts pins at extensions (steps) at once, without simulating their motion: the
    /// state a plan starts from (the part already held by its first grasp).
    pub fn place_pins(&mut self, pins: &[PinCommand]) -> Result<(), DeviceError> {
        for p in pins {
            let i = self.index(p)?;
            self.commanded[i] = f64::from(p.h) * self.gripper.height_step;
            self.config.ext[i] = self.commanded[i] + self.errors.pin(i, p.h);
        }
        Ok(())
    }

    /// The part's pose (x mm, y mm, θ rad, gripper frame).
    pub fn pose(&self) -> [f64; 3] {
        self.pose
    }

    /// Moves the part to `pose` by hand, without a motion (the start of a simulation,
    /// or a disturbance in a test). The next motion settles it first.
    pub fn set_pose(&mut self, pose: [f64; 3]) {
        self.pose = pose;
    }

    /// The pins touching the part after the last motion.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    /// The scene the part lives in.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Simulated seconds of motion so far.
    pub fn clock(&self) -> f64 {
        self.clock
    }

    /// A handle that stops the device from another thread (the emergency stop button).
    pub fn estop_handle(&self) -> Arc<AtomicBool> {
        Arc::clone(&self.estop)
    }

    fn index(&self, p: &PinCommand) -> Result<usize, DeviceError> {
        let k = self.gripper.grid as i32;
        if !(0..k).contains(&p.q) || !(0..k).contains(&p.r) {
            return Err(DeviceError::InvalidCommand(format!(
                "pin ({}, {}) is off the {k}×{k} plate",
                p.q, p.r
            )));
        }
        if !(0..self.gripper.height_levels as i32).contains(&p.h) {
            return Err(DeviceError::InvalidCommand(format!(
                "pin ({}, {}) extension {} is outside 0..{}",
                p.q, p.r, p.h, self.gripper.height_levels
            )));
        }
        Ok((p.r * k + p.q) as usize)
    }

    /// The jaw as its encoder reports it: the target while in position, else where it
    /// is less the error it was commanded with.
    fn jaw_readback(&self) -> f64 {
        self.jaw_in_position
            .unwrap_or(self.config.jaw - self.errors.jaw_mm)
    }

    fn ready(&self) -> Result<(), DeviceError> {
        if self.estop.load(Ordering::SeqCst) {
            return Err(DeviceError::EmergencyStop);
        }
        match self.fault {
            Some(f) => Err(DeviceError::Faulted(f)),
            None => Ok(()),
        }
    }

    /// Runs a motion to `to` taking `seconds`, or the part of it that fits `timeout`.
    fn motion(
        &mut self,
        what: String,
        to: Config,
        seconds: f64,
        timeout: Duration,
    ) -> Result<MotionOutcome, DeviceError> {
        self.ready()?;
        let limit = timeout.as_secs_f64();
        let share = if seconds > limit {
            ((limit - self.timing.settle_s) / (seconds - self.timing.settle_s)).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let target = self.config.lerp(&to, share);
        let from = self.config.clone();
        let travel_s = (seconds - self.timing.settle_s).max(0.0);
        // In real time the motion runs one control period at a time, so that an
        // emergency stop from another thread halts it within a period.
        let periods = if self.timing.time_scale > 0.0 {
            ((travel_s * share) / CONTROL_PERIOD_S)
                .ceil()
                .clamp(1.0, 1e6) as usize
        } else {
            1
        };
        let estop = Arc::clone(&self.estop);
        let motion = self.motions;
        self.motions += 1;
        let mut done = 0.0;
        let mut out = None;
        for k in 1..=periods {
            let sub = from.lerp(&target, k as f64 / periods as f64);
            let o = run_motion(
                &self.scene,
                &self.pins,
                &self.config,
                &sub,
                self.pose,
                &self.settings,
                &|| estop.load(Ordering::SeqCst),
            );
            let step = o.progress / periods as f64;
            done += step * share;
            if self.timing.time_scale > 0.0 {
                let real = travel_s * share * step * self.timing.time_scale;
                std::thread::sleep(Duration::from_secs_f64(real));
            }
            self.config = o.config.clone();
            self.pose = o.pose;
            self.contacts = o.contacts.clone();
            self.trace.extend(o.trace.iter().map(|t| (motion, *t)));
            let stop = o.jam.is_some() || estop.load(Ordering::SeqCst);
            out = Some(o);
            if stop {
                break;
            }
        }
        let spent = travel_s * done + self.timing.settle_s;
        self.clock += spent;
        if self.timing.time_scale > 0.0 {
            std::thread::sleep(Duration::from_secs_f64(
                self.timing.settle_s * self.timing.time_scale,
            ));
        }
        let Some(out) = out else {
            return Err(DeviceError::InvalidCommand("an empty motion".into()));
        };
        if self.estop.load(Ordering::SeqCst) {
            self.fault = Some(Fault::EmergencyStop);
            return Err(DeviceError::EmergencyStop);
        }
        if let Some(jam) = out.jam {
            return Err(DeviceError::Jammed {
                what,
                progress: 100.0 * done,
                jaw_mm: out.config.jaw,
                why: jam.describe().to_owned(),
            });
        }
        if share < 1.0 {
            self.fault = Some(Fault::Timeout);
            return Err(DeviceError::Timeout {
                what,
                limit: timeout,
                needed: seconds,
            });
        }
        Ok(out)
    }
}

impl GripperDevice for SimulatedGripper {
    fn home(&mut self, timeout: Duration) -> Result<(), DeviceError> {
        let n = self.config.ext.len();
        let all: Vec<PinCommand> = (0..n)
            .map(|i| {
                let (q, r) = self.pins.cell(i);
                PinCommand { q, r, h: 0 }
            })
            .collect();
        self.set_pins(&all, timeout)?;
        let max = self.gripper.jaw_max;
        self.move_jaw(max, self.timing.jaw_speed, JawLimit::Position, timeout)
            .map(|_| ())
    }

    fn set_pins(&mut self, pins: &[PinCommand], timeout: Duration) -> Result<(), DeviceError> {
        let mut to = self.config.clone();
        for p in pins {
            let i = self.index(p)?;
            self.commanded[i] = f64::from(p.h) * self.gripper.height_step;
            to.ext[i] = self.commanded[i] + self.errors.pin(i, p.h);
        }
        let travel = self
            .config
            .ext
            .iter()
            .zip(&to.ext)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let seconds = self.timing.pins(travel);
        let what = format!("set {} pins", pins.len());
        match self.motion(what, to, seconds, timeout) {
            Err(e @ DeviceError::Jammed { .. }) => {
                self.fault = Some(Fault::Jam);
                Err(e)
            }
            other => other.map(|_| ()),
        }
    }

    fn move_jaw(
        &mut self,
        target_mm: f64,
        speed_mm_s: f64,
        limit: JawLimit,
        timeout: Duration,
    ) -> Result<JawMove, DeviceError> {
        let g = &self.gripper;
        if !(target_mm.is_finite()
            && target_mm >= g.jaw_min - 1e-9
            && target_mm <= g.jaw_max + 1e-9)
        {
            return Err(DeviceError::InvalidCommand(format!(
                "jaw target {target_mm} mm is outside [{}, {}] mm",
                g.jaw_min, g.jaw_max
            )));
        }
        if !(speed_mm_s.is_finite() && speed_mm_s > 0.0 && speed_mm_s <= self.timing.jaw_speed) {
            return Err(DeviceError::InvalidCommand(format!(
                "jaw speed {speed_mm_s} mm/s is outside (0, {}] mm/s",
                self.timing.jaw_speed
            )));
        }
        let actual = target_mm + self.errors.jaw_mm;
        let to = Config {
            jaw: actual,
            ext: self.config.ext.clone(),
        };
        let seconds = self
            .timing
            .jaw((actual - self.config.jaw).abs(), speed_mm_s);
        let what = format!("jaw to {target_mm:.3} mm");
        self.jaw_in_position = None;
        match (self.motion(what, to, seconds, timeout), limit) {
            (Ok(_), _) => {
                self.jaw_in_position = Some(target_mm);
                Ok(JawMove {
                    position_mm: target_mm,
                    reached: true,
                })
            }
            (Err(DeviceError::Jammed { .. }), JawLimit::Force(_)) => {
                let reached = (self.config.jaw - actual).abs() <= self.errors.in_position_mm;
                if reached {
                    self.jaw_in_position = Some(target_mm);
                }
                Ok(JawMove {
                    position_mm: self.jaw_readback(),
                    reached,
                })
            }
            (Err(e @ DeviceError::Jammed { .. }), JawLimit::Position) => {
                self.fault = Some(Fault::Jam);
                Err(e)
            }
            (Err(e), _) => Err(e),
        }
    }

    fn state(&mut self) -> Result<DeviceState, DeviceError> {
        Ok(DeviceState {
            grid: self.gripper.grid,
            pins_mm: self.commanded.clone(),
            jaw_mm: self.jaw_readback(),
            moving: false,
            fault: if self.estop.load(Ordering::SeqCst) {
                Some(Fault::EmergencyStop)
            } else {
                self.fault
            },
        })
    }

    fn emergency_stop(&mut self) -> Result<(), DeviceError> {
        self.estop.store(true, Ordering::SeqCst);
        self.fault = Some(Fault::EmergencyStop);
        Ok(())
    }

    fn reset(&mut self) -> Result<(), DeviceError> {
        self.estop.store(false, Ordering::SeqCst);
        self.fault = None;
        Ok(())
    }

    fn part_pose(&mut self) -> Result<Option<[f64; 3]>, DeviceError> {
        Ok(Some(self.pose))
    }
}
