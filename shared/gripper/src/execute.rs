//! Executing plan steps through a [`GripperDevice`]: every step checked against the
//! cell before anything moves, then per step open to δ*′, retract the old pins, set the
//! new ones, close to δ′0 force-limited, and confirm that the jaw got there. When δ*′
//! lies below the current jaw (δ*′ of the new grasp under δ0 of the old one) the old
//! pins retract before the jaw moves: lowering the jaw onto a part they still hold
//! would jam. A jaw that stops early is a jam: execution stops there and the part stays
//! held.

use std::time::Duration;

use pingrip_planner::Gripper;
use pingrip_planner::{LimitError, PinCommand, Plan, PlanStep, check_limits};
use thiserror::Error;

use crate::device::{DeviceState, GripperDevice, JawLimit};
use crate::error::DeviceError;

/// Force limit of the closing jaw (N). The simulator stops where the part blocks it
/// whatever the value; a real controller limits its motor current to it.
pub const CLOSE_FORCE_N: f64 = 50.0;

/// Slack on every motion's timeout: twice the planned time plus this (s).
pub const TIMEOUT_SLACK_S: f64 = 1.0;

/// Where the jaw must end for a step to count as done (mm).
pub const JAW_CONFIRM_MM: f64 = 1e-3;

/// Why a plan or step was not executed to the end.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ExecuteError {
    /// The plan breaks the cell's limits; nothing moved.
    #[error("plan refused, nothing moved: {0}")]
    Limits(#[from] LimitError),
    /// A step retracts a pin that is off the plate; nothing moved.
    #[error("plan refused, nothing moved: step {step}: retracted pin ({q}, {r}) is off the plate")]
    Retract {
        /// Step index.
        step: usize,
        /// Column.
        q: i32,
        /// Row.
        r: i32,
    },
    /// The device failed in a step.
    #[error("step {step} ({phase}): {source}")]
    Device {
        /// Step index.
        step: usize,
        /// What the step was doing.
        phase: &'static str,
        /// The device's error.
        source: DeviceError,
    },
    /// The closing jaw stopped before δ′0: the part jammed. The device holds it there.
    #[error(
        "step {step}: jam: the jaw stopped at {stopped_mm:.4} mm, short of {target_mm:.4} mm; holding"
    )]
    Jam {
        /// Step index.
        step: usize,
        /// Where the jaw stopped (mm).
        stopped_mm: f64,
        /// δ′0 (mm).
        target_mm: f64,
    },
}

/// Checks every step of `plan` against the cell: jaw range, plate, extension range (the
/// planner's `check_limits`) and the retracted pins on the plate.
pub fn check_plan(plan: &Plan, gripper: &Gripper) -> Result<(), ExecuteError> {
    check_limits(plan, gripper)?;
    let k = gripper.grid as i32;
    for (i, s) in plan.steps.iter().enumerate() {
        if let Some([q, r]) = s
            .retract
            .iter()
            .find(|[q, r]| !(0..k).contains(q) || !(0..k).contains(r))
        {
            return Err(ExecuteError::Retract {
                step: i,
                q: *q,
                r: *r,
            });
        }
    }
    Ok(())
}

fn timeout(seconds: f64) -> Duration {
    Duration::from_secs_f64(2.0 * seconds.max(0.0) + TIMEOUT_SLACK_S)
}

/// Executes step `index` (already checked) on `device`.
pub fn execute_step(
    device: &mut dyn GripperDevice,
    gripper: &Gripper,
    index: usize,
    step: &PlanStep,
) -> Result<(), ExecuteError> {
    let fail = |phase| {
        move |source| ExecuteError::Device {
            step: index,
            phase,
            source,
        }
    };
    let state = device.state().map_err(fail("read state"))?;
    let speed = gripper.jaw_speed;
    let jaw_time = |from: f64, to: f64| (to - from).abs() / speed;
    let pin_time = |h: f64| h / gripper.pin_speed;
    let open_time = timeout(jaw_time(state.jaw_mm, step.open_to));
    let open = |device: &mut dyn GripperDevice| {
        device
            .move_jaw(step.open_to, speed, JawLimit::Position, open_time)
            .map(|_| ())
            .map_err(fail("open"))
    };
    let retract: Vec<PinCommand> = step
        .retract
        .iter()
        .map(|&[q, r]| PinCommand { q, r, h: 0 })
        .collect();
    let longest = retract
        .iter()
        .filter_map(|p| state.pin_mm(p.q, p.r))
        .fold(0.0, f64::max);
    let retract = |device: &mut dyn GripperDevice| {
        device
            .set_pins(&retract, timeout(pin_time(longest)))
            .map_err(fail("retract"))
    };
    // δ*′ of the new grasp can lie below δ0 of the old one; the jaw cannot move down
    // on a part the old pins still hold, so then the pins go first.
    if step.open_to >= state.jaw_mm {
        open(device)?;
        retract(device)?;
    } else {
        retract(device)?;
        open(device)?;
    }
    let longest = step
        .set
        .iter()
        .map(|p| f64::from(p.h) * gripper.height_step)
        .fold(0.0, f64::max);
    device
        .set_pins(&step.set, timeout(pin_time(longest)))
        .map_err(fail("set"))?;
    let close = device
        .move_jaw(
            step.close_to,
            speed,
            JawLimit::Force(CLOSE_FORCE_N),
            timeout(jaw_time(step.open_to, step.close_to)),
        )
        .map_err(fail("close"))?;
    let confirmed = device.state().map_err(fail("confirm"))?.jaw_mm;
    if !close.reached || (confirmed - step.close_to).abs() > JAW_CONFIRM_MM {
        return Err(ExecuteError::Jam {
            step: index,
            stopped_mm: confirmed,
            target_mm: step.close_to,
        });
    }
    Ok(())
}

