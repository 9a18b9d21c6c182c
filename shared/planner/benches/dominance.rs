//! Dominance pairs: divide and conquer against the brute force, on two distributions.
//!
//! * `uniform`: points and thresholds uniform in the unit cube; about an eighth of all
//!   pairs are reported, so the output dominates the cost.
//! * `triangles`: the manipulation-graph use. A point is a pose in the plane written along
//!   the three inward normals of an equilateral triangle, a threshold is one small
//!   triangle's three edge offsets; each pose lies in a handful of triangles.
//!
//! `divide` is the public `dominance_pairs`, which itself hands calls of about 100 × 100
//! and below to the brute force (its cost model in `src/dominance/divide.rs` was fitted
//! to these numbers). After the criterion groups, `main` prints the brute/divide time
//! ratio per size.

use criterion::{BenchmarkId, Criterion, criterion_group};
use pingrip_planner::twins::{dominance_pairs, dominance_pairs_brute};
use std::hint::black_box;
use std::time::{Duration, Instant};

const SIZES: [usize; 3] = [100, 1_000, 10_000];

/// splitmix64: reproducible inputs without a `rand` dependency.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Inward unit normals of an equilateral triangle.
const NORMALS: [[f64; 2]; 3] = [
    [0.0, 1.0],
    [-0.866_025_403_784_438_6, -0.5],
    [0.866_025_403_784_438_6, -0.5],
];

fn along_normals(x: f64, y: f64, shrink: f64) -> [f64; 3] {
    NORMALS.map(|n| n[0] * x + n[1] * y - shrink)
}

type Sets = (Vec<[f64; 3]>, Vec<[f64; 3]>);

fn uniform(n: usize, seed: u64) -> Sets {
    let mut rng = Rng(seed);
    let mut cube = || [rng.unit(), rng.unit(), rng.unit()];
    let p = (0..n).map(|_| cube()).collect();
    let t = (0..n).map(|_| cube()).collect();
    (p, t)
}

fn triangles(n: usize, seed: u64) -> Sets {
    let mut rng = Rng(seed);
    let p = (0..n)
        .map(|_| along_normals(rng.unit(), rng.unit(), 0.0))
        .collect();
    // Triangles of inradius 0.02 around random centres: {q : q . n_k >= c . n_k - r}.
    let t = (0..n)
        .map(|_| along_normals(rng.unit(), rng.unit(), 0.02))
        .collect();
    (p, t)
}

fn run(fast: bool, (p, t): &Sets) -> usize {
    let mut out = Vec::new();
    if fast {
        dominance_pairs(black_box(p), black_box(t), &mut out);
    } else {
        dominance_pairs_brute(black_box(p), black_box(t), &mut out);
    }
    out.len()
}

fn bench_dominance(c: &mut Criterion) {
    for (name, make) in [
        ("uniform", uniform as fn(usize, u64) -> Sets),
        ("triangles", triangles),
    ] {
        let mut group = c.benchmark_group(format!("dominance/{name}"));
        group.sample_size(10);
        for n in SIZES {
            let sets = make(n, n as u64);
            group.bench_with_input(BenchmarkId::new("divide", n), &sets, |b, s| {
                b.iter(|| run(true, s))
            });
            group.bench_with_input(BenchmarkId::new("brute", n), &sets, |b, s| {
                b.iter(|| run(false, s))
            });
        }
        group.finish();
    }
}

/// Mean time of `f` over enough repetitions to last about 200 ms.
fn mean_time(mut f: impl FnMut() -> usize) -> Duration {
    let start = Instant::now();
    let mut reps = 0u32;
    while reps == 0 || start.elapsed() < Duration::from_millis(200) {
        black_box(f());
        reps += 1;
    }
    start.elapsed() / reps
}

fn report_ratios() {
    println!("\nbrute / divide time ratio (same output):");
    for (name, make) in [
        ("uniform", uniform as fn(usize, u64) -> Sets),
        ("triangles", triangles),
    ] {
        for n in SIZES {
            let sets = make(n, n as u64);
            let pairs = run(true, &sets);
            let fast = mean_time(|| run(true, &sets));
            let slow = mean_time(|| run(false, &sets));
            println!(
                "  {name:>9} n = m = {n:>6}: {pairs:>9} pairs, divide {fast:>10.2?}, brute {slow:>10.2?}, ratio {:.1}",
                slow.as_secs_f64() / fast.as_secs_f64()
            );
        }
    }
}

criterion_group!(benches, bench_dominance);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    if !std::env::args().any(|a| a == "--test" || a == "--list") {
        report_ratios();
    }
}
