//! The gripper's parameters (the cell) and the conversions to grid units.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A pin-array gripper: a K×K grid of pins with discrete extensions over a bare plate.
/// Lengths in millimetres, speeds in millimetres per second.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct Gripper {
    /// K: pins per side.
    pub grid: u32,
    /// Distance between neighbouring pins (mm).
    pub pitch: f64,
    /// Radius of the spherical pin tip and of the shaft (mm).
    pub pin_radius: f64,
    /// H: number of discrete extensions, 0..H−1.
    pub height_levels: u32,
    /// Extension per step (mm).
    pub height_step: f64,
    /// Smallest jaw separation the actuator reaches (mm).
    pub jaw_min: f64,
    /// Largest jaw separation the actuator reaches (mm).
    pub jaw_max: f64,
    /// Jaw speed (mm/s), for the actuation-time cost of plans.
    pub jaw_speed: f64,
    /// Pin extension speed (mm/s), for the actuation-time cost of plans.
    pub pin_speed: f64,
}

impl Default for Gripper {
    /// The default cell of `deploy/cell.toml`: 8×8 grid, 10 mm pitch, 1 mm pins,
    /// 10 levels of 2.5 mm, jaw 0–120 mm.
    fn default() -> Self {
        Gripper {
            grid: 8,
            pitch: 10.0,
            pin_radius: 1.0,
            height_levels: 10,
            height_step: 2.5,
            jaw_min: 0.0,
            jaw_max: 120.0,
            jaw_speed: 20.0,
            pin_speed: 10.0,
        }
    }
}

/// A gripper parameter that makes no sense.
#[derive(Debug, Error, PartialEq)]
#[error("gripper: {field} = {value} is invalid: {why}")]
pub struct GripperError {
    /// The parameter's name as in `cell.toml`.
    pub field: &'static str,
    /// Its value.
    pub value: String,
    /// What is wrong with it.
    pub why: &'static str,
}

impl Gripper {
    /// Checks every parameter; the message names the parameter.
    pub fn validate(&self) -> Result<(), GripperError> {
        let bad = |field, value: String, why| Err(GripperError { field, value, why });
        if !(2..=1024).contains(&self.grid) {
            return bad("grid", self.grid.to_string(), "must be between 2 and 1024");
        }
        if !(1..=1024).contains(&self.height_levels) {
            return bad(
                "height-levels",
                self.height_levels.to_string(),
                "must be between 1 and 1024",
            );
        }
        for (field, v) in [
            ("pitch", self.pitch),
            ("height-step", self.height_step),
            ("jaw-speed", self.jaw_speed),
            ("pin-speed", self.pin_speed),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(field, v.to_string(), "must be a positive number");
            }
        }
        if !(self.pin_radius.is_finite() && self.pin_radius >= 0.0) {
            return bad(
                "pin-radius",
                self.pin_radius.to_string(),
                "must be zero or positive",
            );
        }
        if !(self.jaw_min.is_finite() && self.jaw_max.is_finite() && self.jaw_min <= self.jaw_max) {
            return bad(
                "jaw-max",
                self.jaw_max.to_string(),
                "needs jaw-min <= jaw-max, both finite",
            );
        }
        Ok(())
    }

    /// Pin radius in grid units.
    pub fn rho(&self) -> f64 {
        self.pin_radius / self.pitch
    }

    /// Height step in grid units.
    pub fn step(&self) -> f64 {
        self.height_step / self.pitch
    }

    /// A stable hash of every parameter (for artifact keys).
    pub fn stable_hash(&self) -> u64 {
        let mut bytes = Vec::with_capacity(80);
        for v in [
            self.grid as f64,
            self.pitch,
            self.pin_radius,
            self.height_levels as f64,
        ]
        .into_iter()
        .chain([
            self.height_step,
            self.jaw_min,
            self.jaw_max,
            self.jaw_speed,
            self.pin_speed,
        ]) {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        xxhash_rust::xxh3::xxh3_64(&bytes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_valid() {
        assert_eq!(Gripper::default().validate(), Ok(()));
    }

    #[test]
    fn bad_values_name_the_field() {
        let g = Gripper {
            pitch: -1.0,
            ..Gripper::default()
        };
        assert_eq!(g.validate().unwrap_err().field, "pitch");
        let g = Gripper {
            grid: 1,
            ..Gripper::default()
        };
        assert!(g.validate().unwrap_err().to_string().contains("grid"));
    }
}
