//! Gripper geometry: planner [`Gripper`] ↔ wire [`GripperParams`].
use pingrip_planner::Gripper;
use pingrip_wire::GripperParams;

/// Gripper geometry of a job. The speeds are not on the wire: they only matter for plan
/// timing, so they come from the cell (`jaw_speed`, `pin_speed`).
pub fn gripper_from_params(p: &GripperParams, jaw_speed: f64, pin_speed: f64) -> Gripper {
    Gripper {
        grid: p.k,
        pitch: p.pitch,
        pin_radius: p.pin_radius,
        height_levels: p.height_levels,
        height_step: p.height_step,
        jaw_min: p.jaw_min,
        jaw_max: p.jaw_max,
        jaw_speed,
        pin_speed,
    }
}

/// The wire form of a gripper's geometry.
pub fn params_from_gripper(g: &Gripper) -> GripperParams {
    GripperParams {
        k: g.grid,
        height_levels: g.height_levels,
        pitch: g.pitch,
        pin_radius: g.pin_radius,
        height_step: g.height_step,
        jaw_min: g.jaw_min,
        jaw_max: g.jaw_max,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_gripper_round_trips() {
        let p = params_from_gripper(&Gripper::default());
        assert_eq!(gripper_from_params(&p, 20.0, 10.0), Gripper::default());
    }
}
