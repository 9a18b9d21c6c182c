//! Pruning is lossless: the pruned planner (every pruning mode) finds exactly the grasp
//! set of the brute-force enumerator (every pin position and height in the window,
//! Lemma 1 directly), for every small test part and K = 3..5.

use pingrip_test_fixtures as fixtures;

use pingrip_planner::enumerate;
use pingrip_planner::twins::enumerate_brute;
use pingrip_planner::{EnumerateOptions, Gripper, PreparedPart, Pruning};

fn first_difference<T: PartialEq + std::fmt::Debug>(a: &[T], b: &[T]) -> Option<String> {
    if a == b {
        return None;
    }
    let i = a
        .iter()
        .zip(b)
        .position(|(x, y)| x != y)
        .unwrap_or(a.len().min(b.len()));
    Some(format!(
        "sizes {} vs {}, first difference at {i}: {:?} vs {:?}",
        a.len(),
        b.len(),
        a.get(i),
        b.get(i)
    ))
}

#[test]
fn pruned_planner_equals_brute_force() {
    for name in fixtures::SMALL_PARTS {
        let part = fixtures::bundled(name);
        for k in 3..=5 {
            let levels = if name == "tetrahedron.obj" { 10 } else { 6 };
            let g = Gripper {
                grid: k,
                height_levels: levels,
                ..Gripper::default()
            };
            let prep = PreparedPart::new(&part, &g);
            let brute = enumerate_brute(&prep, &g, true).canonical_keys(&prep);
            assert!(
                !brute.is_empty() || k == 3,
                "{name} K={k}: brute force found nothing"
            );
            for pruning in [Pruning::ProjectionShell, Pruning::Shell, Pruning::None] {
                if pruning == Pruning::None && k > 4 {
                    continue; // N examines every window triple: K <= 4 keeps the suite fast
                }
                let opts = EnumerateOptions {
                    pruning,
                    shard: None,
                    ..EnumerateOptions::default()
                };
                let keys = enumerate(
                    &prep,
                    &g,
                    &EnumerateOptions {
                        paper: true,
                        ..opts
                    },
                )
                .canonical_keys(&prep);
                if let Some(d) = first_difference(&keys, &brute) {
                    panic!("{name} K={k} {pruning:?}: pruned set differs from brute force: {d}");
                }
            }
        }
    }
}

#[test]
fn one_lost_grasp_is_caught() {
    let part = fixtures::bundled("tetrahedron.obj");
    let g = fixtures::gripper(4);
    let prep = PreparedPart::new(&part, &g);
    let brute = enumerate_brute(&prep, &g, true).canonical_keys(&prep);
    let mut set = enumerate(&prep, &g, &EnumerateOptions::paper());
    set.grasps.remove(set.grasps.len() / 2);
    assert!(first_difference(&set.canonical_keys(&prep), &brute).is_some());
}

#[test]
fn canonical_keys_are_unique() {
    for name in fixtures::SMALL_PARTS {
        let part = fixtures::bundled(name);
        let g = fixtures::gripper(5);
        let prep = PreparedPart::new(&part, &g);
        let keys = enumerate(&prep, &g, &EnumerateOptions::paper()).canonical_keys(&prep);
        let mut d = keys.clone();
        d.dedup();
        assert_eq!(
            d.len(),
            keys.len(),
            "{name}: two grasps share a canonical identity"
        );
    }
}

#[test]
fn shards_reassemble_the_full_set() {
    let part = fixtures::bundled("poly10.obj");
    let g = fixtures::gripper(4);
    let prep = PreparedPart::new(&part, &g);
    let full = enumerate(&prep, &g, &EnumerateOptions::default());
    let mut merged = Vec::new();
    for s in 0..3 {
        let opts = EnumerateOptions {
            shard: Some((s, 3)),
            ..Default::default()
        };
        merged.extend(enumerate(&prep, &g, &opts).grasps);
    }
    merged.sort_by_key(|g| g.quadruple);
    assert_eq!(merged, full.grasps);
}

/// The single-thread enumeration (one grasp-enum shard on its core) gives the same
/// grasps, in the same order, with the same per-bottom counts, sharded or not.
#[test]
fn enumeration_on_the_calling_thread_equals_the_parallel_one() {
    use pingrip_planner::{Enumeration, WorkPlan};
    for name in fixtures::SMALL_PARTS {
        let part = fixtures::bundled(name);
        let g = fixtures::gripper(4);
        let prep = PreparedPart::new(&part, &g);
        for shard in [None, Some((1, 3))] {
            let opts = EnumerateOptions {
                pruning: Pruning::ProjectionShell,
                shard,
                ..EnumerateOptions::default()
            };
            let par = enumerate(&prep, &g, &opts);
            let here = Enumeration::new(&prep, &g, &WorkPlan::new(&prep, g.grid), &opts).run(false);
            assert!(!par.grasps.is_empty(), "{name} {shard:?}: grasps");
            assert_eq!(here.grasps, par.grasps, "{name} {shard:?}: grasps");
            assert_eq!(
                here.per_bottom, par.per_bottom,
                "{name} {shard:?}: per bottom"
            );
        }
    }
}
