//! Do three pin faces positively span with their bottom? In a bottom's frame a pin
//! face's inward normal `(a, b, −1)/l` is the point `(a, b)`, and μ > 0 exists exactly
//! when the origin lies strictly inside the triangle of the three points. Decided on the
//! points' directions, which stays sound where CAD parts are degenerate; the equilibrium
//! ([`crate::equilibrium::positive_mu`]) and the triple search
//! ([`crate::grasp::triples`]) both use it.

use std::f64::consts::{PI, TAU};

/// Points closer than this to the origin are taken as the origin.
pub const TINY: f64 = 1e-9;

/// Directions this close (radians) are one direction in
/// [`crate::grasp::triples::BottomTriples::spanning_count`] (and two this close to opposite are opposite: the
/// origin then lies on the triangle, not inside it).
pub const SAME_DIRECTION: f64 = 1e-12;

/// True when the origin lies strictly inside the triangle of the three points, decided
/// on their directions: none within [`TINY`] of the origin, and every counter-clockwise
/// gap between consecutive directions more than [`SAME_DIRECTION`] and less than
/// `π − SAME_DIRECTION` (`BottomTriples::spanning_count` counts exactly these).
pub fn spans(p: [[f64; 2]; 3]) -> bool {
    if p.iter().any(|q| q[0].hypot(q[1]) <= TINY) {
        return false;
    }
    let mut a = p.map(|q| q[1].atan2(q[0]));
    a.sort_by(f64::total_cmp);
    let gaps = [a[1] - a[0], a[2] - a[1], a[0] + TAU - a[2]];
    gaps.iter()
        .all(|&g| g > SAME_DIRECTION && g < PI - SAME_DIRECTION)
}
