//! Physical feasibility beyond the paper (docs/CONVENTIONS.md, "Physical feasibility"):
//! the top plate and the retracted pins clear the part, pin tips and shafts do not hit
//! a non-convex part, and the jaw stays within the actuator's range. Absolute heights
//! are the relative ones plus the largest offset that keeps max h <= H − 1 (most
//! clearance).

use crate::gripper::Gripper;
use crate::prepared::{Bottom, PreparedPart};
use nalgebra::Vector3;

pub use pingrip_types::{Feasibility, Reason};

/// The three pins as the checks see them: tip centres in the object frame and the
/// normalised extensions.
#[derive(Debug, Clone, Copy)]
pub struct PinsForCheck {
    /// Tip centres (object frame, grid units) with the normalised heights.
    pub centres: [[f64; 3]; 3],
    /// Normalised extensions in steps.
    pub steps: [i32; 3],
    /// Jaw separation for the normalised heights (grid units).
    pub delta: f64,
}

/// Places the grasp at its most-clearance heights and runs every check, or only the
/// placement when `paper` is set.
pub fn assess(
    prep: &PreparedPart,
    bottom: &Bottom,
    g: &Gripper,
    pins: &PinsForCheck,
    paper: bool,
) -> Feasibility {
    let top_level = g.height_levels as i32 - 1;
    let offset = top_level - pins.steps.iter().copied().max().unwrap_or(0);
    let delta_abs = pins.delta + offset as f64 * g.step();
    let jaw_mm = delta_abs * g.pitch;
    let verdict = |reason: Reason| Feasibility {
        reason,
        height_offset: offset,
        jaw_mm,
    };
    if paper {
        return verdict(Reason::Feasible);
    }
    if jaw_mm < g.jaw_min - 1e-9 || jaw_mm > g.jaw_max + 1e-9 {
        return verdict(Reason::JawOutOfRange {
            jaw_mm,
            min_mm: g.jaw_min,
            max_mm: g.jaw_max,
        });
    }
    let rho = prep.rho;
    if bottom.top >= delta_abs - rho {
        return verdict(Reason::PartReachesPins {
            top_mm: bottom.top * g.pitch,
            tips_mm: (delta_abs - rho) * g.pitch,
        });
    }
    if !prep.convex {
        // In the mesh frame (mm), where the part's triangles are.
        let clear = (rho - (rho * 1e-6 + 1e-9)) * g.pitch;
        for (i, c) in pins.centres.iter().enumerate() {
            let tip = bottom.frame.to_mesh(&Vector3::new(c[0], c[1], c[2]));
            let plate = bottom.frame.to_mesh(&Vector3::new(c[0], c[1], delta_abs));
            if prep.triangles.within(&tip, &plate, clear) {
                return verdict(Reason::PinHitsPart { pin: i as u32 + 1 });
            }
        }
    }
    verdict(Reason::Feasible)
}