/// Whether `state` holds exactly `pins` (every other pin retracted) with the jaw at
/// `close_mm`: the device holds the part in that grasp.
pub fn holds(state: &DeviceState, gripper: &Gripper, pins: &[PinCommand], close_mm: f64) -> bool {
    let k = state.grid as i32;
    let mut want = vec![0.0; state.pins_mm.len()];
    for p in pins {
        if !(0..k).contains(&p.q) || !(0..k).contains(&p.r) {
            return false;
        }
        want[(p.r * k + p.q) as usize] = f64::from(p.h) * gripper.height_step;
    }
    want.len() == state.pins_mm.len()
        && want
            .iter()
            .zip(&state.pins_mm)
            .all(|(a, b)| (a - b).abs() <= JAW_CONFIRM_MM)
        && (state.jaw_mm - close_mm).abs() <= JAW_CONFIRM_MM
}

/// Brings `device` to hold the part in a grasp before step `index`: `pins` set (every
/// other pin retracted) and the jaw closed force-limited to `close_mm`. A device that
/// holds it so already does not move, and the call returns `false`; otherwise the jaw
/// opens fully, the pins move, the jaw closes on the part and must reach `close_mm`
/// (else [`ExecuteError::Jam`]), and the call returns `true`. This is how a plan
/// starts on a device that keeps its own state (a controller), where the part was
/// put on the plate near the first grasp's pose: closing the grasp carries it there.
pub fn acquire(
    device: &mut dyn GripperDevice,
    gripper: &Gripper,
    index: usize,
    pins: &[PinCommand],
    close_mm: f64,
) -> Result<bool, ExecuteError> {
    let fail = |phase| {
        move |source| ExecuteError::Device {
            step: index,
            phase,
            source,
        }
    };
    let state = device.state().map_err(fail("read state"))?;
    if holds(&state, gripper, pins, close_mm) {
        return Ok(false);
    }
    let speed = gripper.jaw_speed;
    let open = timeout((gripper.jaw_max - state.jaw_mm).abs() / speed);
    device
        .move_jaw(gripper.jaw_max, speed, JawLimit::Position, open)
        .map_err(fail("acquire: open"))?;
    let k = state.grid as i32;
    let mut all: Vec<PinCommand> = (0..k * k)
        .map(|i| PinCommand {
            q: i % k,
            r: i / k,
            h: 0,
        })
        .collect();
    for p in pins {
        if let Some(slot) = all.iter_mut().find(|a| a.q == p.q && a.r == p.r) {
            slot.h = p.h;
        }
    }
    let longest = f64::from(gripper.height_levels) * gripper.height_step;
    device
        .set_pins(&all, timeout(longest / gripper.pin_speed))
        .map_err(fail("acquire: set"))?;
    let close = device
        .move_jaw(
            close_mm,
            speed,
            JawLimit::Force(CLOSE_FORCE_N),
            timeout((gripper.jaw_max - close_mm).abs() / speed),
        )
        .map_err(fail("acquire: close"))?;
    let confirmed = device.state().map_err(fail("acquire: confirm"))?.jaw_mm;
    if !close.reached || (confirmed - close_mm).abs() > JAW_CONFIRM_MM {
        return Err(ExecuteError::Jam {
            step: index,
            stopped_mm: confirmed,
            target_mm: close_mm,
        });
    }
    Ok(true)
}

/// Checks `plan`, then executes its steps from `first` on, calling `done(i)` after each
/// confirmed step. A step never starts before the one before it is confirmed.
pub fn execute_plan(
    device: &mut dyn GripperDevice,
    gripper: &Gripper,
    plan: &Plan,
    first: usize,
    done: &mut dyn FnMut(usize),
) -> Result<(), ExecuteError> {
    check_plan(plan, gripper)?;
    for (i, step) in plan.steps.iter().enumerate().skip(first) {
        execute_step(device, gripper, i, step)?;
        done(i);
    }
    Ok(())
}
