//! 3-D dominance pairs between two point sets ("red" points and "blue" thresholds).
//!
//! A point `p` *dominates* a threshold `t` when `p[k] >= t[k]` for `k = 0, 1, 2`
//! (inclusive on every coordinate). In the manipulation graph a point is an object pose
//! written as its three coordinates along the inward edge normals of a family of
//! homothetic triangles, and a threshold is one triangle's three edge offsets, so
//! "point inside triangle" is exactly "point dominates threshold".
//!
//! [`dominance_pairs`] is the divide-and-conquer merge algorithm of Preparata & Shamos
//! (*Computational Geometry*, pp. 357–363): split on the first coordinate, report the
//! pairs that straddle the split with a 2-D sweep, recurse on both halves. With one
//! presort per coordinate and stable partitions on the way down it runs in
//! `O(N log N + s)` time for `N = n + m` inputs and `s` reported pairs, and needs `O(N)`
//! extra space beside the output. [`dominance_pairs_brute`] is the `O(n m)` reference.
//!
//! Both functions agree exactly, ties included: `-0.0` equals `0.0`, infinities compare
//! as usual, and a coordinate that is NaN never dominates nor is dominated (`NaN >= x`
//! is false), so such inputs simply take part in no pair.
//!
//! ```
//! use pingrip_planner::twins::{dominance_pairs, dominance_pairs_brute};
//!
//! let points = [[1.0, 1.0, 1.0], [0.0, 2.0, 0.0]];
//! let thresholds = [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [0.0, 2.0, 0.5]];
//! let mut fast = Vec::new();
//! dominance_pairs(&points, &thresholds, &mut fast);
//! fast.sort_unstable();
//! assert_eq!(fast, vec![(0, 0), (0, 1), (1, 0)]);
//!
//! let mut slow = Vec::new();
//! dominance_pairs_brute(&points, &thresholds, &mut slow);
//! slow.sort_unstable();
//! assert_eq!(fast, slow);
//! ```

mod brute;
mod divide;
mod presort;
mod sweep;
#[cfg(test)]
mod tests;

pub use brute::dominance_pairs_brute;
pub use divide::dominance_pairs;
