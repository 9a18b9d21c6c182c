//! Presorting for the divide and conquer: one sort per coordinate, done once.
//!
//! Red points and blue thresholds are merged into one array of [`Item`]s sorted by the
//! first coordinate, and an item is named by its position (its *rank*) in that order.
//! At equal first coordinate blue items come before red ones, so for a red rank `r` and
//! a blue rank `b`, `red.x >= blue.x` holds exactly when `r > b`: ties on the first
//! coordinate never depend on where the recursion splits.
//!
//! Each sort orders plain `(u64 key, u32 tag)` pairs, the key being the coordinate's
//! order-preserving integer image ([`order_key`]) and the tag carrying the colour in its
//! top bit, so that comparisons never chase pointers.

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
    /// All ranks sorted by second coordinate, blue before red on ties, tagged with
    /// [`RED`] for red items.
    pub by_y: Vec<u32>,
    /// All ranks sorted by third coordinate, tagged with [`RED`] for red items.
    pub by_z: Vec<u32>,
}

/// Top bit of a tag: set for red. Tags carry an input id (in `Presorted::new`) or a rank
/// (in `by_y` and `by_z`), so the colour is known without looking the item up.
pub(super) const RED: u32 = 1 << 31;

/// Largest number of inputs: tags keep the colour in their top bit.
pub(super) const MAX_INPUTS: usize = (RED - 1) as usize;

/// `v` with `-0.0` mapped to `0.0`, so that equal values compare equal everywhere.
fn canonical(v: f64) -> f64 {
    v + 0.0
}

/// An integer whose order is the numeric order of the non-NaN value `v`.
fn order_key(v: f64) -> u64 {
    let bits = canonical(v).to_bits();
    if bits >> 63 == 1 {
        !bits
    } else {
        bits | 1 << 63
    }
}

/// Whether any coordinate is NaN: such an input takes part in no pair.
fn has_nan(c: &[f64; 3]) -> bool {
    c.iter().any(|v| v.is_nan())
}

/// `(key, tag)` pairs sorted: by key, then blue before red, then by the rest of the tag.
fn sorted(mut keyed: Vec<(u64, u32)>) -> Vec<(u64, u32)> {
    keyed.sort_unstable();
    keyed
}

impl Presorted {
    /// Merges and sorts the inputs, leaving out every input with a NaN coordinate. At
    /// most [`MAX_INPUTS`] inputs in total.
    pub(super) fn new(points: &[[f64; 3]], thresholds: &[[f64; 3]]) -> Self {
        let tagged = (points.iter().zip(0u32..).map(|(c, id)| (c, id | RED)))
            .chain(thresholds.iter().zip(0u32..));
        let by_x = sorted(
            tagged
                .filter(|(c, _)| !has_nan(c))
                .map(|(c, tag)| (order_key(c[0]), tag))
                .collect(),
        );
        let items: Vec<Item> = by_x
            .iter()
            .map(|&(_, tag)| {
                let (id, red) = (tag & !RED, tag & RED != 0);
                let c = if red {
                    points[id as usize]
                } else {
                    thresholds[id as usize]
                };
                Item {
                    y: canonical(c[1]),
                    z: canonical(c[2]),
                    id,
                    red,
                }
            })
            .collect();
        drop(by_x);
        let tag = |rank: u32, it: &Item| rank | if it.red { RED } else { 0 };
        let by_y = sorted(
            (0u32..)
                .zip(&items)
                .map(|(rank, it)| (order_key(it.y), tag(rank, it)))
                .collect(),
        );
        let by_y = by_y.into_iter().map(|(_, tag)| tag).collect();
        let by_z = sorted(
            (0u32..)
                .zip(&items)
                .map(|(rank, it)| (order_key(it.z), tag(rank, it)))
                .collect(),
        );
        let by_z = by_z.into_iter().map(|(_, tag)| tag).collect();
        Self { items, by_y, by_z }
    }
}

#[cfg(test)]
mod tests {
    use super::order_key;

    #[test]
    fn order_key_is_monotone_and_merges_zeros() {
        let values = [
            f64::NEG_INFINITY,
            -1e300,
            -1.0,
            -f64::MIN_POSITIVE,
            0.0,
            5e-324,
            1.0,
            f64::INFINITY,
        ];
        for w in values.windows(2) {
            assert!(order_key(w[0]) < order_key(w[1]), "{} vs {}", w[0], w[1]);
        }
        assert_eq!(order_key(-0.0), order_key(0.0));
    }
}
