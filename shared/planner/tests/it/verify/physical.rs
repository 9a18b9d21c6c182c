//! Physical feasibility (docs/CONVENTIONS.md, "Physical feasibility"): the execution
//! offset and jaw of a grasp, and its verdict checked against the retracted tips, the
//! pin shafts and the jaw range.

use super::{LENGTH_TOL, Setup, V, geom};
use pingrip_planner::Grasp;
use pingrip_planner::Reason;

/// The execution offset and jaw, and the feasibility verdict against the part's vertices
/// and the pin shafts (see the module docs of `verify`).
pub fn check(
    s: &Setup,
    g: &Grasp,
    verts: &[V],
    tris: &[[V; 3]],
    tips: &[V],
    rho: f64,
    step: f64,
) -> Result<(), String> {
    let grip = s.gripper;
    let f = &g.feasibility;
    let top = grip.height_levels as i32 - 1;
    let hmax = g.pins.iter().map(|p| p.h).max().unwrap_or(0);
    ensure!(
        f.height_offset == top - hmax,
        "height offset {} is not H − 1 − max h = {}",
        f.height_offset,
        top - hmax
    );
    let delta_abs = g.delta + f.height_offset as f64 * step;
    ensure!(
        (f.jaw_mm / grip.pitch - delta_abs).abs() <= 1e-9,
        "jaw {} mm is not (δ + offset·step)·pitch = {} mm",
        f.jaw_mm,
        delta_abs * grip.pitch
    );
    if s.paper {
        ensure!(f.feasible(), "paper mode, yet judged infeasible");
        return Ok(());
    }
    let delta_abs = f.jaw_mm / grip.pitch;
    let wmax = verts.iter().map(|v| v.z).fold(f64::NEG_INFINITY, f64::max);
    let shaft: Vec<f64> = tips
        .iter()
        .map(|c| {
            let plate = V::new(c.x, c.y, delta_abs);
            tris.iter()
                .map(|t| geom::segment_triangle(c, &plate, t))
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    let shaft_min = shaft.iter().copied().fold(f64::INFINITY, f64::min);
    if f.feasible() {
        ensure!(
            (grip.jaw_min - 1e-9..=grip.jaw_max + 1e-9).contains(&f.jaw_mm),
            "feasible, but jaw {} mm outside [{}, {}]",
            f.jaw_mm,
            grip.jaw_min,
            grip.jaw_max
        );
        ensure!(
            wmax < delta_abs - rho,
            "feasible, but the part reaches w = {wmax}, retracted tips at {}",
            delta_abs - rho
        );
        ensure!(
            shaft_min >= rho - LENGTH_TOL,
            "feasible, but a pin shaft comes within {shaft:?} of the part (ρ = {rho})"
        );
    } else {
        // The checks run in this order and the reason is the first that failed: the
        // earlier ones must pass, the named one must fail.
        let jaw_out = f.jaw_mm < grip.jaw_min - 1e-9 || f.jaw_mm > grip.jaw_max + 1e-9;
        let reaches = wmax >= delta_abs - rho - 1e-9;
        match f.reason {
            Reason::Feasible => unreachable!("feasible() is false"),
            Reason::JawOutOfRange { jaw_mm, .. } => {
                ensure!(
                    jaw_out && jaw_mm == f.jaw_mm,
                    "judged {} but jaw {} mm in [{}, {}]",
                    f.reason,
                    f.jaw_mm,
                    grip.jaw_min,
                    grip.jaw_max
                );
            }
            Reason::PartReachesPins { .. } => {
                ensure!(
                    !jaw_out && wmax >= delta_abs - rho - LENGTH_TOL,
                    "judged {} but jaw out = {jaw_out}, part top {wmax} below tips {}",
                    f.reason,
                    delta_abs - rho
                );
            }
            Reason::PinHitsPart { pin } => {
                let i = (pin as usize).wrapping_sub(1);
                ensure!(
                    !jaw_out && !reaches && shaft.get(i).is_some_and(|d| *d < rho - 1e-9),
                    "judged {} but jaw out = {jaw_out}, part reaches = {reaches}, \
                     shafts at {shaft:?} against ρ = {rho}",
                    f.reason
                );
                ensure!(
                    shaft[..i].iter().all(|d| *d >= rho - LENGTH_TOL),
                    "judged {} but an earlier pin already hits ({shaft:?}, ρ = {rho})",
                    f.reason
                );
            }
        }
    }
    Ok(())
}
