//! What a gripper device reports when a command cannot be carried out.

use std::time::Duration;

use thiserror::Error;

/// Why a device command failed. A device never panics on a bad command or a blocked
/// motion: it stops, latches a [`Fault`] where the hardware would, and says so here.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DeviceError {
    /// The motion did not finish within its timeout; the device stopped where it was.
    #[error("{what} did not finish within {limit:?} (it needs {needed:.3} s)")]
    Timeout {
        /// The command (`jaw to 42.000 mm`, `set 3 pins`).
        what: String,
        /// The timeout given.
        limit: Duration,
        /// The time the motion would have taken (s).
        needed: f64,
    },
    /// The motion was blocked: the part could not get out of the way.
    #[error("{what} jammed at {progress:.1}% of its travel (jaw at {jaw_mm:.4} mm): {why}")]
    Jammed {
        /// The command.
        what: String,
        /// Share of the travel done when the motion stopped, 0..100.
        progress: f64,
        /// Jaw separation where it stopped (mm).
        jaw_mm: f64,
        /// What blocked it.
        why: String,
    },
    /// An emergency stop is in force; only [`crate::GripperDevice::reset`] clears it.
    #[error("emergency stop in force: motion refused until an explicit reset")]
    EmergencyStop,
    /// A fault is latched from an earlier command; reset the device first.
    #[error("device fault latched: {0}")]
    Faulted(Fault),
    /// The device raised a fault of its own while carrying out the command (a drive
    /// fault, say), and latched it.
    #[error("{what}: the device raised a {fault} fault")]
    Raised {
        /// The command.
        what: String,
        /// The fault it latched.
        fault: Fault,
    },
    /// The command itself is invalid for this device (a pin off the plate, a jaw target
    /// out of range, a non-positive speed).
    #[error("invalid command: {0}")]
    InvalidCommand(String),
    /// The link to the device failed (connection, protocol).
    #[error("device link: {0}")]
    Link(String),
}

/// A fault the device latches until it is reset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Fault {
    /// A motion was blocked (pins or jaw).
    Jam,
    /// A motion ran past its timeout.
    Timeout,
    /// The emergency stop was pressed.
    EmergencyStop,
    /// A pin or jaw drive reported a failure (overcurrent, following error, encoder):
    /// raised by the controller, never by the simulated gripper's geometry.
    Drive,
}

impl std::fmt::Display for Fault {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Fault::Jam => "jam",
            Fault::Timeout => "timeout",
            Fault::EmergencyStop => "emergency stop",
            Fault::Drive => "drive",
        })
    }
}
