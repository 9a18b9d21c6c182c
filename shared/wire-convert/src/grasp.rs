//! Grasps: planner [`Grasp`] ↔ wire [`GraspDetail`].
use pingrip_planner::grasp::feasibility::Feasibility;
use pingrip_planner::grasp::{Grasp, Pin};
use pingrip_wire::ReasonCode;
use pingrip_wire::pipeline::{GraspDetail, PinDetail};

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

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A feasible grasp with awkward floats (thirds, a subnormal-sized value, π).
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
    }
}
