//! The gripper: planner [`Gripper`] ↔ wire [`GripperParams`], field for field.
use pingrip_planner::Gripper;
use pingrip_wire::GripperParams;

/// The gripper of a job.
pub fn gripper_from_params(p: &GripperParams) -> Gripper {
    Gripper {
        grid: p.k,
        pitch: p.pitch,
        pin_radius: p.pin_radius,
        height_levels: p.height_levels,
        height_step: p.height_step,
        jaw_min: p.jaw_min,
        jaw_max: p.jaw_max,
        jaw_speed: p.jaw_speed,
        pin_speed: p.pin_speed,
    }
}

/// The wire form of a gripper.
pub fn params_from_gripper(g: &Gripper) -> GripperParams {
    GripperParams {
        k: g.grid,
        height_levels: g.height_levels,
        pitch: g.pitch,
        pin_radius: g.pin_radius,
        height_step: g.height_step,
        jaw_min: g.jaw_min,
        jaw_max: g.jaw_max,
        jaw_speed: g.jaw_speed,
        pin_speed: g.pin_speed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_gripper_round_trips_with_its_speeds() {
        let g = Gripper {
            jaw_speed: 7.5,
            pin_speed: 3.25,
            ..Gripper::default()
        };
        assert_eq!(gripper_from_params(&params_from_gripper(&g)), g);
    }
}
