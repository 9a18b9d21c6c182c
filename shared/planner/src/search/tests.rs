//! Every search against the references of [`super::reference`].

use super::reference::{INF, assert_walk, bellman_ford, floyd_warshall, graphs};
use super::*;
use crate::graph::csr::Csr;
use proptest::prelude::*;

/// Integer-valued weights in 0..=9 (zero included), so sums are exact in any order.
fn weight(seed: u64) -> impl Fn(u32, u32) -> f64 {
    move |u, v| {
        let h = (u64::from(u) << 32 | u64::from(v)) ^ seed;
        (h.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 60) as f64 % 10.0
    }
}

proptest! {
    #[test]
    fn bfs_is_a_shortest_walk(g in graphs()) {
        let d = floyd_warshall(&g);
        for from in 0..g.num_nodes() {
            for to in 0..g.num_nodes() {
                let expected = d[from as usize][to as usize];
                match bfs_path(&g, from, to) {
                    Some(path) => {
                        assert_walk(&g, &path, from, to);
                        prop_assert_eq!(path.len() as u32 - 1, expected);
                    }
                    None => prop_assert_eq!(expected, INF),
                }
            }
        }
    }

    #[test]
    fn goal_tree_and_cache_agree_with_bfs(g in graphs()) {
        let reverse = g.transpose();
        let mut cache = TreeCache::from_reverse(reverse.clone(), 3);
        for goal in 0..g.num_nodes() {
            let tree = GoalTree::new(&reverse, goal).unwrap();
            prop_assert_eq!(tree.goal(), goal);
            for start in 0..g.num_nodes() {
                let bfs = bfs_path(&g, start, goal);
                let from_tree = tree.path_from(start);
                prop_assert_eq!(from_tree.as_ref().map(Vec::len), bfs.as_ref().map(Vec::len));
                prop_assert_eq!(tree.distance(start), bfs.as_ref().map(|p| p.len() as u32 - 1));
                if let Some(path) = &from_tree {
                    assert_walk(&g, path, start, goal);
                    prop_assert_eq!(tree.next_hop(start), path.get(1).copied());
                }
                prop_assert_eq!(cache.path(start, goal), from_tree);
            }
        }
        prop_assert_eq!(cache.misses(), u64::from(g.num_nodes()));
    }

    #[test]
    fn dijkstra_with_unit_costs_is_bfs(g in graphs()) {
        for from in 0..g.num_nodes() {
            for to in 0..g.num_nodes() {
                let bfs = bfs_path(&g, from, to).map(|p| p.len() as f64 - 1.0);
                let dij = dijkstra_path(&g, from, to, |_, _| 1.0);
                if let Some((_, path)) = &dij {
                    assert_walk(&g, path, from, to);
                }
                prop_assert_eq!(dij.map(|(c, _)| c), bfs);
            }
        }
    }

    #[test]
    fn dijkstra_equals_bellman_ford(g in graphs(), seed in any::<u64>()) {
        let cost = weight(seed);
        for from in 0..g.num_nodes() {
            let reference = bellman_ford(&g, from, &cost);
            for to in 0..g.num_nodes() {
                match dijkstra_path(&g, from, to, &cost) {
                    Some((total, path)) => {
                        assert_walk(&g, &path, from, to);
                        let sum: f64 = path.windows(2).map(|w| cost(w[0], w[1])).sum();
                        prop_assert_eq!(sum, total);
                        prop_assert_eq!(total, reference[to as usize]);
                    }
                    None => prop_assert!(reference[to as usize].is_infinite()),
                }
                // Deterministic: the same query gives the same path.
                prop_assert_eq!(dijkstra_path(&g, from, to, &cost), dijkstra_path(&g, from, to, &cost));
            }
        }
    }

    #[test]
    fn lazy_path_is_dijkstra_on_the_passing_edges(g in graphs(), seed in any::<u64>()) {
        let cost = weight(seed);
        // About a third of the edges fail their check.
        let passes = |u: u32, v: u32| weight(seed.rotate_left(17))(u, v) >= 3.0;
        let mut kept: Vec<_> = g.edges().filter(|&(u, v)| passes(u, v)).collect();
        let filtered = Csr::from_edges(g.num_nodes(), &mut kept).unwrap();
        for from in 0..g.num_nodes() {
            let reference = bellman_ford(&filtered, from, &cost);
            for to in 0..g.num_nodes() {
                let mut asked = Vec::new();
                let found = lazy_path(&g, from, to, &cost, |edges| {
                    asked.extend_from_slice(edges);
                    Ok::<_, ()>(edges.iter().map(|&(u, v)| passes(u, v)).collect())
                })
                .unwrap();
                match &found.path {
                    Some(path) => {
                        assert_walk(&filtered, path, from, to);
                        prop_assert_eq!(found.cost, reference[to as usize]);
                    }
                    None => prop_assert!(reference[to as usize].is_infinite()),
                }
                // Every edge checked once, the counts are the checks made.
                let mut unique = asked.clone();
                unique.sort_unstable();
                unique.dedup();
                prop_assert_eq!(unique.len(), asked.len());
                prop_assert_eq!(found.checked, asked.len());
                let failed = asked.iter().filter(|&&(u, v)| !passes(u, v)).count();
                prop_assert_eq!(found.rejected, failed);
                prop_assert!(found.rounds <= failed + 2);
            }
        }
    }

    #[test]
    fn components_and_reachability_match_the_closure(g in graphs()) {
        let d = floyd_warshall(&g);
        let n = g.num_nodes() as usize;
        let (count, label) = components(&g);
        let mut next_label = 0;
        for v in 0..n {
            // Canonical labels: a new component gets the next label.
            if label[..v].iter().all(|&l| l != label[v]) {
                prop_assert_eq!(label[v], next_label);
                next_label += 1;
            }
            let expected: Vec<u32> = (0..n as u32).filter(|&w| d[v][w as usize] != INF).collect();
            prop_assert_eq!(reachable_from(&g, v as u32), expected);
        }
        prop_assert_eq!(count, next_label);
        // Same label iff joined by a chain of edges in either direction.
        let undirected = {
            let mut edges: Vec<_> = g.edges().flat_map(|(u, v)| [(u, v), (v, u)]).collect();
            Csr::from_edges(g.num_nodes(), &mut edges).unwrap()
        };
        let du = floyd_warshall(&undirected);
        for u in 0..n {
            for v in 0..n {
                prop_assert_eq!(label[u] == label[v], du[u][v] != INF);
            }
        }
    }
}

