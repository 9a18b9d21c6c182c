//! How long the simulated actuators take: pins and jaw at the cell's speeds, then a
//! settle time after every motion before its end is reported (the cell file's
//! `[actuation] settle-s`, read by `pingrip_deployment`).

use pingrip_planner::Gripper;

/// The simulated device's timing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Pin extension speed (mm/s).
    pub pin_speed: f64,
    /// Largest jaw speed (mm/s).
    pub jaw_speed: f64,
    /// Time to settle after each motion (s).
    pub settle_s: f64,
    /// Real seconds slept per simulated second (0: do not sleep).
    pub time_scale: f64,
}

impl Timing {
    /// The cell's speeds with `settle_s`, not sleeping.
    pub fn of(g: &Gripper, settle_s: f64) -> Self {
        Timing {
            pin_speed: g.pin_speed,
            jaw_speed: g.jaw_speed,
            settle_s,
            time_scale: 0.0,
        }
    }

    /// Seconds for pins moving `travel_mm` (the longest pin travel of the batch).
    pub fn pins(&self, travel_mm: f64) -> f64 {
        travel_mm / self.pin_speed + self.settle_s
    }

    /// Seconds for the jaw moving `travel_mm` at `speed`.
    pub fn jaw(&self, travel_mm: f64, speed: f64) -> f64 {
        travel_mm / speed + self.settle_s
    }
}
