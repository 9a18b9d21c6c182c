//! Steps (1)–(4) of the grasp planner for one bottom and one face triple.

use super::lemma1::{self, Failure, Orientation};
use super::shell::{Shell, Window, shell_points, two_shell_count, two_shell_points};
use super::units::Quadruple;
use super::{Candidates, Pruning, Rejections};
use crate::equilibrium::{EquilibriumMap, positive_mu};
use crate::prepared::{Bottom, PinFace, PreparedPart};
use pingrip_geometry::polygon::ConvexPolygon;

/// Widening of shells and of the height polygon so rounding never loses a grasp.
const SLACK: f64 = 1e-7;

/// The discrete parameters of a grasp as found, with its solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Found {
    /// Pin positions, pin 1 at the origin.
    pub pos: [(i64, i64); 3],
    /// Extensions in steps, pin 1 at 0.
    pub steps: [i64; 3],
    /// θ0.
    pub theta: f64,
    /// The Lemma-1 solution.
    pub sol: lemma1::Solution,
}

/// What one quadruple gave.
#[derive(Debug, Clone, Default)]
pub struct QuadrupleResult {
    /// μ, when the normals positively span.
    pub mu: Option<[f64; 3]>,
    /// Grasps in candidate order.
    pub found: Vec<Found>,
    /// Candidate counts of the three prunings.
    pub candidates: Candidates,
    /// Rejection tallies.
    pub rejections: Rejections,
}

/// Gripper quantities the enumeration needs, in grid units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Discrete {
    /// K.
    pub k: u32,
    /// H.
    pub levels: u32,
    /// Height step (grid units).
    pub step: f64,
}

/// Number of pin-position triples in the window (column N per quadruple), in closed
/// form: pin 3's window for offset `d2` of pin 2 is `(2m + 1 − |dq|) × (2m + 1 − |dr|)`
/// with `m = K − 1`, less the two positions taken by pins 1 and 2. (It runs once per face
/// triple; the tests' walk over every offset is its twin.)
pub fn window_triples(k: u32) -> u64 {
    let m = u64::from(k.max(1)) - 1;
    let side = 2 * m + 1;
    // Σ over d in [−m, m] of (2m + 1 − |d|).
    let line = side * side - m * (m + 1);
    line * line - side * side - 2 * (side * side - 1)
}

/// The distance range `[min, max]` between two grown faces, unwidened.
pub type Radii = (f64, f64);

/// The [`Radii`] of two face regions.
pub fn radii(a: &ConvexPolygon, b: &ConvexPolygon) -> Radii {
    (a.min_distance(b), a.max_distance(b))
}

fn shell_of(r: Radii, centre: (i64, i64)) -> Shell {
    Shell {
        centre,
        rmin: (r.0 - SLACK).max(0.0),
        rmax: r.1 + SLACK,
    }
}

fn shell_between(a: &ConvexPolygon, b: &ConvexPolygon, centre: (i64, i64)) -> Shell {
    shell_of(radii(a, b), centre)
}

/// Number of pin-position triples that survive shell pruning for face regions `g`: the
/// count of [`for_each_shell_candidate`], by spans of rows.
fn count_shell_candidates(g: [&ConvexPolygon; 3], k: u32, first: Option<[Radii; 2]>) -> u64 {
    let [r12, r13] = first.unwrap_or_else(|| [radii(g[0], g[1]), radii(g[0], g[2])]);
    let (s12, s13) = (shell_of(r12, (0, 0)), shell_of(r13, (0, 0)));
    let s23_radii = shell_between(g[1], g[2], (0, 0));
    let w2 = Window::second_pin(k);
    let mut n = 0;
    shell_points(&s12, &w2, |q2, r2| {
        if (q2, r2) == (0, 0) {
            return;
        }
        let s23 = Shell {
            centre: (q2, r2),
            ..s23_radii
        };
        let w3 = Window::third_pin(k, (q2, r2));
        n += two_shell_count(&s13, &s23, &w3, [(0, 0), (q2, r2)]);
    });
    n
}

