//! The gripper device: what the actuator asks of a pin-array gripper, whatever drives it
//! (the simulator here, a motion controller over a fieldbus in a cell).

use std::time::Duration;

use pingrip_planner::PinCommand;
use serde::{Deserialize, Serialize};

use crate::error::{DeviceError, Fault};

/// How a jaw motion ends when it meets resistance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum JawLimit {
    /// Position mode: the jaw must reach the target; being blocked on the way is a jam
    /// fault ([`DeviceError::Jammed`]). Used to open the jaw.
    Position,
    /// Force mode: the jaw stops, without a fault, when the force reaches this many
    /// newtons; the motion then reports [`JawMove::reached`] `false`. Used to close on
    /// a part. (A rigid quasi-static simulation has no force model: there the jaw stops
    /// where the part blocks it.)
    Force(f64),
}

/// Where a jaw motion ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JawMove {
    /// Jaw separation at the end (mm).
    pub position_mm: f64,
    /// Whether the target was reached (within the device's position tolerance).
    pub reached: bool,
}

/// A snapshot of the device.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DeviceState {
    /// Pins per side (K); `pins` has K² entries.
    pub grid: u32,
    /// Extension of every pin (mm), row-major: pin (q, r) at index r·K + q.
    pub pins_mm: Vec<f64>,
    /// Jaw separation (mm).
    pub jaw_mm: f64,
    /// A motion is under way.
    pub moving: bool,
    /// The latched fault, if any.
    pub fault: Option<Fault>,
}

impl DeviceState {
    /// The extension (mm) of pin (q, r), `None` off the plate.
    pub fn pin_mm(&self, q: i32, r: i32) -> Option<f64> {
        let k = self.grid as i32;
        ((0..k).contains(&q) && (0..k).contains(&r)).then(|| self.pins_mm[(r * k + q) as usize])
    }
}

/// A pin-array gripper: a K×K grid of pins with discrete extensions in a top plate, and
/// a jaw that sets the separation between the top and the bottom plate.
///
/// Every motion blocks until it has ended (reached, stopped or failed) and takes a
/// timeout; a motion that would run past it stops and reports
/// [`DeviceError::Timeout`]. Failures are errors, never panics. A latched fault or an
/// emergency stop refuses every further motion until [`GripperDevice::reset`].
pub trait GripperDevice: std::fmt::Debug {
    /// Retracts every pin and opens the jaw to its largest separation.
    fn home(&mut self, timeout: Duration) -> Result<(), DeviceError>;
    /// Moves a batch of pins to their extensions together (absolute steps, 0 =
    /// retracted); pins not named keep theirs.
    fn set_pins(&mut self, pins: &[PinCommand], timeout: Duration) -> Result<(), DeviceError>;
    /// Moves the jaw to `target_mm` at `speed_mm_s`, ending as `limit` says.
    fn move_jaw(
        &mut self,
        target_mm: f64,
        speed_mm_s: f64,
        limit: JawLimit,
        timeout: Duration,
    ) -> Result<JawMove, DeviceError>;
    /// Reads the device's state.
    fn state(&mut self) -> Result<DeviceState, DeviceError>;
    /// Halts every motion at once and latches [`Fault::EmergencyStop`].
    fn emergency_stop(&mut self) -> Result<(), DeviceError>;
    /// Clears a latched fault or emergency stop (the explicit command to resume).
    fn reset(&mut self) -> Result<(), DeviceError>;
    /// Where the part lies (x mm, y mm, θ rad, gripper frame), for a device that can
    /// tell (the simulator, an emulated controller, a cell with a vision system); `None`
    /// for one that cannot, which is the default.
    fn part_pose(&mut self) -> Result<Option<[f64; 3]>, DeviceError> {
        Ok(None)
    }
}
