//! Grasp enumeration: the paper's Table-1 sweep (tetrahedron and 10-face polyhedron,
//! K = 3..7, H = 10, `--paper`), the prunings N / S / P+S, the brute force for the
//! speed-up ratio, and how the time grows with K, with the part's size D (in grid units)
//! and with the number of faces N against the paper's O(N⁴D²d⁴).
//!
//! Run: `cargo bench -p pingrip-planner --bench grasps`. Criterion measures the fast
//! cases; after the groups, `main` prints markdown tables (counts like Table 1, timed
//! medians, the brute-force ratio and the scaling runs) that `BENCHMARKS.md` quotes. Set
//! `PINGRIP_BENCH_REPORT=0` to skip the tables, `PINGRIP_BENCH_CRITERION=0` to skip the
//! groups.

mod common;

use common::{median_time, ms, part};
use criterion::{BenchmarkId, Criterion, criterion_group};
use pingrip_geometry::Part;
use pingrip_planner::enumerate;
use pingrip_planner::twins::enumerate_brute;
use pingrip_planner::{Candidates, GraspSet};
use pingrip_planner::{EnumerateOptions, Gripper, PreparedPart, Pruning};
use std::hint::black_box;
use std::time::{Duration, Instant};

const PARTS: [&str; 2] = ["tetrahedron", "poly10"];
const TABLE_K: std::ops::RangeInclusive<u32> = 3..=7;
const H: u32 = 10;

/// The default cell with K×K pins and H levels; `scale` > 1 shrinks pitch, pin radius and
/// height step alike, i.e. makes the part `scale` times larger in grid units.
fn gripper(k: u32, scale: f64) -> Gripper {
    let d = Gripper::default();
    Gripper {
        grid: k,
        height_levels: H,
        pitch: d.pitch / scale,
        pin_radius: d.pin_radius / scale,
        height_step: d.height_step / scale,
        ..d
    }
}

fn run(prep: &PreparedPart, g: &Gripper, pruning: Pruning) -> GraspSet {
    enumerate(
        prep,
        g,
        &EnumerateOptions {
            pruning,
            ..EnumerateOptions::paper()
        },
    )
}

fn totals(set: &GraspSet) -> Candidates {
    let mut c = Candidates::default();
    for b in &set.per_bottom {
        c.add(&b.candidates);
    }
    c
}

/// The Table-1 sweep with one `PreparedPart` per part for all K (K and H do not enter it).
fn sweep_prepared_once(parts: &[(&str, Part)]) -> usize {
    let mut n = 0;
    for (_, p) in parts {
        let prep = PreparedPart::new(p, &gripper(3, 1.0));
        for k in TABLE_K {
            n += run(&prep, &gripper(k, 1.0), Pruning::ProjectionShell)
                .grasps
                .len();
        }
    }
    n
}

fn bench_table1(c: &mut Criterion) {
    let parts: Vec<(&str, Part)> = PARTS.iter().map(|n| (*n, part(n))).collect();
    let mut group = c.benchmark_group("grasps/table1_sweep");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    // The goal "sweep < 100 ms": both parts, K = 3..7, prepare + enumerate (P+S).
    group.bench_function("both_parts_k3-7_prepare+ps", |b| {
        b.iter(|| {
            let mut n = 0;
            for (_, p) in &parts {
                for k in TABLE_K {
                    let g = gripper(k, 1.0);
                    let prep = PreparedPart::new(black_box(p), &g);
                    n += run(&prep, &g, Pruning::ProjectionShell).grasps.len();
                }
            }
            n
        })
    });
    // PreparedPart caches step (1) per quadruple, shared by every K and H: prepare once
    // per part, then K = 3..7.
    group.bench_function("both_parts_k3-7_prepare_once+ps", |b| {
        b.iter(|| sweep_prepared_once(black_box(&parts)))
    });
    group.finish();
    for (name, p) in &parts {
        let mut group = c.benchmark_group(format!("grasps/{name}"));
        group
            .sample_size(10)
            .warm_up_time(Duration::from_millis(300))
            .measurement_time(Duration::from_secs(2));
        for k in TABLE_K {
            let g = gripper(k, 1.0);
            let prep = PreparedPart::new(p, &g);
            group.bench_with_input(BenchmarkId::new("prepare+ps", k), &k, |b, _| {
                b.iter(|| {
                    let prep = PreparedPart::new(black_box(p), &g);
                    run(&prep, &g, Pruning::ProjectionShell).grasps.len()
                })
            });
            for (label, pruning) in [
                ("ps_prepared", Pruning::ProjectionShell),
                ("s_prepared", Pruning::Shell),
                ("n_prepared", Pruning::None),
            ] {
                group.bench_with_input(BenchmarkId::new(label, k), &k, |b, _| {
                    b.iter(|| run(black_box(&prep), &g, pruning).grasps.len())
                });
            }
        }
        group.finish();
    }
}

