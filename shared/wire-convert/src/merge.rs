//! Merging a job's shards into the unsharded grasp order, from planner grasps and wire
//! records alike, and reading the result in place for the graph build ([`Item`]).
use pingrip_planner::graph::input::{GraphGrasp, PinCell};
use pingrip_planner::grasp::Grasp;
use pingrip_wire::pipeline::GraspDetail;
use rayon::prelude::*;

use crate::grasp::from_detail;

/// Below this many grasps the merge copies on the calling thread only.
const PARALLEL_COPY_MIN: usize = 2048;

/// One piece of a shard for [`merge_feasible`]: planner grasps (batches converted on
/// arrival, or a shard read from the store), or wire records still in a received
/// sample, converted by the merge itself.
#[derive(Debug, Clone, Copy)]
pub enum Piece<'a> {
    /// Planner grasps.
    Grasps(&'a [Grasp]),
    /// Wire records.
    Wire(&'a [GraspDetail]),
}

/// One grasp of a [`Piece`]: what [`merged_items`] orders and the graph build reads in
/// place ([`GraphGrasp`]: the same fields as its [`from_detail`] form).
#[derive(Debug, Clone, Copy)]
pub enum Item<'a> {
    /// A planner grasp.
    Grasp(&'a Grasp),
    /// A wire record.
    Wire(&'a GraspDetail),
}

/// The field `$f` of an [`Item`], planner grasp or wire record alike.
macro_rules! field {
    ($item:expr, $f:ident) => {
        match $item {
            Item::Grasp(g) => g.$f,
            Item::Wire(d) => d.$f,
        }
    };
}

impl GraphGrasp for Item<'_> {
    fn bottom(&self) -> u32 {
        field!(self, bottom)
    }
    fn cells(&self) -> [PinCell; 3] {
        match self {
            Item::Grasp(g) => g.cells(),
            Item::Wire(d) => d.pins.map(|p| PinCell {
                q: p.q,
                r: p.r,
                h: p.h,
                face: p.face,
            }),
        }
    }
    fn mu(&self) -> [f64; 3] {
        field!(self, mu)
    }
    fn theta(&self) -> f64 {
        field!(self, theta)
    }
    fn x(&self) -> f64 {
        field!(self, x)
    }
    fn y(&self) -> f64 {
        field!(self, y)
    }
    fn delta(&self) -> f64 {
        field!(self, delta)
    }
}

impl Item<'_> {
    fn quadruple(self) -> u32 {
        field!(self, quadruple)
    }

    fn feasible(self) -> bool {
        match self {
            Item::Grasp(g) => g.feasibility.feasible,
            Item::Wire(d) => d.feasible != 0,
        }
    }

    fn to_grasp(self) -> Grasp {
        match self {
            Item::Grasp(g) => g.clone(),
            Item::Wire(d) => from_detail(d),
        }
    }
}

impl<'a> Piece<'a> {
    fn len(self) -> usize {
        match self {
            Piece::Grasps(g) => g.len(),
            Piece::Wire(d) => d.len(),
        }
    }

    fn item(self, i: usize) -> Item<'a> {
        match self {
            Piece::Grasps(g) => Item::Grasp(&g[i]),
            Piece::Wire(d) => Item::Wire(&d[i]),
        }
    }

    fn items(self) -> impl Iterator<Item = Item<'a>> {
        (0..self.len()).map(move |i| self.item(i))
    }
}

/// The feasible grasps of a job's shards (each a list of pieces, in order) in the
/// unsharded order: a stable sort on the quadruple index, each grasp converted or
/// copied once, into the merged list.
///
/// Shards already in quadruple order (as the enumeration emits them) are merged run by
/// run: the grasps of one quadruple are contiguous, so a run costs one comparison, not
/// one per grasp. A quadruple belongs to one shard, so ties keep their order either way.
pub fn merge_feasible(shards: &[Vec<Piece<'_>>]) -> Vec<Grasp> {
    to_grasps(&merged_items(shards))
}

/// The order of [`merge_feasible`] without its copy: the feasible grasps of the shards
/// by reference, in the unsharded order (what the graph build can read in place).
pub fn merged_items<'a>(shards: &[Vec<Piece<'a>>]) -> Vec<Item<'a>> {
    let shards: Vec<Vec<Piece<'_>>> = shards
        .iter()
        .map(|s| s.iter().copied().filter(|p| p.len() > 0).collect())
        .collect();
    let sorted = shards.iter().all(|s| {
        let mut last = 0;
        s.iter().flat_map(|p| p.items()).all(|g| {
            let ok = g.quadruple() >= last;
            last = g.quadruple();
            ok
        })
    });
    if sorted {
        merged_order(&shards)
    } else {
        let mut all: Vec<Item<'_>> = shards
            .iter()
            .flatten()
            .flat_map(|p| p.items())
            .filter(|g| g.feasible())
            .collect();
        all.sort_by_key(|g| g.quadruple());
        all
    }
}

