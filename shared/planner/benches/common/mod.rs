//! Helpers shared by the planner's benches: the bundled parts, the median timer of
//! the markdown reports and the criterion-then-report `main` logic.
#![allow(dead_code)] // each bench uses a subset

use pingrip_geometry::Part;
use std::hint::black_box;
use std::time::{Duration, Instant};

/// A bundled part (`deploy/parts/NAME.obj`), in mm.
pub fn part(name: &str) -> Part {
    pingrip_test_fixtures::bundled(&format!("{name}.obj"))
}

/// Median wall time of `f` over up to `max_reps` runs lasting about `budget`.
pub fn median_time<T>(budget: Duration, max_reps: usize, mut f: impl FnMut() -> T) -> Duration {
    let start = Instant::now();
    let mut times = Vec::new();
    while times.is_empty() || (start.elapsed() < budget && times.len() < max_reps) {
        let t = Instant::now();
        black_box(f());
        times.push(t.elapsed());
    }
    times.sort_unstable();
    times[times.len() / 2]
}

/// Milliseconds with two decimals.
pub fn ms(d: Duration) -> String {
    format!("{:.2}", d.as_secs_f64() * 1e3)
}

/// Runs the criterion groups (unless `PINGRIP_BENCH_CRITERION=0`) and tells whether the
/// markdown report should follow: only under `cargo bench` (which passes `--bench`; under
/// `cargo test --benches` criterion runs each case once and the slow tables are skipped),
/// not when listing, and not with `PINGRIP_BENCH_REPORT=0`.
pub fn criterion_then_report(benches: fn()) -> bool {
    let flag = |v: &str| std::env::var(v).map_or(true, |s| s != "0");
    let listing = std::env::args().any(|a| a == "--test" || a == "--list");
    let benching = std::env::args().any(|a| a == "--bench");
    if flag("PINGRIP_BENCH_CRITERION") || listing {
        benches();
        criterion::Criterion::default()
            .configure_from_args()
            .final_summary();
    }
    benching && !listing && flag("PINGRIP_BENCH_REPORT")
}