fn report_table1(parts: &[(&str, Part)]) {
    let budget = Duration::from_millis(600);
    println!("\n### Table 1 sweep (all bottoms, H = {H}, --paper); times: median wall, ms\n");
    println!(
        "| part | K | grasps | prototypes | N | S | P+S | prepare+P+S | P+S (prepared) | S | N |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let mut sweep = Duration::ZERO;
    for (name, p) in parts {
        for k in TABLE_K {
            let g = gripper(k, 1.0);
            let prep = PreparedPart::new(p, &g);
            let set = run(&prep, &g, Pruning::ProjectionShell);
            let c = totals(&set);
            let full = median_time(budget, 15, || {
                let prep = PreparedPart::new(p, &g);
                run(&prep, &g, Pruning::ProjectionShell).grasps.len()
            });
            sweep += full;
            let t = [Pruning::ProjectionShell, Pruning::Shell, Pruning::None]
                .map(|pr| median_time(budget, 15, || run(&prep, &g, pr).grasps.len()));
            println!(
                "| {name} | {k} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                set.grasps.len(),
                set.prototypes(),
                c.none,
                c.shell,
                c.projection_shell,
                ms(full),
                ms(t[0]),
                ms(t[1]),
                ms(t[2]),
            );
        }
    }
    println!(
        "\nsum of the prepare+P+S medians (the whole sweep): {} ms",
        ms(sweep)
    );
    let once = median_time(Duration::from_secs(2), 9, || sweep_prepared_once(parts));
    println!("whole sweep, one PreparedPart per part: {} ms", ms(once));

    println!("\n### One bottom (bottom 0, counts only), as the paper's Table 1\n");
    println!("| part | K | grasps | prototypes | N | S | P+S |");
    println!("|---|---|---|---|---|---|---|");
    for (name, p) in parts {
        for k in TABLE_K {
            let g = gripper(k, 1.0);
            let prep = PreparedPart::new(p, &g);
            let set = run(&prep, &g, Pruning::ProjectionShell);
            let b = &set.per_bottom[0];
            let c = b.candidates;
            println!(
                "| {name} | {k} | {} | {} | {} | {} | {} |",
                b.grasps, b.prototypes, c.none, c.shell, c.projection_shell
            );
        }
    }
}

fn report_brute(parts: &[(&str, Part)]) {
    println!("\n### Brute force vs pruned (prepared part, all bottoms; brute: 1 run)\n");
    println!(
        "| part | K | grasps (pruned / brute) | P+S prepared (ms) | prepare+P+S (ms) | brute (ms) | brute / P+S prepared | brute / prepare+P+S |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for (name, p) in parts {
        for k in [5, 7] {
            let g = gripper(k, 1.0);
            let prep = PreparedPart::new(p, &g);
            let set = run(&prep, &g, Pruning::ProjectionShell);
            let fast = median_time(Duration::from_millis(600), 15, || {
                run(&prep, &g, Pruning::ProjectionShell).grasps.len()
            });
            let cold = median_time(Duration::from_millis(600), 15, || {
                let prep = PreparedPart::new(p, &g);
                run(&prep, &g, Pruning::ProjectionShell).grasps.len()
            });
            let t = Instant::now();
            let brute = enumerate_brute(&prep, &g, true);
            let slow = t.elapsed();
            println!(
                "| {name} | {k} | {} / {} | {} | {} | {} | {:.0} | {:.0} |",
                set.grasps.len(),
                brute.grasps.len(),
                ms(fast),
                ms(cold),
                ms(slow),
                slow.as_secs_f64() / fast.as_secs_f64(),
                slow.as_secs_f64() / cold.as_secs_f64()
            );
        }
    }
}

fn report_scaling(parts: &[(&str, Part)]) {
    let budget = Duration::from_millis(400);
    println!("\n### Growth with K (prepared, P+S, all bottoms)\n");
    println!("| part | K | grasps | prototypes | N | P+S | P+S time (ms) |");
    println!("|---|---|---|---|---|---|---|");
    for (name, p) in parts {
        for k in [3, 5, 7, 10, 13, 16] {
            let g = gripper(k, 1.0);
            let prep = PreparedPart::new(p, &g);
            let set = run(&prep, &g, Pruning::ProjectionShell);
            let c = totals(&set);
            let t = median_time(budget, 9, || {
                run(&prep, &g, Pruning::ProjectionShell).grasps.len()
            });
            println!(
                "| {name} | {k} | {} | {} | {} | {} | {} |",
                set.grasps.len(),
                set.prototypes(),
                c.none,
                c.projection_shell,
                ms(t)
            );
        }
    }
    println!("\n### Growth with the part's size D in grid units (K = 16, part scaled by s)\n");
    println!(
        "| part | s | grasps | prototypes | S | P+S | P+S time (ms) | time / time(s=1) | s⁶ |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for (name, p) in parts {
        let mut base = None;
        for s in [1.0, 1.5, 2.0, 3.0] {
            let g = gripper(16, s);
            let prep = PreparedPart::new(p, &g);
            let set = run(&prep, &g, Pruning::ProjectionShell);
            let c = totals(&set);
            let t = median_time(budget, 5, || {
                run(&prep, &g, Pruning::ProjectionShell).grasps.len()
            });
            let b = *base.get_or_insert(t);
            println!(
                "| {name} | {s} | {} | {} | {} | {} | {} | {:.1} | {:.0} |",
                set.grasps.len(),
                set.prototypes(),
                c.shell,
                c.projection_shell,
                ms(t),
                t.as_secs_f64() / b.as_secs_f64(),
                f64::powi(s, 6)
            );
        }
    }
    println!(
        "\n### Growth with the number of faces N (K = 5, cold: prepare + P+S, 1 run; large parts on a 1-in-m sample of the quadruples, time × m extrapolated)\n"
    );
    println!(
        "| part | faces | bottoms | quadruples | m | grasps (sample) | time of sample (ms) | full time, est. (ms) | µs / quadruple |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for name in [
        "tetrahedron",
        "dented_octahedron",
        "poly10",
        "chamfered_block",
        "ellipsoid136",
    ] {
        let p = part(name);
        let g = gripper(5, 1.0);
        let prep = PreparedPart::new(&p, &g);
        let quads: u64 = prep
            .bottoms
            .iter()
            .map(|b| {
                let n = b.pin_faces.len() as u64;
                n * n.saturating_sub(1) * n.saturating_sub(2) / 6
            })
            .sum();
        let m = (quads / 3000).max(1) as u32;
        let opts = EnumerateOptions {
            pruning: Pruning::ProjectionShell,
            shard: (m > 1).then_some((0, m)),
            ..EnumerateOptions::default()
        };
        let t = Instant::now();
        let prep = PreparedPart::new(&p, &g);
        let set = enumerate(
            &prep,
            &g,
            &EnumerateOptions {
                paper: true,
                ..opts
            },
        );
        let el = t.elapsed();
        let sampled = quads.div_ceil(m as u64);
        println!(
            "| {name} | {} | {} | {quads} | {m} | {} | {} | {} | {:.1} |",
            p.faces.len(),
            prep.bottoms.len(),
            set.grasps.len(),
            ms(el),
            ms(el * m),
            el.as_secs_f64() * 1e6 / sampled as f64
        );
    }
}

criterion_group!(benches, bench_table1);

fn main() {
    if !common::criterion_then_report(benches) {
        return;
    }
    let parts: Vec<(&str, Part)> = PARTS.iter().map(|n| (*n, part(n))).collect();
    report_table1(&parts);
    report_brute(&parts);
    report_scaling(&parts);
}
