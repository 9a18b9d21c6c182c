//! Divide and conquer on the first coordinate.

use super::dominance_pairs_brute;
use super::presort::{Item, MAX_INPUTS, Presorted, RED};
use super::sweep::SweepList;

/// Ranges of at most this many items are solved by direct comparison.
const LEAF: u32 = 24;

/// The brute force costs about `n m` steps, the divide and conquer about
/// `BRUTE_FACTOR (n + m) log2(n + m)` steps of the brute force's size (measured with
/// `benches/dominance.rs`); calls below the crossing go to the brute force.
const BRUTE_FACTOR: u64 = 8;

/// Whether the brute force is the faster choice for `n` points and `m` thresholds: small
/// calls (about 100 × 100 and below) and very lopsided ones (a few points, many
/// thresholds).
fn brute_is_faster(n: usize, m: usize) -> bool {
    let (n, m) = (n as u64, m as u64);
    let total = n + m;
    let log = u64::from(u64::BITS - total.leading_zeros());
    n.saturating_mul(m) <= BRUTE_FACTOR * total * log
}

/// Appends to `out` every pair `(i, j)` such that `points[i]` dominates `thresholds[j]`
/// (`points[i][k] >= thresholds[j][k]` for `k = 0, 1, 2`), in no particular order.
///
/// Output-sensitive divide and conquer (Preparata & Shamos pp. 357–363): `O(N log N + s)`
/// time for `N = points.len() + thresholds.len()` and `s` pairs, `O(N)` extra space
/// beside `out`. The result equals [`super::dominance_pairs_brute`] as a set, ties and
/// duplicates included; inputs with a NaN coordinate take part in no pair. Small and very
/// lopsided calls, where it is faster, are answered by the brute force.
///
/// # Panics
///
/// If `points.len() + thresholds.len() > 2^31 - 1`.
///
/// ```
/// use pingrip_planner::twins::dominance_pairs;
///
/// // A pose on an edge of a triangle is inside it: ties count.
/// let mut out = vec![(7, 7)];
/// dominance_pairs(&[[0.0, 1.0, -1.0]], &[[0.0, 0.0, -1.0]], &mut out);
/// assert_eq!(out, vec![(7, 7), (0, 0)]); // appended
/// ```
pub fn dominance_pairs(points: &[[f64; 3]], thresholds: &[[f64; 3]], out: &mut Vec<(u32, u32)>) {
    let total = points.len().saturating_add(thresholds.len());
    assert!(
        total <= MAX_INPUTS,
        "dominance_pairs: {total} inputs, at most {MAX_INPUTS} supported"
    );
    if brute_is_faster(points.len(), thresholds.len()) {
        dominance_pairs_brute(points, thresholds, out);
    } else {
        divide_and_conquer(points, thresholds, out);
    }
}

/// The divide and conquer proper, for any input size (the tests call it directly).
pub(super) fn divide_and_conquer(
    points: &[[f64; 3]],
    thresholds: &[[f64; 3]],
    out: &mut Vec<(u32, u32)>,
) {
    if points.is_empty() || thresholds.is_empty() {
        return;
    }
    let Presorted {
        items,
        mut by_y,
        mut by_z,
    } = Presorted::new(points, thresholds);
    let len = items.len();
    let mut state = Recursion {
        items: &items,
        list: SweepList::new(&items),
        scratch: vec![0; len],
        out,
    };
    state.solve(0, len as u32, &mut by_y, &mut by_z);
}

/// Shared state of one call; the rank slices are passed down separately.
struct Recursion<'a> {
    items: &'a [Item],
    list: SweepList,
    scratch: Vec<u32>,
    out: &'a mut Vec<(u32, u32)>,
}

impl Recursion<'_> {
    /// Reports all pairs among ranks `lo..hi`; `by_y`, `by_z` hold exactly those ranks
    /// (tagged with [`RED`]).
    fn solve(&mut self, lo: u32, hi: u32, by_y: &mut [u32], by_z: &mut [u32]) {
        if hi - lo <= LEAF {
            self.leaf(lo, hi);
            return;
        }
        let mid = lo + (hi - lo) / 2;
        self.list.cross(by_y, by_z, mid, self.out);
        let split = (mid - lo) as usize;
        stable_partition(by_y, mid, &mut self.scratch);
        stable_partition(by_z, mid, &mut self.scratch);
        let (y_left, y_right) = by_y.split_at_mut(split);
        let (z_left, z_right) = by_z.split_at_mut(split);
        self.solve(lo, mid, y_left, z_left);
        self.solve(mid, hi, y_right, z_right);
    }

    /// Direct comparison: a red rank dominates a blue rank on the first coordinate
    /// exactly when it is the larger rank.
    fn leaf(&mut self, lo: u32, hi: u32) {
        let range = &self.items[lo as usize..hi as usize];
        for (i, red) in range.iter().enumerate() {
            if !red.red {
                continue;
            }
            for blue in &range[..i] {
                if !blue.red && red.y >= blue.y && red.z >= blue.z {
                    self.out.push((red.id, blue.id));
                }
            }
        }
    }
}

/// Moves the tagged ranks `< mid` of `ranks` to its front, keeping the order within each
/// part.
fn stable_partition(ranks: &mut [u32], mid: u32, scratch: &mut [u32]) {
    let mut front = 0;
    let mut back = 0;
    for i in 0..ranks.len() {
        let r = ranks[i];
        if r & !RED < mid {
            ranks[front] = r;
            front += 1;
        } else {
            scratch[back] = r;
            back += 1;
        }
    }
    ranks[front..].copy_from_slice(&scratch[..back]);
}