/// The planner grasps of `order`, each converted or copied once, on the calling thread
/// only (graph-build after a publish: the other core is the client's).
pub fn to_grasps_here(order: &[Item<'_>]) -> Vec<Grasp> {
    order.iter().map(|g| g.to_grasp()).collect()
}

/// The planner grasps of `order`, each converted or copied once.
pub fn to_grasps(order: &[Item<'_>]) -> Vec<Grasp> {
    // The copy goes to memory no cache holds (graph-build: 1.3 MB for the demo's job), so
    // splitting it over both cores shortens the merge (BENCHMARKS.md, "IPC").
    if order.len() < PARALLEL_COPY_MIN {
        return to_grasps_here(order);
    }
    let mut all = Vec::new();
    order
        .par_iter()
        .with_min_len(PARALLEL_COPY_MIN / 2)
        .map(|g| g.to_grasp())
        .collect_into_vec(&mut all);
    all
}

/// The feasible grasps of shards in quadruple order, merged run by run.
fn merged_order<'a>(shards: &[Vec<Piece<'a>>]) -> Vec<Item<'a>> {
    let mut order = Vec::with_capacity(shards.iter().flatten().map(|p| p.len()).sum());
    // Per shard: (piece, index in the piece) of its next grasp.
    let mut at = vec![(0usize, 0usize); shards.len()];
    loop {
        // The first shard whose next grasp has the smallest quadruple (earlier shards
        // first on ties).
        let mut best: Option<(usize, u32)> = None;
        for (i, s) in shards.iter().enumerate() {
            if let Some(p) = s.get(at[i].0) {
                let q = p.item(at[i].1).quadruple();
                if best.is_none_or(|(_, b)| q < b) {
                    best = Some((i, q));
                }
            }
        }
        let Some((i, q)) = best else { break };
        let (piece, from) = at[i];
        let p = shards[i][piece];
        let len = (from..p.len())
            .position(|k| p.item(k).quadruple() != q)
            .unwrap_or(p.len() - from);
        order.extend(
            (from..from + len)
                .map(|k| p.item(k))
                .filter(|g| g.feasible()),
        );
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
    use crate::grasp::tests::sample;
    use crate::to_detail;
    use pingrip_planner::grasp::feasibility::Feasibility;

    /// `merge_feasible` of whole shards, each one piece of planner grasps.
    fn merge_shards(shards: &[Vec<Grasp>]) -> Vec<Grasp> {
        let pieces: Vec<Vec<Piece<'_>>> = shards.iter().map(|s| vec![Piece::Grasps(s)]).collect();
        merge_feasible(&pieces)
    }

    fn infeasible(g: Grasp) -> Grasp {
        Grasp {
            feasibility: Feasibility {
                feasible: false,
                reason: Some("no".into()),
                ..g.feasibility
            },
            ..g
        }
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
        let mut want: Vec<Grasp> = a.iter().chain(&b).cloned().collect();
        want.sort_by_key(|g| g.quadruple);
        assert_eq!(merge_shards(&[a.clone(), b.clone()]), want);
        let mut c = b.clone();
        c.reverse();
        let mut want: Vec<Grasp> = a.iter().chain(&c).cloned().collect();
        want.sort_by_key(|g| g.quadruple);
        assert_eq!(merge_shards(&[a.clone(), c.clone()]), want);
        // Infeasible grasps are left out, sorted or not.
        c[1] = infeasible(c[1].clone());
        want.retain(|w| *w != b[2]);
        assert_eq!(merge_shards(&[a, c]), want);
        assert_eq!(merge_shards(&[]), Vec::<Grasp>::new());
    }

    #[test]
    fn run_merge_of_random_quadruple_shards_is_the_stable_sort() {
        // Quadruple q goes to shard q % n, with a random run length (0 included); each
        // grasp carries its position in the unsharded order, so order is checked too.
        // The same shards cut into random pieces (empty ones included), each piece
        // planner grasps or wire records at random, merge the same. A random quarter of
        // the grasps is infeasible and must be left out.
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
                        want.push(g.clone());
                    }
                    shards[q as usize % n].push(g);
                }
            }
            // Each piece as planner grasps, as wire records, and which one to merge.
            type Cut = (Vec<Grasp>, Vec<GraspDetail>, bool);
            let cut: Vec<Vec<Cut>> = shards
                .iter()
                .map(|s| {
                    let mut rest = s.as_slice();
                    let mut out = Vec::new();
                    while !rest.is_empty() || next(3) == 0 {
                        let (a, b) = rest.split_at((next(4) as usize).min(rest.len()));
                        out.push((a.to_vec(), a.iter().map(to_detail).collect(), next(2) == 0));
                        rest = b;
                    }
                    out
                })
                .collect();
            let pieces: Vec<Vec<Piece<'_>>> = cut
                .iter()
                .map(|s| {
                    s.iter()
                        .map(|(g, d, wire)| {
                            if *wire {
                                Piece::Wire(d)
                            } else {
                                Piece::Grasps(g)
                            }
                        })
                        .collect()
                })
                .collect();
            assert_eq!(merge_feasible(&pieces), want, "in pieces");
            assert_eq!(merge_shards(&shards), want);
        }
    }

    #[test]
    fn a_large_merge_copies_in_parallel_in_the_same_order() {
        let n = 3 * PARALLEL_COPY_MIN;
        let mut shards = vec![Vec::new(); 3];
        let mut want = Vec::new();
        for i in 0..n {
            // Quadruples of varying run length, shard = quadruple % 3.
            let g = Grasp {
                quadruple: (i / (1 + i % 4)) as u32,
                x: i as f64,
                ..sample()
            };
            want.push(g.clone());
        }
        want.sort_by_key(|g| g.quadruple);
        for g in &want {
            shards[g.quadruple as usize % 3].push(g.clone());
        }
        let wire: Vec<Vec<GraspDetail>> = shards[1]
            .chunks(100)
            .map(|c| c.iter().map(to_detail).collect())
            .collect();
        let pieces: Vec<Vec<Piece<'_>>> = vec![
            shards[0].chunks(100).map(Piece::Grasps).collect(),
            wire.iter().map(|w| Piece::Wire(w)).collect(),
            vec![Piece::Grasps(&shards[2])],
        ];
        assert_eq!(merge_feasible(&pieces), want);
    }
}
