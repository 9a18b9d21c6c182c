//! A shard enumerated unit by unit (`Enumeration::units` + `Enumeration::unit_grasps`,
//! as grasp-enum's loop does) gives exactly the shard's `enumerate` grasps, in order,
//! and the shards together hold every unit once.

use pingrip_test_fixtures as fixtures;

use pingrip_planner::{EnumerateOptions, Pruning};
use pingrip_planner::{Enumeration, WorkPlan, enumerate};

#[test]
fn unit_steps_are_the_shards_enumeration() {
    for name in fixtures::SMALL_PARTS {
        let (g, prep) = fixtures::prepared(name, 4);
        let plan = WorkPlan::new(&prep, g.grid);
        for shards in [1u32, 2, 3] {
            let mut every = Vec::new();
            for shard in 0..shards {
                let opts = EnumerateOptions {
                    pruning: Pruning::ProjectionShell,
                    shard: Some((shard, shards)),
                    ..EnumerateOptions::default()
                };
                let want = Enumeration::new(&prep, &g, &WorkPlan::new(&prep, g.grid), &opts)
                    .run(false)
                    .grasps;
                assert_eq!(
                    want,
                    enumerate(&prep, &g, &opts).grasps,
                    "{name} shard {shard}/{shards}: the pool's order"
                );
                let run = Enumeration::new(&prep, &g, &plan, &opts);
                let picked = run.units();
                assert!(picked.windows(2).all(|w| w[0] < w[1]), "units in order");
                every.extend(picked.iter().copied());
                let stepped: Vec<_> = picked.iter().flat_map(|&u| run.unit_grasps(u)).collect();
                assert!(!want.is_empty() || shards > 1, "{name}: no grasp at all");
                assert_eq!(stepped, want, "{name} shard {shard}/{shards}");
            }
            every.sort_unstable();
            assert_eq!(
                every,
                (0..plan.units.len()).collect::<Vec<_>>(),
                "{name}: {shards} shards"
            );
        }
    }
}
