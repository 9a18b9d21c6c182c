//! A shard enumerated quadruple by quadruple (`shard_quadruples` + `quadruple_grasps`,
//! as grasp-enum's loop does) gives exactly the shard's `enumerate` grasps, in order.

mod common;

use pingrip_planner::grasp::enumerate::{
    enumerate, enumerate_here, quadruple_grasps, shard_quadruples,
};
use pingrip_planner::{EnumerateOptions, Pruning};

#[test]
fn quadruple_steps_are_the_shards_enumeration() {
    for name in common::SMALL_PARTS {
        let (g, prep) = common::prepared(name, 4);
        for (shard, shards) in [(0, 1), (0, 2), (1, 2), (2, 3)] {
            let opts = EnumerateOptions {
                pruning: Pruning::ProjectionShell,
                shard: Some((shard, shards)),
            };
            let want = enumerate_here(&prep, &g, &opts, false, None).grasps;
            assert_eq!(
                want,
                enumerate(&prep, &g, &opts, false, None).grasps,
                "{name} shard {shard}/{shards}: the pool's order"
            );
            let picked = shard_quadruples(&prep, &opts);
            assert!(picked.iter().all(|&q| q as u32 % shards == shard));
            let stepped: Vec<_> = picked
                .iter()
                .flat_map(|&q| quadruple_grasps(&prep, &g, opts.pruning, q, false))
                .collect();
            assert!(!want.is_empty() || shards > 1, "{name}: no grasp at all");
            assert_eq!(stepped, want, "{name} shard {shard}/{shards}");
        }
    }
}
