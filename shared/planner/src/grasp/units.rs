//! The enumeration's work units and how they are shared out.
//!
//! A unit is a bottom and the first (lowest) pin face of a triple: its triples are the
//! [`BottomTriples::triples_of`] that face. Units are listed in (bottom, face) order and
//! a grasp records its unit's index, so grasps merged from shards by that index come out
//! in one order whatever the sharding. The cost of a unit is estimated by the pairs of
//! later faces it may look at, `C(later faces, 2)` (no pair test: the plan is made in
//! time linear in the faces), and shards take units by that cost.

use super::reach::PinReach;
use super::triples::BottomTriples;
use crate::prepared::PreparedPart;
pub use crate::prepared::Quadruple;

/// One work unit: a bottom and the first pin face of its triples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Unit {
    /// Bottom index.
    pub bottom: u32,
    /// Index of the first pin face within the bottom.
    pub first: u32,
    /// Estimated cost: the pairs of later pin faces (0: the unit has no triple).
    pub cost: u64,
}

/// The units of a part for a K×K plate, with what the triple search needs per bottom.
#[derive(Debug, Clone)]
pub struct WorkPlan {
    /// Every unit in (bottom, first face) order; a grasp's `quadruple` field is an index
    /// into this list.
    pub units: Vec<Unit>,
    /// Per bottom: angles and discs of its pin faces.
    pub bottoms: Vec<BottomTriples>,
    /// The pin offsets of the plate.
    pub reach: PinReach,
}

impl WorkPlan {
    /// Lists the units of `prep` for a `k`×`k` plate.
    pub fn new(prep: &PreparedPart, k: u32) -> Self {
        let reach = PinReach::new(k);
        let bottoms: Vec<BottomTriples> = prep.bottoms.iter().map(BottomTriples::new).collect();
        let mut units = Vec::new();
        for (b, search) in bottoms.iter().enumerate() {
            let n = search.len();
            for i in 0..n {
                let m = (n - 1 - i) as u64;
                units.push(Unit {
                    bottom: b as u32,
                    first: i as u32,
                    cost: m * m.saturating_sub(1) / 2,
                });
            }
        }
        WorkPlan {
            units,
            bottoms,
            reach,
        }
    }

    /// Total estimated cost.
    pub fn total_cost(&self) -> u64 {
        self.units.iter().map(|u| u.cost).sum()
    }

    /// The units (indices, increasing) of shard `index` of `count`: units go, largest
    /// cost first, to the shard with the least cost so far (the lowest index on a tie).
    /// Every instance computes the same split. `None` or a count of 0 means every unit.
    pub fn shard(&self, shard: Option<(u32, u32)>) -> Vec<usize> {
        let Some((index, count)) = shard.filter(|s| s.1 > 1) else {
            return (0..self.units.len()).collect();
        };
        let mut order: Vec<usize> = (0..self.units.len()).collect();
        order.sort_by(|&a, &b| self.units[b].cost.cmp(&self.units[a].cost).then(a.cmp(&b)));
        let mut load = vec![0u64; count as usize];
        let mut mine = Vec::new();
        for u in order {
            let s = (0..load.len()).min_by_key(|&s| (load[s], s)).unwrap_or(0);
            load[s] += self.units[u].cost;
            if s == index as usize {
                mine.push(u);
            }
        }
        mine.sort_unstable();
        mine
    }
}

/// A piece of one shard's units, handed out whole when instances share a job's work on
/// demand ([`WorkPlan::chunks`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Chunk {
    /// The shard whose units these are ([`WorkPlan::shard`]).
    pub shard: u32,
    /// Unit indices, increasing.
    pub units: Vec<usize>,
}

impl WorkPlan {
    /// Every shard's units of a `count`-way split, each shard's cut into at most
    /// `per_shard` chunks of consecutive units (in index order) of about equal estimated
    /// cost; shard 0's chunks first, in order. Every unit is in exactly one chunk, and
    /// the chunks of shard `s` hold exactly `self.shard(Some((s, count)))`. A shard
    /// without units has no chunk.
    pub fn chunks(&self, count: u32, per_shard: usize) -> Vec<Chunk> {
        let count = count.max(1);
        let per_shard = per_shard.max(1);
        let mut out = Vec::new();
        for s in 0..count {
            let units = self.shard(Some((s, count)));
            let total: u64 = units.iter().map(|&u| self.units[u].cost).sum();
            // Chunk c ends once the cost so far reaches (c + 1) / per_shard of the total;
            // a unit of cost 0 joins the chunk it falls in.
            let mut chunk = Vec::new();
            let mut so_far = 0u64;
            let mut c = 0u64;
            for (i, &u) in units.iter().enumerate() {
                chunk.push(u);
                so_far += self.units[u].cost;
                let left = units.len() - i - 1;
                let due = (c + 1) as u128 * total as u128 <= so_far as u128 * per_shard as u128;
                let last_chunk = c + 1 == per_shard as u64;
                if left > 0 && !last_chunk && due {
                    out.push(Chunk {
                        shard: s,
                        units: std::mem::take(&mut chunk),
                    });
                    c += 1;
                }
            }
            if !chunk.is_empty() {
                out.push(Chunk {
                    shard: s,
                    units: chunk,
                });
            }
        }
        out
    }
}

/// Every face quadruple of a part, bottom by bottom, in lexicographic order: all
/// `C(n, 3)` triples of each bottom, for the brute-force reference on small parts.
pub fn all_quadruples(prep: &PreparedPart) -> impl Iterator<Item = Quadruple> + '_ {
    prep.bottoms.iter().enumerate().flat_map(|(b, bottom)| {
        let n = bottom.pin_faces.len() as u32;
        (0..n).flat_map(move |i| {
            (i + 1..n).flat_map(move |j| {
                (j + 1..n).map(move |k| Quadruple {
                    bottom: b as u32,
                    faces: [i, j, k],
                })
            })
        })
    })
}

/// Index of the unit of quadruple `q` in a [`WorkPlan`] of `prep` (units are every
/// (bottom, face) pair, in order).
pub fn unit_index(prep: &PreparedPart, q: Quadruple) -> u32 {
    let before: usize = prep.bottoms[..q.bottom as usize]
        .iter()
        .map(|b| b.pin_faces.len())
        .sum();
    (before + q.faces[0] as usize) as u32
}
