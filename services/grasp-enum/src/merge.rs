//! Merging the shards of a job back into the unsharded order: a stable sort on the
//! quadruple index. Shards arrive in pieces (their batches, in order).
//!
//! The merge is computed once, as [`Run`]s, and applied to the grasps and to anything
//! else held per grasp in the same pieces (graph-build's regions, computed while the
//! shards arrive).
use pingrip_planner::grasp::Grasp;

/// Consecutive grasps of one piece that come next in the merged order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Run {
    /// Shard (position in the merged list of shards).
    pub shard: usize,
    /// Piece of that shard.
    pub piece: usize,
    /// First grasp of the run in the piece.
    pub from: usize,
    /// Number of grasps.
    pub len: usize,
}

/// The merged order of `shards` (each in its pieces) as runs, or `None` when a shard is
/// not in quadruple order (only a sort merges those: [`merge_shard_pieces`]).
///
/// Shards in quadruple order (as the enumeration emits them) merge run by run: the
/// grasps of one quadruple are contiguous, so a run is one copy, not a comparison per
/// grasp. A quadruple belongs to one shard, so ties keep their order either way. Within
/// a piece the runs come in increasing `from`, so each piece is read front to back.
pub fn merge_runs(shards: &[&[Vec<Grasp>]]) -> Option<Vec<Run>> {
    let sorted = shards.iter().all(|s| {
        let mut last = 0;
        s.iter().flatten().all(|g| {
            let ok = g.quadruple >= last;
            last = g.quadruple;
            ok
        })
    });
    if !sorted {
        return None;
    }
    // Per shard: (piece, index in the piece) of its next grasp, past empty pieces.
    let skip_empty = |s: &[Vec<Grasp>], mut at: (usize, usize)| {
        while at.0 < s.len() && at.1 == s[at.0].len() {
            at = (at.0 + 1, 0);
        }
        at
    };
    let mut at: Vec<(usize, usize)> = shards.iter().map(|s| skip_empty(s, (0, 0))).collect();
    let mut runs = Vec::new();
    loop {
        // The first shard whose next grasp has the smallest quadruple (earlier shards
        // first on ties).
        let mut best: Option<(usize, u32)> = None;
        for (i, s) in shards.iter().enumerate() {
            if let Some(p) = s.get(at[i].0)
                && best.is_none_or(|(_, q)| p[at[i].1].quadruple < q)
            {
                best = Some((i, p[at[i].1].quadruple));
            }
        }
        let Some((i, q)) = best else { break };
        let (piece, from) = at[i];
        let rest = &shards[i][piece][from..];
        let len = rest
            .iter()
            .position(|g| g.quadruple != q)
            .unwrap_or(rest.len());
        runs.push(Run {
            shard: i,
            piece,
            from,
            len,
        });
        at[i] = skip_empty(shards[i], (piece, from + len));
    }
    Some(runs)
}

/// The elements of `runs`, copied out of `shards` in run order.
pub fn gather<T: Clone>(runs: &[Run], shards: &[&[Vec<T>]]) -> Vec<T> {
    let mut out = Vec::with_capacity(runs.iter().map(|r| r.len).sum());
    for r in runs {
        out.extend_from_slice(&shards[r.shard][r.piece][r.from..r.from + r.len]);
    }
    out
}

/// The elements of `runs`, moved out of `shards` in run order (each piece is read front
/// to back, as [`merge_runs`] guarantees). Elements that no run names are dropped.
pub fn gather_owned<T>(runs: &[Run], shards: Vec<Vec<Vec<T>>>) -> Vec<T> {
    let mut pieces: Vec<Vec<(usize, std::vec::IntoIter<T>)>> = shards
        .into_iter()
        .map(|s| s.into_iter().map(|p| (0, p.into_iter())).collect())
        .collect();
    let mut out = Vec::with_capacity(runs.iter().map(|r| r.len).sum());
    for r in runs {
        let (next, it) = &mut pieces[r.shard][r.piece];
        // A run starting past the piece's read position skips what lies between.
        let skip = r.from.saturating_sub(*next);
        out.extend(it.by_ref().skip(skip).take(r.len));
        *next = r.from + r.len;
    }
    out
}

