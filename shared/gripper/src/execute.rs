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

use crate::device::{GripperDevice, JawLimit};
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
