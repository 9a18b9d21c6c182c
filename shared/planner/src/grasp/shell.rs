//! Scan-line enumeration of the integer points of a circular shell, of the intersection
//! of two shells, and of the K×K pin window (section 2.2.2, Figure 4).

/// A closed circular shell `rmin <= |p − centre| <= rmax` around an integer centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shell {
    /// Centre (integer grid point).
    pub centre: (i64, i64),
    /// Inner radius (0 for a disc).
    pub rmin: f64,
    /// Outer radius.
    pub rmax: f64,
}

/// An inclusive integer rectangle `[q0, q1] × [r0, r1]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Window {
    /// Smallest column.
    pub q0: i64,
    /// Largest column.
    pub q1: i64,
    /// Smallest row.
    pub r0: i64,
    /// Largest row.
    pub r1: i64,
}

impl Window {
    /// Offsets of the second pin from the first: `|dq|, |dr| <= K − 1`.
    pub fn second_pin(k: u32) -> Self {
        let m = k as i64 - 1;
        Window {
            q0: -m,
            q1: m,
            r0: -m,
            r1: m,
        }
    }

    /// Offsets of the third pin so that the three pins fit a K×K plate.
    pub fn third_pin(k: u32, d2: (i64, i64)) -> Self {
        let m = k as i64 - 1;
        Window {
            q0: d2.0.max(0) - m,
            q1: d2.0.min(0) + m,
            r0: d2.1.max(0) - m,
            r1: d2.1.min(0) + m,
        }
    }

    /// Number of integer points (the column-N twin counts with it).
    #[cfg(test)]
    pub fn count(&self) -> u64 {
        let w = (self.q1 - self.q0 + 1).max(0) as u64;
        let h = (self.r1 - self.r0 + 1).max(0) as u64;
        w * h
    }
}

/// Up to two closed integer spans of one row of a shell.
fn row_spans(s: &Shell, r: i64, out: &mut [(i64, i64); 2]) -> usize {
    let dy = (r - s.centre.1) as f64;
    let d2 = dy * dy;
    let ro2 = s.rmax * s.rmax;
    if d2 > ro2 {
        return 0;
    }
    let wo = (ro2 - d2).sqrt();
    let lo = (s.centre.0 as f64 - wo).ceil() as i64;
    let hi = (s.centre.0 as f64 + wo).floor() as i64;
    let ri2 = s.rmin * s.rmin;
    if s.rmin <= 0.0 || d2 >= ri2 {
        out[0] = (lo, hi);
        return 1;
    }
    // Points with |dx| < wi are strictly inside the hole: exclude them.
    let wi = (ri2 - d2).sqrt();
    let hole_lo = (s.centre.0 as f64 - wi).floor() as i64; // last kept on the left (<= c − wi)
    let hole_hi = (s.centre.0 as f64 + wi).ceil() as i64; // first kept on the right
    let mut n = 0;
    let left = (lo, hole_lo.min(hi));
    let right = (hole_hi.max(lo), hi);
    if left.0 <= left.1 {
        out[n] = left;
        n += 1;
    }
    if right.0 <= right.1 && right.0 > left.1 {
        out[n] = right;
        n += 1;
    }
    n
}

fn intersect_spans(a: &[(i64, i64)], b: &[(i64, i64)], mut f: impl FnMut(i64, i64)) {
    for &(a0, a1) in a {
        for &(b0, b1) in b {
            let (lo, hi) = (a0.max(b0), a1.min(b1));
            if lo <= hi {
                f(lo, hi);
            }
        }
    }
}

/// Visits every integer point of `shell ∩ window`, row by row.
pub fn shell_points(shell: &Shell, w: &Window, mut visit: impl FnMut(i64, i64)) {
    let r0 = w.r0.max((shell.centre.1 as f64 - shell.rmax).ceil() as i64);
    let r1 =
        w.r1.min((shell.centre.1 as f64 + shell.rmax).floor() as i64);
    let mut sp = [(0, 0); 2];
    for r in r0..=r1 {
        let n = row_spans(shell, r, &mut sp);
        intersect_spans(&sp[..n], &[(w.q0, w.q1)], |lo, hi| {
            for q in lo..=hi {
                visit(q, r);
            }
        });
    }
}

