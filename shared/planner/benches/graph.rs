//! The manipulation graph (section 3.2): δ* of every grasp, edges by 3-D dominance, the
//! whole build, the brute-force edge builder (ratio at K = 5), the time merely to write
//! as many `(u32, u32)` pairs as there are edges (the "within 10×" bound), and the
//! artifact's save and load against a rebuild.
//!
//! Cases: tetrahedron K = 5 (the paper's section 3.3 size) and K = 8, poly10 K = 5, H = 10;
//! "all" = every grasp of `--paper`, "feasible" = the physically feasible grasps only.
//!
//! Run: `cargo bench -p pingrip-planner --bench graph`. After the criterion groups,
//! `main` prints markdown tables (sizes, phase medians, brute-force ratio, K = 4..12
//! growth and where the edge list would exhaust memory). `PINGRIP_BENCH_REPORT=0` skips
//! the tables, `PINGRIP_BENCH_CRITERION=0` the groups.

mod common;

use common::{median_time, ms, part};
use criterion::{Criterion, criterion_group};
use pingrip_geometry::Part;
use pingrip_planner::Grasp;
use pingrip_planner::NodeSet;
use pingrip_planner::enumerate;
use pingrip_planner::ics::Ics;
use pingrip_planner::twins;
use pingrip_planner::twins::{build_edges, build_edges_brute};
use pingrip_planner::{EnumerateOptions, Gripper, PreparedPart};
use pingrip_planner::{ManipulationGraph, persist};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::{Duration, Instant};

const H: u32 = 10;

/// One benchmarked graph: part, K and which grasps.
struct Case {
    label: String,
    part: Part,
    gripper: Gripper,
    paper: bool,
    prep: PreparedPart,
    grasps: Vec<Grasp>,
}

fn case(name: &str, k: u32, feasible_only: bool) -> Case {
    let part = part(name);
    let gripper = Gripper {
        grid: k,
        height_levels: H,
        ..Gripper::default()
    };
    let paper = !feasible_only;
    let prep = PreparedPart::new(&part, &gripper);
    let set = enumerate(
        &prep,
        &gripper,
        &EnumerateOptions {
            paper,
            ..Default::default()
        },
    );
    let grasps = set
        .grasps
        .into_iter()
        .filter(|g| paper || g.feasible())
        .collect();
    let which = if feasible_only { "feasible" } else { "all" };
    Case {
        label: format!("{name}_k{k}_{which}"),
        part,
        gripper,
        paper,
        prep,
        grasps,
    }
}

fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    for (name, k) in [("tetrahedron", 5), ("tetrahedron", 8), ("poly10", 5)] {
        for feasible_only in [false, true] {
            out.push(case(name, k, feasible_only));
        }
    }
    out
}

fn regions(c: &Case) -> Vec<Ics> {
    let step = c.gripper.step();
    twins::regions(&c.prep, &c.grasps, step)
}

fn build(c: &Case) -> ManipulationGraph {
    ManipulationGraph::build(&c.prep, c.grasps.clone(), &c.gripper).expect("graph builds")
}

/// The lower bound of the "within 10×" goal: allocate and fill as many edge pairs.
fn write_edges(e: usize) -> Vec<(u32, u32)> {
    let mut v = Vec::with_capacity(e);
    for i in 0..e as u32 {
        v.push((i >> 4, i.wrapping_mul(0x9e37_79b9)));
    }
    v
}

fn artifact_path(label: &str) -> PathBuf {
    std::env::temp_dir().join(format!("pingrip-bench-{}-{label}.pgr", std::process::id()))
}

fn bench_graph(c: &mut Criterion) {
    for cs in cases() {
        let mut group = c.benchmark_group(format!("graph/{}", cs.label));
        group
            .sample_size(10)
            .warm_up_time(Duration::from_millis(300))
            .measurement_time(Duration::from_secs(2));
        let regs = regions(&cs);
        let nodes = NodeSet::new(&cs.grasps, cs.gripper.grid);
        let graph = build(&cs);
        let e = graph.edges.num_edges();
        let key = persist::artifact_key(&cs.part, &cs.gripper, cs.paper);
        let path = artifact_path(&cs.label);
        persist::save(&graph, &path, &key).expect("artifact saves");
        group.bench_function("ics_all_grasps", |b| {
            b.iter(|| regions(black_box(&cs)).len())
        });
        group.bench_function("nodes", |b| {
            b.iter(|| {
                NodeSet::new(black_box(&cs.grasps), cs.gripper.grid)
                    .nodes
                    .len()
            })
        });
        group.bench_function("edges_dominance", |b| {
            b.iter(|| {
                build_edges(black_box(&cs.grasps), &regs, &nodes)
                    .expect("edges")
                    .num_edges()
            })
        });
        group.bench_function("build_total", |b| {
            b.iter(|| build(black_box(&cs)).edges.num_edges())
        });
        group.bench_function("write_edge_pairs", |b| {
            b.iter(|| write_edges(black_box(e)).len())
        });
        group.bench_function("artifact_save", |b| {
            b.iter(|| persist::save(black_box(&graph), &path, &key).expect("saves"))
        });
        group.bench_function("artifact_load", |b| {
            b.iter(|| {
                persist::load(black_box(&path), &key, &cs.prep, &cs.gripper)
                    .expect("loads")
                    .edges
                    .num_edges()
            })
        });
        group.finish();
        let _ = std::fs::remove_file(&path);
    }
}

fn mib(bytes: u64) -> String {
    format!("{:.1}", bytes as f64 / (1u64 << 20) as f64)
}