/// Visits the pin-position triples that survive shell pruning for face regions `g`.
fn for_each_shell_candidate(
    g: [&ConvexPolygon; 3],
    k: u32,
    mut f: impl FnMut((i64, i64), (i64, i64)),
) {
    let s12 = shell_between(g[0], g[1], (0, 0));
    let s13 = shell_between(g[0], g[2], (0, 0));
    // The radii between faces 2 and 3 do not depend on where pin 2 sits.
    let s23_radii = shell_between(g[1], g[2], (0, 0));
    let w2 = Window::second_pin(k);
    shell_points(&s12, &w2, |q2, r2| {
        if (q2, r2) == (0, 0) {
            return;
        }
        let s23 = Shell {
            centre: (q2, r2),
            ..s23_radii
        };
        two_shell_points(&s13, &s23, &Window::third_pin(k, (q2, r2)), |q3, r3| {
            if (q3, r3) != (0, 0) && (q3, r3) != (q2, r2) {
                f((q2, r2), (q3, r3));
            }
        });
    });
}

pub(crate) fn for_each_window_candidate(k: u32, mut f: impl FnMut((i64, i64), (i64, i64))) {
    let w2 = Window::second_pin(k);
    for r2 in w2.r0..=w2.r1 {
        for q2 in w2.q0..=w2.q1 {
            if (q2, r2) == (0, 0) {
                continue;
            }
            let w3 = Window::third_pin(k, (q2, r2));
            for r3 in w3.r0..=w3.r1 {
                for q3 in w3.q0..=w3.q1 {
                    if (q3, r3) != (0, 0) && (q3, r3) != (q2, r2) {
                        f((q2, r2), (q3, r3));
                    }
                }
            }
        }
    }
}

/// Runs the planner on quadruple `q` of a prepared part.
pub fn run(prep: &PreparedPart, q: Quadruple, d: Discrete, pruning: Pruning) -> QuadrupleResult {
    run_with(prep, q, d, pruning, None)
}

/// [`run`], given the [`Radii`] of the grown first face with the second and with the
/// third when the caller has them (a work unit shares its first face).
pub fn run_with(
    prep: &PreparedPart,
    q: Quadruple,
    d: Discrete,
    pruning: Pruning,
    first: Option<[Radii; 2]>,
) -> QuadrupleResult {
    let (bottom, faces) = prep.faces(q);
    let mut res = QuadrupleResult::default();
    res.rejections.triples = 1;
    let Some(mu) = positive_mu(faces) else {
        res.rejections.not_spanning = 1;
        return res;
    };
    res.mu = Some(mu);
    let grown = faces.map(|f| &f.polygon);
    res.candidates.none = window_triples(d.k);
    res.candidates.shell = count_shell_candidates(grown, d.k, first);
    if res.candidates.shell == 0 && pruning != Pruning::None {
        // No pin triple of the grown faces fits the window: the shrunk faces (a subset)
        // give none either, so the equilibrium LPs are not needed.
        res.rejections.grid_too_small = 1;
        return res;
    }
    let eq = prep.equilibrium(q);
    let Some(map) = eq.map.as_ref() else {
        return res;
    };
    let shrunk = &eq.shrunk;
    if let Some(s) = shrunk {
        res.candidates.projection_shell = count_shell_candidates([&s[0], &s[1], &s[2]], d.k, None);
    } else {
        res.rejections.no_equilibrium = 1;
    }
    let regions: [&ConvexPolygon; 3] = match (pruning, shrunk) {
        (Pruning::ProjectionShell, Some(s)) => [&s[0], &s[1], &s[2]],
        (Pruning::ProjectionShell, None) => return res,
        _ => grown,
    };
    let mut examined = 0u64;
    let mut eval = |d2: (i64, i64), d3: (i64, i64)| {
        examined += 1;
        evaluate(bottom, faces, map, regions, d, [(0, 0), d2, d3], &mut res);
    };
    match pruning {
        Pruning::None => for_each_window_candidate(d.k, &mut eval),
        _ => for_each_shell_candidate(regions, d.k, &mut eval),
    }
    if examined == 0 && shrunk.is_some() {
        res.rejections.grid_too_small = 1;
    }
    res
}

