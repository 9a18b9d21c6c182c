//! Plan queries on the tetrahedron K = 5 graph (the paper's section 3.3 size, every grasp of
//! `--paper`, H = 10) between two far-apart nodes: a cold breadth-first search, a goal
//! tree built for the goal (a [`TreeCache`] miss), the repeated query to the same goal
//! (a cache hit, warm), Dijkstra with the actuation-time cost `step_seconds`, and turning
//! the node path into plan steps.
//!
//! "Far apart": among a few sampled goals, the one with the deepest goal tree, and the
//! start at the largest distance from it.
//!
//! Run: `cargo bench -p pingrip-planner --bench plan`; `main` first prints the pair and
//! the plan lengths.

use criterion::{Criterion, criterion_group};
use pingrip_planner::ManipulationGraph;
use pingrip_planner::enumerate;
use pingrip_planner::search::{GoalTree, TreeCache, bfs_path, components, dijkstra_path};
use pingrip_planner::{EnumerateOptions, Gripper, PreparedPart};
use pingrip_planner::{plan_from_path, step_seconds};
use std::hint::black_box;
use std::time::Duration;

fn graph() -> (ManipulationGraph, Gripper) {
    let part = pingrip_test_fixtures::bundled("tetrahedron.obj");
    let g = Gripper {
        grid: 5,
        height_levels: 10,
        ..Gripper::default()
    };
    let prep = PreparedPart::new(&part, &g);
    let set = enumerate(&prep, &g, &EnumerateOptions::paper());
    let graph = ManipulationGraph::build(&prep, set.grasps, &g).expect("graph builds");
    (graph, g)
}

/// (start, goal, distance): the deepest goal tree among a few sampled goals.
fn far_pair(graph: &ManipulationGraph) -> (u32, u32, u32) {
    let reverse = graph.edges.transpose();
    let n = graph.num_nodes();
    let mut best = (0, 0, 0);
    for i in 0..16u32 {
        let goal = (i as u64 * n as u64 / 16) as u32;
        let tree = GoalTree::new(&reverse, goal).expect("goal is a node");
        for s in 0..n {
            if let Some(d) = tree.distance(s)
                && d > best.2
            {
                best = (s, goal, d);
            }
        }
    }
    best
}

fn bench_plan(c: &mut Criterion) {
    let (graph, gripper) = graph();
    let (from, to, dist) = far_pair(&graph);
    let (count, _) = components(&graph.edges);
    let dij = dijkstra_path(&graph.edges, from, to, |u, v| {
        step_seconds(&graph, &gripper, u, v)
    });
    println!(
        "tetrahedron K=5: {} nodes, {} edges, {count} weak components; pair {from} -> {to}: \
         {dist} steps (BFS); Dijkstra {:?} steps, {:.1} s of actuation",
        graph.num_nodes(),
        graph.edges.num_edges(),
        dij.as_ref().map(|(_, p)| p.len() - 1),
        dij.as_ref().map_or(f64::NAN, |(s, _)| *s),
    );
    assert_eq!(
        bfs_path(&graph.edges, from, to).map(|p| p.len() as u32 - 1),
        Some(dist)
    );

    let mut group = c.benchmark_group("plan/tetrahedron_k5");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    group.bench_function("bfs_cold", |b| {
        b.iter(|| bfs_path(black_box(&graph.edges), from, to).map(|p| p.len()))
    });
    let reverse = graph.edges.transpose();
    group.bench_function("goal_tree_build (cache miss)", |b| {
        b.iter(|| {
            GoalTree::new(black_box(&reverse), to)
                .and_then(|t| t.path_from(from))
                .map(|p| p.len())
        })
    });
    let mut cache = TreeCache::new(&graph.edges, 16);
    let _ = cache.path(from, to);
    group.bench_function("tree_cache_repeat (warm hit)", |b| {
        b.iter(|| cache.path(black_box(from), to).map(|p| p.len()))
    });
    group.bench_function("tree_cache_new (transpose)", |b| {
        b.iter(|| TreeCache::new(black_box(&graph.edges), 16).capacity())
    });
    group.bench_function("dijkstra_step_seconds", |b| {
        b.iter(|| {
            dijkstra_path(black_box(&graph.edges), from, to, |u, v| {
                step_seconds(&graph, &gripper, u, v)
            })
            .map(|(s, _)| s)
        })
    });
    let path = bfs_path(&graph.edges, from, to).expect("reachable");
    group.bench_function("plan_from_path", |b| {
        b.iter(|| {
            plan_from_path(&graph, &gripper, black_box(path.clone()))
                .steps
                .len()
        })
    });
    group.finish();
}

criterion_group!(benches, bench_plan);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
}
