//! The register map: every value the client and the device exchange, as 16-bit holding
//! registers read with function 3 and written with function 16.
//!
//! | address | name | written by | meaning |
//! |---|---|---|---|
//! | 0 | `COMMAND` | client | low byte the command ([`Command`]), high byte a sequence number; writing it starts the command |
//! | 1–2 | `JAW_TARGET` | client | jaw target, 0.1 µm, high word first |
//! | 3 | `JAW_SPEED` | client | jaw speed, 0.01 mm/s |
//! | 4 | `JAW_FORCE` | client | 0: position limit; otherwise the force limit in N |
//! | 5 | `TIMEOUT` | client | the motion's timeout, ms |
//! | 6 | `ESTOP` | client | writing a non-zero value halts every motion at once and latches the emergency stop, outside the command sequence (any connection, at any time, also while a command runs); `Reset` clears it |
//! | 16 + i | `PIN_TARGET` | client | pin i = r·K + q: target extension in steps, [`KEEP`] to leave it |
//! | 100 | `STATUS` | device | bit 0 moving (set from the moment a motion command is taken until it has ended), bit 1 fault latched, bit 2 emergency stop, bit 3 the last jaw motion reached its target |
//! | 101 | `FAULT` | device | the latched fault ([`FaultCode`]) |
//! | 102 | `ACK` | device | sequence number of the last finished command |
//! | 103 | `HEARTBEAT` | device | advances by one every control period ([`HEARTBEAT_PERIOD_MS`]), whatever the link does (wraps); a device that stops counting is gone |
//! | 104–105 | `JAW_POSITION` | device | jaw position, 0.1 µm, high word first |
//! | 106 | `GRID` | device | K, pins per side (at most [`MAX_GRID`]) |
//! | 107 | `RESULT` | device | the last command's result ([`FaultCode`] of its error, 0 when it succeeded) |
//! | 200 + i | `PIN_POSITION` | device | pin i's extension, µm |
//! | 300 | `POSE_VALID` | device | 1 when the device knows where the part lies (an emulator, a cell with a vision system), else 0 |
//! | 301–302 | `POSE_X` | device | the part's x, 0.1 µm, signed (two's complement), high word first |
//! | 303–304 | `POSE_Y` | device | the part's y, as `POSE_X` |
//! | 305–306 | `POSE_THETA` | device | the part's θ, µrad, signed, high word first |
//!
//! The readbacks (positions, pose) are those at the end of the last command: a motion
//! under way shows in `STATUS` only.
//!
//! A client takes `ACK` as the base of its sequence numbers when it connects, after any
//! motion under way has ended. A command whose sequence number equals `ACK` (or that
//! of the command the device last took) has already run and is not run again:
//! a client that lost the connection after writing a command re-reads the status, and
//! re-sends the same command only when it did not arrive. That keeps the position of a
//! plan across a dropped connection.

/// `COMMAND`.
pub const COMMAND: u16 = 0;
/// `JAW_TARGET` (two words).
pub const JAW_TARGET: u16 = 1;
/// `JAW_SPEED`.
pub const JAW_SPEED: u16 = 3;
/// `JAW_FORCE`.
pub const JAW_FORCE: u16 = 4;
/// `TIMEOUT`.
pub const TIMEOUT: u16 = 5;
/// `ESTOP`.
pub const ESTOP: u16 = 6;
/// First `PIN_TARGET`.
pub const PIN_TARGET: u16 = 16;
/// `STATUS`.
pub const STATUS: u16 = 100;
/// `FAULT`.
pub const FAULT: u16 = 101;
/// `ACK`.
pub const ACK: u16 = 102;
/// `HEARTBEAT`.
pub const HEARTBEAT: u16 = 103;
/// `JAW_POSITION` (two words).
pub const JAW_POSITION: u16 = 104;
/// `GRID`.
pub const GRID: u16 = 106;
/// `RESULT`.
pub const RESULT: u16 = 107;
/// First `PIN_POSITION`.
pub const PIN_POSITION: u16 = 200;
/// `POSE_VALID`.
pub const POSE_VALID: u16 = 300;
/// `POSE_X` (two words; `POSE_Y` and `POSE_THETA` follow, two words each).
pub const POSE_X: u16 = 301;
/// Words of the pose block from `POSE_VALID` on.
pub const POSE_WORDS: u16 = 7;
/// Period of `HEARTBEAT` (ms).
pub const HEARTBEAT_PERIOD_MS: u64 = 10;
/// Registers in the map.
pub const SIZE: usize = 400;
/// Largest K the map holds (K² pin registers below `STATUS` and below `SIZE`).
pub const MAX_GRID: u32 = 9;
/// `PIN_TARGET` value that leaves a pin where it is.
pub const KEEP: u16 = 0xFFFF;

/// `STATUS` bits.
pub mod status {
    /// A motion is under way.
    pub const MOVING: u16 = 1;
    /// A fault is latched.
    pub const FAULT: u16 = 2;
    /// The emergency stop is in force.
    pub const ESTOP: u16 = 4;
    /// The last jaw motion reached its target.
    pub const REACHED: u16 = 8;
}

/// The commands (low byte of `COMMAND`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Command {
    /// Retract every pin, open the jaw fully.
    Home = 1,
    /// Move the pins to `PIN_TARGET`.
    SetPins = 2,
    /// Move the jaw to `JAW_TARGET` at `JAW_SPEED` with `JAW_FORCE`.
    MoveJaw = 3,
    /// Emergency stop, in the command sequence (after the command under way); the
    /// `ESTOP` register stops at once.
    EmergencyStop = 4,
    /// Clear a fault or emergency stop.
    Reset = 5,
}