fn evaluate(
    bottom: &Bottom,
    faces: [&PinFace; 3],
    map: &EquilibriumMap,
    regions: [&ConvexPolygon; 3],
    d: Discrete,
    pos: [(i64, i64); 3],
    res: &mut QuadrupleResult,
) {
    let q = pos.map(|(a, b)| [a as f64, b as f64]);
    let mu = res.mu.unwrap_or_default();
    let Some(o) = lemma1::orientation(faces, mu, q) else {
        res.rejections.degenerate += 1;
        return;
    };
    let Some((poly, m, t)) = height_polygon(&o, faces, regions, d.step) else {
        res.rejections.face_test += 1;
        return;
    };
    if (m[0][0] * m[1][1] - m[0][1] * m[1][0]).abs() < 1e-15 {
        res.rejections.degenerate += 1;
        return;
    }
    let image = poly.offset(SLACK).affine(m, t);
    let top = d.levels as i64 - 1;
    let mut in_range = 0;
    image.lattice_points(SLACK, |h2, h3| {
        let lo = 0.min(h2).min(h3);
        let hi = 0.max(h2).max(h3);
        if hi - lo > top {
            return;
        }
        in_range += 1;
        let h = [0.0, h2 as f64 * d.step, h3 as f64 * d.step];
        match lemma1::check(faces, &bottom.support_edges, map, &o, h) {
            Ok(sol) => res.found.push(Found {
                pos,
                steps: [0, h2, h3],
                theta: o.theta,
                sol,
            }),
            Err(Failure::Face) => res.rejections.face_test += 1,
            Err(Failure::Cop) => res.rejections.cop_test += 1,
        }
    });
    if in_range == 0 {
        res.rejections.heights_out_of_range += 1;
    }
}

/// F′ (positions of the object keeping every pin over its region) and the affine map
/// from (x, y) to the relative extensions (h2, h3) in steps (section 2.2.3).
type HeightMap = (ConvexPolygon, [[f64; 2]; 2], [f64; 2]);

fn height_polygon(
    o: &Orientation,
    faces: [&PinFace; 3],
    regions: [&ConvexPolygon; 3],
    step: f64,
) -> Option<HeightMap> {
    let (sn, cs) = o.theta.sin_cos();
    let neg_rot = [[-cs, sn], [-sn, -cs]];
    let mut f = regions[0].affine(neg_rot, o.q[0]);
    for (region, q) in regions.iter().zip(o.q).skip(1) {
        f = f.intersect(&region.affine(neg_rot, q));
        if f.pts.len() < 3 {
            return None;
        }
    }
    if f.pts.len() < 3 {
        return None;
    }
    let g = o.grad;
    let m = [
        [(g[1][0] - g[0][0]) / step, (g[1][1] - g[0][1]) / step],
        [(g[2][0] - g[0][0]) / step, (g[2][1] - g[0][1]) / step],
    ];
    let t = [
        (faces[0].c - g[1][0] * o.q[1][0] - g[1][1] * o.q[1][1] - faces[1].c) / step,
        (faces[0].c - g[2][0] * o.q[2][0] - g[2][1] * o.q[2][1] - faces[2].c) / step,
    ];
    Some((f, m, t))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn polygon(c: (f64, f64), pts: &[(f64, f64)]) -> ConvexPolygon {
        let pts: Vec<[f64; 2]> = pts.iter().map(|p| [c.0 + p.0, c.1 + p.1]).collect();
        ConvexPolygon::hull_of(&pts)
    }

    /// [`window_triples`] by visiting every offset of pin 2.
    fn window_triples_by_walk(k: u32) -> u64 {
        let w2 = Window::second_pin(k);
        let mut n = 0;
        for r in w2.r0..=w2.r1 {
            for q in w2.q0..=w2.q1 {
                if (q, r) != (0, 0) {
                    n += Window::third_pin(k, (q, r)).count() - 2;
                }
            }
        }
        n
    }

    #[test]
    fn window_triples_closed_form_matches_the_walk() {
        for k in 1..=40 {
            assert_eq!(window_triples(k), window_triples_by_walk(k), "K = {k}");
        }
        let mut visited = 0u64;
        for_each_window_candidate(4, |_, _| visited += 1);
        assert_eq!(window_triples(4), visited);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]
        /// The span count is the visiting walk's count, on random faces of every size
        /// from a sliver to wider than the plate.
        #[test]
        fn span_count_matches_the_walk(
            k in 2u32..9,
            centres in prop::array::uniform3((-6.0f64..6.0, -6.0f64..6.0)),
            shapes in prop::array::uniform3(prop::collection::vec((-2.0f64..2.0, -2.0f64..2.0), 1..5)),
        ) {
            let g: Vec<ConvexPolygon> = (0..3).map(|i| polygon(centres[i], &shapes[i])).collect();
            let g = [&g[0], &g[1], &g[2]];
            let mut walked = 0u64;
            for_each_shell_candidate(g, k, |_, _| walked += 1);
            prop_assert_eq!(count_shell_candidates(g, k, None), walked);
            let first = [radii(g[0], g[1]), radii(g[0], g[2])];
            prop_assert_eq!(count_shell_candidates(g, k, Some(first)), walked);
        }
    }
}
