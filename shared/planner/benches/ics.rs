//! δ* in closed form for 10 000 random grasps (`ics::compute`), and the heavy version of
//! the bisection twin is in `tests/it/ics_bisection.rs` behind `ICS_TWIN_CASES`.
//!
//! Run: `cargo bench -p pingrip-planner --bench ics`; ns per grasp = time / 10 000.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use pingrip_planner::ics::{
    self,
    sample::{SplitMix64, random_input},
};

const GRASPS: usize = 10_000;

fn inputs() -> Vec<ics::IcsInput> {
    let mut rng = SplitMix64::new(0x1C5_BE7C);
    let mut out = Vec::with_capacity(GRASPS);
    while out.len() < GRASPS {
        if let Some(i) = random_input(&mut rng) {
            out.push(i);
        }
    }
    out
}

fn bench_delta_star(c: &mut Criterion) {
    let inputs = inputs();
    let mut group = c.benchmark_group("ics");
    group.throughput(Throughput::Elements(GRASPS as u64));
    group.bench_function("compute_10k", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for input in &inputs {
                acc += ics::compute(black_box(input)).delta_star;
            }
            acc
        })
    });
    group.finish();
}

criterion_group!(benches, bench_delta_star);
criterion_main!(benches);