/// Merges shards into the unsharded order (see [`merge_shard_pieces`]).
pub fn merge_shards(shards: impl IntoIterator<Item = Vec<Grasp>>) -> Vec<Grasp> {
    merge_shard_pieces(shards.into_iter().map(|s| vec![s]).collect())
}

/// [`merge_shards`] for shards held in pieces: the grasps are moved once, into the
/// merged list, without first joining each shard's pieces.
pub fn merge_shard_pieces(shards: Vec<Vec<Vec<Grasp>>>) -> Vec<Grasp> {
    let refs: Vec<&[Vec<Grasp>]> = shards.iter().map(Vec::as_slice).collect();
    match merge_runs(&refs) {
        Some(runs) => gather_owned(&runs, shards),
        None => {
            let mut all: Vec<Grasp> = shards.into_iter().flatten().flatten().collect();
            all.sort_by_key(|g| g.quadruple);
            all
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::convert::tests::sample;

    #[test]
    fn merging_sorted_and_unsorted_shards_is_a_stable_sort() {
        let g = |quadruple: u32, mu: f64| Grasp {
            quadruple,
            mu: [mu; 3],
            ..sample()
        };
        let a = vec![g(0, 1.0), g(2, 1.0), g(2, 2.0), g(4, 1.0)];
        let b = vec![g(1, 1.0), g(3, 1.0), g(3, 2.0), g(5, 1.0)];
        let mut want: Vec<Grasp> = a.iter().chain(&b).cloned().collect();
        want.sort_by_key(|g| g.quadruple);
        assert_eq!(merge_shards([a.clone(), b.clone()]), want);
        let mut c = b.clone();
        c.reverse();
        let mut want: Vec<Grasp> = a.iter().chain(&c).cloned().collect();
        want.sort_by_key(|g| g.quadruple);
        assert_eq!(merge_shards([a, c.clone()]), want);
        assert_eq!(merge_shards(Vec::<Vec<Grasp>>::new()), Vec::<Grasp>::new());
        // Out of quadruple order: no runs, the sort merges.
        assert_eq!(merge_runs(&[&[c.clone()][..]]), None);
    }

    #[test]
    fn run_merge_of_random_quadruple_shards_is_the_stable_sort() {
        // Quadruple q goes to shard q % n, with a random run length (0 included); each
        // grasp carries its position in the unsharded order, so order is checked too.
        // The same shards cut into random pieces (empty ones included) merge the same.
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = |m: u64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state % m
        };
        for _ in 0..2000 {
            let n = 1 + next(4) as usize;
            let mut shards = vec![Vec::new(); n];
            let mut want = Vec::new();
            for q in 0..next(12) as u32 {
                for _ in 0..next(5) {
                    let g = Grasp {
                        quadruple: q,
                        x: want.len() as f64,
                        ..sample()
                    };
                    want.push(g.clone());
                    shards[q as usize % n].push(g);
                }
            }
            let pieces: Vec<Vec<Vec<Grasp>>> = shards
                .iter()
                .map(|s| {
                    let mut rest = s.as_slice();
                    let mut out = Vec::new();
                    while !rest.is_empty() || next(3) == 0 {
                        let (a, b) = rest.split_at((next(4) as usize).min(rest.len()));
                        out.push(a.to_vec());
                        rest = b;
                    }
                    out
                })
                .collect();
            // The runs applied to the grasps (copied) and to a value per grasp held in
            // the same pieces (moved) give the merged order too.
            let refs: Vec<&[Vec<Grasp>]> = pieces.iter().map(Vec::as_slice).collect();
            let runs = merge_runs(&refs).expect("shards in quadruple order");
            assert_eq!(gather(&runs, &refs), want, "gathered");
            let xs: Vec<Vec<Vec<f64>>> = pieces
                .iter()
                .map(|s| s.iter().map(|p| p.iter().map(|g| g.x).collect()).collect())
                .collect();
            let want_x: Vec<f64> = want.iter().map(|g| g.x).collect();
            assert_eq!(gather_owned(&runs, xs), want_x, "values moved along");
            assert_eq!(merge_shard_pieces(pieces), want, "in pieces");
            assert_eq!(merge_shards(shards), want);
        }
    }
}
