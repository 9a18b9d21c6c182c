//! Presorting for the divide and conquer: one sort per coordinate, done once.
//!
//! Red points and blue thresholds are merged into one array of [`Item`]s sorted by the
//! first coordinate, and an item is named by its position (its *rank*) in that order.
//! At equal first coordinate blue items come before red ones, so for a red rank `r` and
//! a blue rank `b`, `red.x >= blue.x` holds exactly when `r > b`: ties on the first
//! coordinate never depend on where the recursion splits.

use std::cmp::Ordering;

/// One input, red (a point) or blue (a threshold), in first-coordinate order.
#[derive(Debug, Clone, Copy)]
pub(super) struct Item {
    /// Second coordinate, canonical (no `-0.0`, never NaN).
    pub y: f64,
    /// Third coordinate, canonical (no `-0.0`, never NaN).
    pub z: f64,
    /// Index into the caller's `points` (red) or `thresholds` (blue) slice.
    pub id: u32,
    /// `true` for a point, `false` for a threshold.
    pub red: bool,
}

/// The presorted input of one [`super::dominance_pairs`] call.
#[derive(Debug)]
pub(super) struct Presorted {
    /// Items in first-coordinate order (blue before red on ties); the index is the rank.
    pub items: Vec<Item>,
    /// All ranks sorted by second coordinate, blue before red on ties.
    pub by_y: Vec<u32>,
    /// All ranks sorted by third coordinate.
    pub by_z: Vec<u32>,
}

/// `v` with `-0.0` mapped to `0.0`, so that `f64::total_cmp` agrees with `>=`.
fn canonical(v: f64) -> f64 {
    v + 0.0
}

/// Whether any coordinate is NaN: such an input takes part in no pair.
fn has_nan(c: &[f64; 3]) -> bool {
    c.iter().any(|v| v.is_nan())
}

/// Blue (`false`) before red (`true`) on equal keys.
fn colour_order(a: bool, b: bool) -> Ordering {
    a.cmp(&b)
}

impl Presorted {
    /// Merges and sorts the inputs, leaving out every input with a NaN coordinate.
    pub(super) fn new(points: &[[f64; 3]], thresholds: &[[f64; 3]]) -> Self {
        let mut keyed: Vec<(f64, Item)> = Vec::with_capacity(points.len() + thresholds.len());
        let tagged = points
            .iter()
            .zip(0u32..)
            .map(|(c, id)| (c, id, true))
            .chain(thresholds.iter().zip(0u32..).map(|(c, id)| (c, id, false)));
        for (c, id, red) in tagged {
            if !has_nan(c) {
                let item = Item {
                    y: canonical(c[1]),
                    z: canonical(c[2]),
                    id,
                    red,
                };
                keyed.push((canonical(c[0]), item));
            }
        }
        keyed.sort_unstable_by(|(xa, a), (xb, b)| {
            xa.total_cmp(xb)
                .then(colour_order(a.red, b.red))
                .then(a.id.cmp(&b.id))
        });
        let items: Vec<Item> = keyed.into_iter().map(|(_, item)| item).collect();
        let count = u32::try_from(items.len()).unwrap_or(u32::MAX);
        let mut by_y: Vec<u32> = (0..count).collect();
        by_y.sort_unstable_by(|&a, &b| {
            let (ia, ib) = (&items[a as usize], &items[b as usize]);
            ia.y.total_cmp(&ib.y)
                .then(colour_order(ia.red, ib.red))
                .then(a.cmp(&b))
        });
        let mut by_z: Vec<u32> = (0..count).collect();
        by_z.sort_unstable_by(|&a, &b| {
            items[a as usize]
                .z
                .total_cmp(&items[b as usize].z)
                .then(a.cmp(&b))
        });
        Self { items, by_y, by_z }
    }
}