/// Visits every integer point of `a ∩ b ∩ window`, row by row.
pub fn two_shell_points(a: &Shell, b: &Shell, w: &Window, mut visit: impl FnMut(i64, i64)) {
    two_shell_spans(a, b, w, |r, lo, hi| {
        for q in lo..=hi {
            visit(q, r);
        }
    });
}

/// Number of integer points of `a ∩ b ∩ window` other than the points of `exclude`: the
/// count of [`two_shell_points`] without visiting the points one by one.
pub fn two_shell_count(a: &Shell, b: &Shell, w: &Window, exclude: [(i64, i64); 2]) -> u64 {
    let mut n = 0u64;
    two_shell_spans(a, b, w, |r, lo, hi| {
        n += (hi - lo + 1) as u64;
        for (i, &(q, rr)) in exclude.iter().enumerate() {
            let repeated = exclude[..i].contains(&(q, rr));
            if rr == r && (lo..=hi).contains(&q) && !repeated {
                n -= 1;
            }
        }
    });
    n
}

/// The spans `(row, lo, hi)` of the integer points of `a ∩ b ∩ window`, row by row.
fn two_shell_spans(a: &Shell, b: &Shell, w: &Window, mut visit: impl FnMut(i64, i64, i64)) {
    let r0 =
        w.r0.max((a.centre.1 as f64 - a.rmax).ceil() as i64)
            .max((b.centre.1 as f64 - b.rmax).ceil() as i64);
    let r1 =
        w.r1.min((a.centre.1 as f64 + a.rmax).floor() as i64)
            .min((b.centre.1 as f64 + b.rmax).floor() as i64);
    let (mut sa, mut sb) = ([(0, 0); 2], [(0, 0); 2]);
    let mut ab = [(0, 0); 4];
    for r in r0..=r1 {
        let na = row_spans(a, r, &mut sa);
        let nb = row_spans(b, r, &mut sb);
        let mut n = 0;
        intersect_spans(&sa[..na], &sb[..nb], |lo, hi| {
            ab[n] = (lo, hi);
            n += 1;
        });
        intersect_spans(&ab[..n], &[(w.q0, w.q1)], |lo, hi| visit(r, lo, hi));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn in_shell(s: &Shell, q: i64, r: i64) -> bool {
        let d = (((q - s.centre.0) as f64).powi(2) + ((r - s.centre.1) as f64).powi(2)).sqrt();
        d >= s.rmin && d <= s.rmax
    }

    proptest! {
        #[test]
        fn shells_match_brute_force(cx in -3i64..3, cy in -3i64..3, rmin in 0.0f64..4.0, dr in 0.0f64..5.0,
                                     ex in -3i64..3, ey in -3i64..3, rmin2 in 0.0f64..4.0, dr2 in 0.0f64..5.0, k in 2u32..8) {
            let a = Shell { centre: (cx, cy), rmin, rmax: rmin + dr };
            let b = Shell { centre: (ex, ey), rmin: rmin2, rmax: rmin2 + dr2 };
            let w = Window::second_pin(k);
            let mut got = vec![];
            shell_points(&a, &w, |q, r| got.push((q, r)));
            let mut want = vec![];
            let mut want2 = vec![];
            for r in w.r0..=w.r1 { for q in w.q0..=w.q1 {
                if in_shell(&a, q, r) { want.push((q, r)); if in_shell(&b, q, r) { want2.push((q, r)); } }
            }}
            prop_assert_eq!(&got, &want);
            let mut got2 = vec![];
            two_shell_points(&a, &b, &w, |q, r| got2.push((q, r)));
            for exclude in [[(0, 0), (ex, ey)], [(0, 0), (0, 0)], [(cx, cy), (cx + 1, cy)]] {
                let kept = want2.iter().filter(|p| !exclude.contains(p)).count() as u64;
                prop_assert_eq!(two_shell_count(&a, &b, &w, exclude), kept);
            }
            prop_assert_eq!(got2, want2);
        }
    }

    #[test]
    fn third_pin_window_fits_plate() {
        let w = Window::third_pin(5, (3, -2));
        assert_eq!((w.q0, w.q1, w.r0, w.r1), (-1, 4, -4, 2));
    }
}
