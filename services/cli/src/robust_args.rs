//! The flags of a robustness analysis (`plan --robust`, `verify-graph`): the plate's
//! friction, the actuators' errors and the pose tolerance, each defaulting to the
//! cell's `[actuation]` values.

use clap::Args;
use pingrip_deployment::ActuationSection;
use pingrip_gripper::robust::Demands;
use pingrip_gripper::verify::DEFAULT_TOLERANCE_MM;

/// What the cell demands of an edge.
#[derive(Debug, Clone, Args)]
pub struct RobustArgs {
    /// Coulomb friction coefficient of the bottom plate [default: the cell's
    /// `actuation.plate-friction`].
    #[arg(long, value_name = "MU", value_parser = non_negative)]
    pub friction: Option<f64>,
    /// How far the jaw may miss its target, mm [default: the cell's
    /// `actuation.jaw-error-mm`].
    #[arg(long, value_name = "MM", value_parser = non_negative)]
    pub jaw_error: Option<f64>,
    /// How far a pin may miss its extension, mm [default: the cell's
    /// `actuation.pin-error-mm`].
    #[arg(long, value_name = "MM", value_parser = non_negative)]
    pub pin_error: Option<f64>,
    /// A pose within this distance of the planned one counts as reached (mm, largest
    /// vertex displacement).
    #[arg(long, value_name = "MM", default_value_t = DEFAULT_TOLERANCE_MM, value_parser = non_negative)]
    pub tolerance_mm: f64,
}

impl RobustArgs {
    /// The demands, the cell's values where no flag is given.
    pub fn demands(&self, cell: &ActuationSection) -> Demands {
        Demands {
            friction: self.friction.unwrap_or(cell.plate_friction),
            jaw_error_mm: self.jaw_error.unwrap_or(cell.jaw_error_mm),
            pin_error_mm: self.pin_error.unwrap_or(cell.pin_error_mm),
            tolerance_mm: self.tolerance_mm,
        }
    }
}

/// A finite number, 0 or more.
fn non_negative(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|e| format!("{s:?}: {e}"))?;
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("{s}: must be a finite number, 0 or more"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flags_override_the_cell_and_negatives_are_refused() {
        let cell = ActuationSection {
            plate_friction: 0.2,
            jaw_error_mm: 0.01,
            pin_error_mm: 0.02,
            ..ActuationSection::default()
        };
        let args = RobustArgs {
            friction: None,
            jaw_error: Some(0.05),
            pin_error: None,
            tolerance_mm: 0.1,
        };
        let d = args.demands(&cell);
        assert_eq!(
            (d.friction, d.jaw_error_mm, d.pin_error_mm, d.tolerance_mm),
            (0.2, 0.05, 0.02, 0.1)
        );
        assert!(non_negative("-0.1").unwrap_err().contains("0 or more"));
        assert!(non_negative("inf").is_err());
        assert!(non_negative("x").is_err());
        assert_eq!(non_negative("0"), Ok(0.0));
    }
}