impl Command {
    /// The command of a code, if it is one.
    pub fn from_code(c: u8) -> Option<Self> {
        Some(match c {
            1 => Command::Home,
            2 => Command::SetPins,
            3 => Command::MoveJaw,
            4 => Command::EmergencyStop,
            5 => Command::Reset,
            _ => return None,
        })
    }
}

/// `FAULT` and `RESULT` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u16)]
pub enum FaultCode {
    /// None.
    None = 0,
    /// A motion jammed.
    Jam = 1,
    /// A motion ran past its timeout.
    Timeout = 2,
    /// The emergency stop.
    EmergencyStop = 3,
    /// The command was invalid (unknown code, target out of range).
    Invalid = 4,
    /// A command was refused because a fault is latched.
    Faulted = 5,
    /// A pin or jaw drive failed.
    Drive = 6,
}

impl FaultCode {
    /// The code of a register value (unknown values read as `Invalid`).
    pub fn from_word(w: u16) -> Self {
        match w {
            0 => FaultCode::None,
            1 => FaultCode::Jam,
            2 => FaultCode::Timeout,
            3 => FaultCode::EmergencyStop,
            5 => FaultCode::Faulted,
            6 => FaultCode::Drive,
            _ => FaultCode::Invalid,
        }
    }
}

/// Jaw lengths on the wire: units per mm (0.1 µm).
pub const JAW_UNITS_PER_MM: f64 = 10_000.0;

/// A jaw length in mm as 0.1 µm in two words, high first (0 below 0, saturating).
pub fn mm_to_words(mm: f64) -> [u16; 2] {
    let u = (mm * JAW_UNITS_PER_MM)
        .round()
        .clamp(0.0, f64::from(u32::MAX)) as u32;
    [(u >> 16) as u16, u as u16]
}

/// Two words, high first, in 0.1 µm, as mm.
pub fn words_to_mm(w: [u16; 2]) -> f64 {
    f64::from((u32::from(w[0]) << 16) | u32::from(w[1])) / JAW_UNITS_PER_MM
}

/// Angle units per radian on the wire (µrad).
pub const ANGLE_UNITS_PER_RAD: f64 = 1e6;

/// A signed value times `units` in two words, high first (two's complement,
/// saturating at the i32 range).
pub fn signed_to_words(v: f64, units: f64) -> [u16; 2] {
    let u = (v * units)
        .round()
        .clamp(f64::from(i32::MIN), f64::from(i32::MAX)) as i32 as u32;
    [(u >> 16) as u16, u as u16]
}

/// Two words, high first, two's complement, divided by `units`.
pub fn words_to_signed(w: [u16; 2], units: f64) -> f64 {
    f64::from(((u32::from(w[0]) << 16) | u32::from(w[1])) as i32) / units
}

/// The pose block (`POSE_VALID` and the six pose words) for a pose (x mm, y mm, θ rad).
pub fn pose_to_words(pose: [f64; 3]) -> [u16; POSE_WORDS as usize] {
    let [x, y, th] = pose;
    let (x, y) = (
        signed_to_words(x, JAW_UNITS_PER_MM),
        signed_to_words(y, JAW_UNITS_PER_MM),
    );
    let th = signed_to_words(th, ANGLE_UNITS_PER_RAD);
    [1, x[0], x[1], y[0], y[1], th[0], th[1]]
}

/// The pose of a pose block, `None` when `POSE_VALID` is 0.
pub fn words_to_pose(w: &[u16]) -> Option<[f64; 3]> {
    if w.len() < usize::from(POSE_WORDS) || w[0] == 0 {
        return None;
    }
    Some([
        words_to_signed([w[1], w[2]], JAW_UNITS_PER_MM),
        words_to_signed([w[3], w[4]], JAW_UNITS_PER_MM),
        words_to_signed([w[5], w[6]], ANGLE_UNITS_PER_RAD),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jaw_lengths_round_trip_to_a_tenth_of_a_micrometre() {
        for mm in [0.0, 0.001, 37.9001, 120.0, 4000.5] {
            assert!((words_to_mm(mm_to_words(mm)) - mm).abs() <= 0.5e-4, "{mm}");
        }
        assert_eq!(mm_to_words(-1.0), [0, 0]);
    }

    #[test]
    fn the_pin_blocks_fit_below_the_next_block() {
        let pins = (MAX_GRID * MAX_GRID) as u16;
        const { assert!(ESTOP < PIN_TARGET) };
        assert!(PIN_TARGET + pins <= STATUS);
        assert!(PIN_POSITION + pins <= POSE_VALID);
        assert!(usize::from(POSE_VALID + POSE_WORDS) <= SIZE);
    }

    #[test]
    fn poses_round_trip_with_their_signs() {
        for pose in [
            [0.0, 0.0, 0.0],
            [-12.3456, 78.9, -3.5],
            [40.00005, -0.00001, 6.9],
        ] {
            let back = words_to_pose(&pose_to_words(pose)).unwrap();
            assert!(
                (back[0] - pose[0]).abs() <= 0.501e-4,
                "{back:?} vs {pose:?}"
            );
            assert!(
                (back[1] - pose[1]).abs() <= 0.501e-4,
                "{back:?} vs {pose:?}"
            );
            assert!(
                (back[2] - pose[2]).abs() <= 0.501e-6,
                "{back:?} vs {pose:?}"
            );
        }
        let mut invalid = pose_to_words([1.0, 2.0, 3.0]);
        invalid[0] = 0;
        assert_eq!(words_to_pose(&invalid), None);
    }
}
