//! Merging a job's shards into the unsharded grasp order. A shard arrives as pieces
//! (the grasp slices of its batches, still in shared memory, or a shard read from the
//! store); the merge copies each feasible grasp once, into the merged list.
use pingrip_planner::Grasp;

/// The feasible grasps of a job's shards (each a list of pieces, in order) in the
/// unsharded order: a stable sort on the work-unit index (`Grasp::quadruple`).
///
/// Shards already in unit order (as the enumeration emits them) are merged run by run:
/// the grasps of one unit are contiguous, so a run costs one comparison and one slice
/// copy, not one per grasp. A unit belongs to one shard, so ties keep their order
/// either way.
pub fn merge_feasible(shards: &[Vec<&[Grasp]>]) -> Vec<Grasp> {
    let shards: Vec<Vec<&[Grasp]>> = shards
        .iter()
        .map(|s| s.iter().copied().filter(|p| !p.is_empty()).collect())
        .collect();
    let sorted = shards.iter().all(|s| {
        s.iter()
            .flat_map(|p| p.iter())
            .is_sorted_by_key(|g| g.quadruple)
    });
    if sorted {
        return merged_runs(&shards);
    }
    let mut all: Vec<Grasp> = shards
        .iter()
        .flatten()
        .flat_map(|p| p.iter())
        .filter(|g| g.feasible())
        .copied()
        .collect();
    all.sort_by_key(|g| g.quadruple);
    all
}

/// The feasible grasps of shards in unit order, merged run by run.
fn merged_runs(shards: &[Vec<&[Grasp]>]) -> Vec<Grasp> {
    let mut order = Vec::with_capacity(shards.iter().flatten().map(|p| p.len()).sum());
    // Per shard: (piece, index in the piece) of its next grasp.
    let mut at = vec![(0usize, 0usize); shards.len()];
    loop {
        // The first shard whose next grasp has the smallest unit (earlier shards first
        // on ties).
        let mut best: Option<(usize, u32)> = None;
        for (i, s) in shards.iter().enumerate() {
            if let Some(p) = s.get(at[i].0) {
                let q = p[at[i].1].quadruple;
                if best.is_none_or(|(_, b)| q < b) {
                    best = Some((i, q));
                }
            }
        }
        let Some((i, q)) = best else { break };
        let (piece, from) = at[i];
        let p = shards[i][piece];
        let len = p[from..]
            .iter()
            .position(|g| g.quadruple != q)
            .unwrap_or(p.len() - from);
        let run = &p[from..from + len];
        if run.iter().all(Grasp::feasible) {
            order.extend_from_slice(run);
        } else {
            order.extend(run.iter().filter(|g| g.feasible()));
        }
        at[i] = if from + len == p.len() {
            (piece + 1, 0)
        } else {
            (piece, from + len)
        };
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;
    use pingrip_planner::Reason;

    /// A feasible grasp with awkward floats.
    fn sample() -> Grasp {
        Grasp {
            bottom: 2,
            mu: [0.3, 0.3, 0.4],
            theta: std::f64::consts::PI,
            delta: 2.0 / 7.0,
            ..Grasp::default()
        }
    }

    /// `merge_feasible` of whole shards, each one piece.
    fn merge_shards(shards: &[Vec<Grasp>]) -> Vec<Grasp> {
        let pieces: Vec<Vec<&[Grasp]>> = shards.iter().map(|s| vec![s.as_slice()]).collect();
        merge_feasible(&pieces)
    }

    fn infeasible(mut g: Grasp) -> Grasp {
        g.feasibility.reason = Reason::PinHitsPart { pin: 2 };
        g
    }

    #[test]
    fn merging_sorted_and_unsorted_shards_is_a_stable_sort_of_the_feasible() {
        let g = |quadruple: u32, mu: f64| Grasp {
            quadruple,
            mu: [mu; 3],
            ..sample()
        };
        let a = vec![g(0, 1.0), g(2, 1.0), g(2, 2.0), g(4, 1.0)];
        let b = vec![g(1, 1.0), g(3, 1.0), g(3, 2.0), g(5, 1.0)];
        let mut want: Vec<Grasp> = a.iter().chain(&b).copied().collect();
        want.sort_by_key(|g| g.quadruple);
        assert_eq!(merge_shards(&[a.clone(), b.clone()]), want);
        let mut c = b.clone();
        c.reverse();
        let mut want: Vec<Grasp> = a.iter().chain(&c).copied().collect();
        want.sort_by_key(|g| g.quadruple);
        assert_eq!(merge_shards(&[a.clone(), c.clone()]), want);
        // Infeasible grasps are left out, sorted or not.
        c[1] = infeasible(c[1]);
        want.retain(|w| *w != b[2]);
        assert_eq!(merge_shards(&[a, c]), want);
        assert_eq!(merge_shards(&[]), Vec::<Grasp>::new());
    }

    #[test]
    fn run_merge_of_random_unit_shards_is_the_stable_sort() {
        // Unit q goes to shard q % n, with a random run length (0 included); each grasp
        // carries its position in the unsharded order, so order is checked too. The
        // same shards cut into random pieces (empty ones included) merge the same. A
        // random quarter of the grasps is infeasible and must be left out.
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
            let mut at = 0;
            for q in 0..next(12) as u32 {
                for _ in 0..next(5) {
                    let mut g = Grasp {
                        quadruple: q,
                        x: at as f64,
                        ..sample()
                    };
                    at += 1;
                    if next(4) == 0 {
                        g = infeasible(g);
                    } else {
                        want.push(g);
                    }
                    shards[q as usize % n].push(g);
                }
            }
            let pieces: Vec<Vec<&[Grasp]>> = shards
                .iter()
                .map(|s| {
                    let mut rest = s.as_slice();
                    let mut out = Vec::new();
                    while !rest.is_empty() || next(3) == 0 {
                        let (a, b) = rest.split_at((next(4) as usize).min(rest.len()));
                        out.push(a);
                        rest = b;
                    }
                    out
                })
                .collect();
            assert_eq!(merge_feasible(&pieces), want, "in pieces");
            assert_eq!(merge_shards(&shards), want);
            // Out of order within a shard: the sort path gives the same.
            let mut reversed = shards.clone();
            reversed.iter_mut().for_each(|s| s.reverse());
            let mut want_sorted: Vec<Grasp> = reversed
                .iter()
                .flatten()
                .filter(|g| g.feasible())
                .copied()
                .collect();
            want_sorted.sort_by_key(|g| g.quadruple);
            assert_eq!(merge_shards(&reversed), want_sorted, "unsorted shards");
        }
    }
}
