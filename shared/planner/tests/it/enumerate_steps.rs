//! A shard enumerated unit by unit (`Enumeration::units` + `Enumeration::unit_grasps`,
//! as grasp-enum's admission samples it) gives exactly the shard's `enumerate` grasps,
//! in order, and the shards together hold every unit once; a run handed some units
//! already run (`Enumeration::run_with_known`, grasp-enum's worker after admission) is
//! the whole run, tallies included.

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
                // Every third unit (and, separately, every unit) known beforehand.
                let whole = run.run(false);
                for every_nth in [3, 1] {
                    let known: Vec<_> = picked
                        .iter()
                        .enumerate()
                        .map(|(i, &u)| (i % every_nth == 0).then(|| run.run_unit(u)).flatten())
                        .collect();
                    for parallel in [false, true] {
                        assert_eq!(
                            run.run_with_known(parallel, known.clone()),
                            whole,
                            "{name} shard {shard}/{shards}: 1 in {every_nth} known"
                        );
                    }
                }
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
