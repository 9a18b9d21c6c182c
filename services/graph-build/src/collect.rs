//! Collecting the shards of a job, deduplicated by (shard, seq).
use std::collections::BTreeMap;

use pingrip_planner::Grasp;

/// One shard being collected.
#[derive(Debug, Default)]
struct Shard {
    batches: BTreeMap<u32, Vec<Grasp>>,
    total: Option<u32>,
    /// The shard's grasps in pieces (its batches in order, or one piece from the
    /// store): they are joined once, by the merge of every shard.
    complete: Option<Vec<Vec<Grasp>>>,
}

/// What a batch did to its job.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Added {
    /// New data.
    New,
    /// Already held (a restarted shard republishing): ignored.
    Duplicate,
    /// The shard's last batch arrived but some before it are missing (dropped by an
    /// overflowing queue): read the shard from the store.
    Gap,
}

/// The shards of one job.
#[derive(Debug)]
pub struct JobShards {
    /// Number of shards.
    pub shard_count: u32,
    shards: BTreeMap<u32, Shard>,
}

impl JobShards {
    /// An empty collection for `shard_count` shards.
    pub fn new(shard_count: u32) -> Self {
        Self {
            shard_count,
            shards: BTreeMap::new(),
        }
    }

    /// Adds batch `seq` of `total` of `shard`.
    pub fn add(
        &mut self,
        shard: u32,
        seq: u32,
        total: u32,
        last: bool,
        grasps: Vec<Grasp>,
    ) -> Added {
        let s = self.shards.entry(shard).or_default();
        if s.complete.is_some() || s.batches.contains_key(&seq) {
            return Added::Duplicate;
        }
        s.batches.insert(seq, grasps);
        if last || total != 0 {
            s.total = Some(if last { seq + 1 } else { total });
        }
        if let Some(t) = s.total {
            if s.batches.len() as u32 == t && s.batches.keys().copied().eq(0..t) {
                s.complete = Some(std::mem::take(&mut s.batches).into_values().collect());
            } else if last {
                return Added::Gap;
            }
        }
        Added::New
    }

    /// Sets a whole shard (read from the store).
    pub fn set_complete(&mut self, shard: u32, grasps: Vec<Grasp>) {
        let s = self.shards.entry(shard).or_default();
        s.batches.clear();
        s.complete = Some(vec![grasps]);
    }

    /// Whether `shard` is complete.
    pub fn is_complete(&self, shard: u32) -> bool {
        self.shards
            .get(&shard)
            .is_some_and(|s| s.complete.is_some())
    }

    /// Number of complete shards.
    pub fn complete(&self) -> u32 {
        self.shards
            .values()
            .filter(|s| s.complete.is_some())
            .count() as u32
    }

    /// Whether every shard is complete.
    pub fn done(&self) -> bool {
        self.complete() == self.shard_count
    }

    /// The complete shards in shard order, each in its pieces (a shard's batches in
    /// order: batch `seq` is piece `seq`; a shard from the store is one piece).
    pub fn take(self) -> Vec<Vec<Vec<Grasp>>> {
        self.shards
            .into_values()
            .filter_map(|s| s.complete)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn republished_batches_are_ignored_and_gaps_reported() {
        let mut j = JobShards::new(2);
        assert_eq!(j.add(0, 0, 2, false, vec![]), Added::New);
        assert_eq!(j.add(0, 0, 2, false, vec![]), Added::Duplicate);
        assert_eq!(j.add(0, 1, 2, true, vec![]), Added::New);
        assert!(j.is_complete(0));
        assert_eq!(j.add(0, 0, 2, false, vec![]), Added::Duplicate);
        assert_eq!(j.add(1, 1, 2, true, vec![]), Added::Gap);
        assert!(!j.done());
        j.set_complete(1, vec![]);
        assert!(j.done());
    }

    #[test]
    fn batches_and_store_shards_come_out_in_order() {
        let g = |quadruple| pingrip_wire::pipeline::Grasp {
            quadruple,
            ..Default::default()
        };
        let mut j = JobShards::new(2);
        assert_eq!(j.add(0, 1, 2, true, vec![g(3)]), Added::Gap);
        assert_eq!(j.add(0, 0, 2, false, vec![g(1)]), Added::New);
        assert!(j.is_complete(0));
        j.set_complete(1, vec![g(2)]);
        assert!(j.done());
        assert_eq!(
            j.take(),
            vec![vec![vec![g(1)], vec![g(3)]], vec![vec![g(2)]]]
        );
    }
}
