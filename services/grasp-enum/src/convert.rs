//! Conversions between the planner's types and the wire records.
use pingrip_planner::Gripper;
use pingrip_planner::grasp::feasibility::Feasibility;
use pingrip_planner::grasp::{Grasp, Pin};
use pingrip_wire::pipeline::{GraspDetail, PinDetail};
use pingrip_wire::{GripperParams, ReasonCode};

/// The wire image of a grasp (bit-exact floats; the infeasibility text becomes
/// [`ReasonCode::Other`]).
pub fn to_detail(g: &Grasp) -> GraspDetail {
    GraspDetail {
        bottom: g.bottom,
        quadruple: g.quadruple,
        pins: g.pins.map(|p| PinDetail {
            q: p.q,
            r: p.r,
            h: p.h,
            face: p.face,
            centre: p.centre,
            contact: p.contact,
        }),
        mu: g.mu,
        theta: g.theta,
        x: g.x,
        y: g.y,
        delta: g.delta,
        cop: g.cop,
        jaw_mm: g.feasibility.jaw_mm,
        height_offset: g.feasibility.height_offset,
        feasible: u32::from(g.feasibility.feasible),
        reason: if g.feasibility.feasible {
            ReasonCode::Feasible
        } else {
            ReasonCode::Other
        },
        reserved: 0,
    }
}

/// The planner grasp of a wire record (`reason` of an infeasible grasp is generic).
pub fn from_detail(d: &GraspDetail) -> Grasp {
    let feasible = d.feasible != 0;
    Grasp {
        bottom: d.bottom,
        quadruple: d.quadruple,
        pins: d.pins.map(|p| Pin {
            q: p.q,
            r: p.r,
            h: p.h,
            face: p.face,
            centre: p.centre,
            contact: p.contact,
        }),
        mu: d.mu,
        theta: d.theta,
        x: d.x,
        y: d.y,
        delta: d.delta,
        cop: d.cop,
        feasibility: Feasibility {
            feasible,
            reason: (!feasible).then(|| format!("{:?}", d.reason)),
            height_offset: d.height_offset,
            jaw_mm: d.jaw_mm,
        },
    }
}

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
pub(crate) mod tests {
    use super::*;

    /// A grasp with every field set (bit patterns that a lossy conversion would change).
    pub(crate) fn sample() -> Grasp {
        Grasp {
            bottom: 2,
            quadruple: 9,
            pins: [Pin {
                q: 1,
                r: 2,
                h: 3,
                face: 4,
                centre: [0.1, 0.2, 1.0 / 3.0],
                contact: [5.5, -1e-300, 7.0],
            }; 3],
            mu: [0.3, 0.3, 0.4],
            theta: std::f64::consts::PI,
            x: 1.25,
            y: -0.5,
            delta: 2.0 / 7.0,
            cop: [0.01, 0.02],
            feasibility: Feasibility {
                feasible: true,
                reason: None,
                height_offset: 2,
                jaw_mm: 33.3,
            },
        }
    }

    #[test]
    fn feasible_grasp_round_trips_bit_exactly() {
        let g = sample();
        assert_eq!(from_detail(&to_detail(&g)), g);
        let p = params_from_gripper(&Gripper::default());
        assert_eq!(gripper_from_params(&p, 20.0, 10.0), Gripper::default());
    }
}
