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

/// The chunks of a `count`-way split hold each shard's units exactly, in order, and at
/// most `per_shard` chunks per shard.
#[test]
fn chunks_cut_each_shard_into_its_units() {
    for name in fixtures::SMALL_PARTS {
        let (g, prep) = fixtures::prepared(name, 4);
        let plan = WorkPlan::new(&prep, g.grid);
        for count in [1u32, 2, 3] {
            for per_shard in [1usize, 2, 5, 64] {
                let chunks = plan.chunks(count, per_shard);
                for s in 0..count {
                    let mine: Vec<_> = chunks.iter().filter(|c| c.shard == s).collect();
                    assert!(
                        mine.len() <= per_shard,
                        "{name} {s}/{count}: too many chunks"
                    );
                    assert!(mine.iter().all(|c| !c.units.is_empty()), "an empty chunk");
                    let units: Vec<usize> = mine.iter().flat_map(|c| c.units.clone()).collect();
                    assert_eq!(units, plan.shard(Some((s, count))), "{name} {s}/{count}");
                }
                assert!(chunks.windows(2).all(|w| w[0].shard <= w[1].shard));
            }
        }
    }
}

/// Chunks handed out to two runs in any order and any mix (as grasp-enum's instances
/// take them on demand, their own first, then the other's from the end) give, merged by
/// unit, exactly the grasps of the whole run; units known beforehand are reused where a
/// run gets them and dropped where it does not.
#[test]
fn chunks_handed_out_in_any_mix_give_the_whole_run() {
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        seed >> 33
    };
    for name in fixtures::SMALL_PARTS {
        let (g, prep) = fixtures::prepared(name, 4);
        let plan = WorkPlan::new(&prep, g.grid);
        let opts = EnumerateOptions::default();
        let whole = Enumeration::new(&prep, &g, &plan, &opts).run(false).grasps;
        for round in 0..6 {
            let mut chunks = plan.chunks(2, 1 + round % 4);
            // Shuffle, then deal to two runs at random.
            for i in (1..chunks.len()).rev() {
                chunks.swap(i, next() as usize % (i + 1));
            }
            let mut dealt = [Vec::new(), Vec::new()];
            for c in chunks {
                dealt[(next() % 2) as usize].push(c.units);
            }
            let run = Enumeration::new(&prep, &g, &plan, &opts);
            let mut union = Vec::new();
            for (i, mut mine) in dealt.into_iter().enumerate() {
                // Every other unit of the whole plan known to run i, dealt to it or not.
                let known = (0..plan.units.len())
                    .filter(|u| u % 2 == i)
                    .filter_map(|u| run.run_unit(u).map(|r| (u, r)))
                    .collect();
                let set = run.run_chunks(round % 2 == 0, known, || mine.pop());
                assert!(set.partial.is_none());
                assert!(set.grasps.is_sorted_by_key(|g| g.quadruple), "unit order");
                union.extend(set.grasps);
            }
            union.sort_by_key(|g| g.quadruple);
            assert_eq!(union, whole, "{name} round {round}");
        }
    }
}
