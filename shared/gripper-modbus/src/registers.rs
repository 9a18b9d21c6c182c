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
//! | 16 + i | `PIN_TARGET` | client | pin i = r·K + q: target extension in steps, [`KEEP`] to leave it |
//! | 100 | `STATUS` | device | bit 0 moving, bit 1 fault latched, bit 2 emergency stop, bit 3 the last jaw motion reached its target |
//! | 101 | `FAULT` | device | the latched fault ([`FaultCode`]) |
//! | 102 | `ACK` | device | sequence number of the last finished command |
//! | 103 | `HEARTBEAT` | device | counts requests served (wraps); a device that stops counting is gone |
//! | 104–105 | `JAW_POSITION` | device | jaw position, 0.1 µm, high word first |
//! | 106 | `GRID` | device | K, pins per side (at most [`MAX_GRID`]) |
//! | 107 | `RESULT` | device | the last command's result ([`FaultCode`] of its error, 0 when it succeeded) |
//! | 200 + i | `PIN_POSITION` | device | pin i's extension, µm |
//!
//! A command whose sequence number equals `ACK` has already run and is not run again:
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
    /// Emergency stop.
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
        assert!(PIN_TARGET + pins <= STATUS);
        assert!(usize::from(PIN_POSITION + pins) <= SIZE);
    }
}