fn report_cases(cases: &[Case]) {
    let budget = Duration::from_millis(800);
    println!("\n### Graph phases (median wall, ms)\n");
    println!(
        "| case | grasps | layers | nodes | edges | CSR MiB | ICS | nodes | edges (dominance) | build | write pairs | build / write | save | load | artifact MiB |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for c in cases {
        let regs = regions(c);
        let nodes = NodeSet::new(&c.grasps, c.gripper.grid);
        let graph = build(c);
        let e = graph.edges.num_edges();
        let t_ics = median_time(budget, 15, || regions(c).len());
        let t_nodes = median_time(budget, 15, || NodeSet::new(&c.grasps, c.gripper.grid));
        let t_edges = median_time(budget, 9, || {
            build_edges(&c.grasps, &regs, &nodes)
                .expect("edges")
                .num_edges()
        });
        let t_build = median_time(budget, 9, || build(c).edges.num_edges());
        let t_write = median_time(budget, 15, || write_edges(e).len());
        let key = persist::artifact_key(&c.part, &c.gripper, c.paper);
        let path = artifact_path(&c.label);
        let t_save = median_time(budget, 9, || {
            persist::save(&graph, &path, &key).expect("save")
        });
        let size = std::fs::metadata(&path).map_or(0, |m| m.len());
        let t_load = median_time(budget, 9, || {
            persist::load(&path, &key, &c.prep, &c.gripper)
                .expect("load")
                .num_nodes()
        });
        let _ = std::fs::remove_file(&path);
        println!(
            "| {} | {} | {} | {} | {e} | {} | {} | {} | {} | {} | {} | {:.1} | {} | {} | {} |",
            c.label,
            c.grasps.len(),
            graph.num_layers(),
            graph.num_nodes(),
            mib(graph.edges.memory_bytes() as u64),
            ms(t_ics),
            ms(t_nodes),
            ms(t_edges),
            ms(t_build),
            ms(t_write),
            t_build.as_secs_f64() / t_write.as_secs_f64(),
            ms(t_save),
            ms(t_load),
            mib(size),
        );
    }
}

fn report_brute(cases: &[Case]) {
    println!("\n### Brute-force edge builder vs dominance at K = 5 (brute: 1 run)\n");
    println!(
        "| case | nodes | edges (dominance / brute) | dominance (ms) | brute (ms) | brute / dominance |"
    );
    println!("|---|---|---|---|---|---|");
    for c in cases.iter().filter(|c| c.gripper.grid == 5) {
        let graph = build(c);
        let fast = median_time(Duration::from_millis(800), 9, || {
            build_edges(&graph.grasps, &graph.regions, &graph.nodes)
                .expect("edges")
                .num_edges()
        });
        let t = Instant::now();
        let brute = build_edges_brute(&graph.grasps, &graph.regions, &graph.nodes).expect("brute");
        let slow = t.elapsed();
        println!(
            "| {} | {} | {} / {} | {} | {} | {:.0} |",
            c.label,
            graph.num_nodes(),
            graph.edges.num_edges(),
            brute.num_edges(),
            ms(fast),
            ms(slow),
            slow.as_secs_f64() / fast.as_secs_f64()
        );
    }
}

fn mem_total_bytes() -> u64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("MemTotal:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<u64>().ok())
        })
        .map_or(0, |kib| kib * 1024)
}

fn report_sizes() {
    println!(
        "\n### Growth with K (all grasps, --paper, H = {H}; one build each, phase times from BuildTimes)\n"
    );
    println!(
        "| part | K | grasps | layers | nodes | edges | edges × 8 B (MiB) | CSR MiB | artifact MiB | ICS ms | edges ms |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let mem = mem_total_bytes();
    for name in ["tetrahedron", "poly10"] {
        let mut last: Option<(f64, f64)> = None;
        let mut slope = 0.0;
        for k in 4..=12 {
            let c = case(name, k, false);
            let graph = build(&c);
            let e = graph.edges.num_edges();
            let key = persist::artifact_key(&c.part, &c.gripper, c.paper);
            let path = artifact_path(&c.label);
            persist::save(&graph, &path, &key).expect("save");
            let size = std::fs::metadata(&path).map_or(0, |m| m.len());
            let _ = std::fs::remove_file(&path);
            println!(
                "| {name} | {k} | {} | {} | {} | {e} | {} | {} | {} | {} | {} |",
                c.grasps.len(),
                graph.num_layers(),
                graph.num_nodes(),
                mib(e as u64 * 8),
                mib(graph.edges.memory_bytes() as u64),
                mib(size),
                ms(graph.times.ics),
                ms(graph.times.edges),
            );
            let point = ((k as f64).ln(), (e.max(1) as f64).ln());
            if let Some(p) = last {
                slope = (point.1 - p.1) / (point.0 - p.0);
            }
            last = Some(point);
        }
        if let Some((lk, le)) = last {
            // edges ≈ e12 (K / 12)^slope; memory runs out when edges × 8 B > MemTotal.
            let k_out = (lk + ((mem as f64 / 8.0).ln() - le) / slope).exp();
            println!(
                "\n{name}: edges grow like K^{slope:.2} between K = 11 and 12; {} GiB of RAM holds {:.2e} edge pairs (8 B), reached near K ≈ {k_out:.0}\n",
                mem >> 30,
                mem as f64 / 8.0
            );
        }
    }
}

criterion_group!(benches, bench_graph);

fn main() {
    if !common::criterion_then_report(benches) {
        return;
    }
    let cases = cases();
    report_cases(&cases);
    report_brute(&cases);
    report_sizes();
}
