//! The quadratic reference for [`super::dominance_pairs`].

/// Appends to `out` every pair `(i, j)` such that `points[i]` dominates `thresholds[j]`
/// (`points[i][k] >= thresholds[j][k]` for every `k`), by testing all `n * m` pairs.
///
/// Pairs come out in lexicographic order of `(i, j)`. This is the test oracle of
/// [`super::dominance_pairs`] and the baseline of its benchmark.
///
/// # Panics
///
/// If either slice has more than `u32::MAX` elements (indices are reported as `u32`).
///
/// ```
/// use pingrip_planner::twins::dominance_pairs_brute;
///
/// let mut out = Vec::new();
/// dominance_pairs_brute(&[[2.0, 2.0, 2.0]], &[[2.0, 2.0, 2.0], [3.0, 0.0, 0.0]], &mut out);
/// assert_eq!(out, vec![(0, 0)]);
/// ```
pub fn dominance_pairs_brute(
    points: &[[f64; 3]],
    thresholds: &[[f64; 3]],
    out: &mut Vec<(u32, u32)>,
) {
    assert!(
        u32::try_from(points.len()).is_ok() && u32::try_from(thresholds.len()).is_ok(),
        "dominance_pairs_brute: more than u32::MAX points or thresholds"
    );
    for (i, p) in (0u32..).zip(points) {
        for (j, t) in (0u32..).zip(thresholds) {
            if p[0] >= t[0] && p[1] >= t[1] && p[2] >= t[2] {
                out.push((i, j));
            }
        }
    }
}