#[test]
fn a_failing_check_error_ends_the_lazy_search() {
    let g = Csr::from_edges(3, &mut [(0, 1), (1, 2)]).unwrap();
    let mut calls = 0;
    let got = lazy_path(
        &g,
        0,
        2,
        |_, _| 1.0,
        |_| {
            calls += 1;
            Err::<Vec<bool>, _>("over budget")
        },
    );
    assert_eq!(got, Err("over budget"));
    assert_eq!(calls, 1);
}

#[test]
fn out_of_range_queries_are_none() {
    let g = Csr::from_edges(2, &mut [(0, 1)]).unwrap();
    assert_eq!(bfs_path(&g, 0, 2), None);
    assert_eq!(bfs_path(&g, 5, 0), None);
    assert_eq!(dijkstra_path(&g, 2, 0, |_, _| 1.0), None);
    assert_eq!(dijkstra_path(&g, 0, 0, |_, _| 1.0), Some((0.0, vec![0])));
    assert!(GoalTree::new(&g.transpose(), 2).is_none());
    assert!(reachable_from(&g, 9).is_empty());
    let mut cache = TreeCache::new(&g, 1);
    assert_eq!(cache.path(0, 9), None);
    assert_eq!(cache.path(9, 1), None);
    assert_eq!(cache.misses(), 1);
}

#[test]
fn impassable_edges_are_skipped() {
    let g = Csr::from_edges(3, &mut [(0, 1), (1, 2), (0, 2)]).unwrap();
    let cost = |u, v| match (u, v) {
        (0, 1) => f64::NAN,
        (1, 2) => 1.0,
        _ => f64::INFINITY,
    };
    assert_eq!(dijkstra_path(&g, 0, 2, cost), None);
    assert_eq!(dijkstra_path(&g, 1, 2, cost), Some((1.0, vec![1, 2])));
}

#[test]
#[should_panic(expected = "negative cost")]
fn negative_cost_panics() {
    let g = Csr::from_edges(2, &mut [(0, 1)]).unwrap();
    let _ = dijkstra_path(&g, 0, 1, |_, _| -1.0);
}

#[test]
fn equal_cost_ties_are_broken_by_id() {
    // Two shortest paths 0 -> 1 -> 3 and 0 -> 2 -> 3: the smaller id is settled first.
    let g = Csr::from_edges(4, &mut [(0, 2), (0, 1), (2, 3), (1, 3)]).unwrap();
    assert_eq!(
        dijkstra_path(&g, 0, 3, |_, _| 1.0),
        Some((2.0, vec![0, 1, 3]))
    );
    assert_eq!(bfs_path(&g, 0, 3), Some(vec![0, 1, 3]));
}

#[test]
fn cache_evicts_the_least_recently_used_goal() {
    let g = Csr::from_edges(4, &mut [(0, 1), (1, 2), (2, 3)]).unwrap();
    let mut cache = TreeCache::new(&g, 2);
    for goal in [1, 2, 1, 3] {
        cache.tree(goal).unwrap();
    }
    assert_eq!(cache.goals(), vec![3, 1]);
    assert_eq!((cache.hits(), cache.misses()), (1, 3));
    let mut none = TreeCache::new(&g, 0);
    assert_eq!(none.path(0, 3), Some(vec![0, 1, 2, 3]));
    assert!(none.goals().is_empty());
    cache.clear();
    assert!(cache.goals().is_empty());
}
