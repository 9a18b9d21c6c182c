//! A restarted grasp-enum instance republishes a job's shard either from its shard file
//! (read the job, read the file) or by recomputing it (read the job, prepare the part,
//! plan the work and enumerate the shard). This measures both on the demo's job and on CAD
//! parts, to decide whether shard files earn their keep (issue 15).
//!
//! `cargo bench -p pingrip-store --bench restart` prints a markdown table. The store is
//! in `/dev/shm` where it exists, as deployed (in RAM). `PINGRIP_BENCH_RUNS` sets the
//! runs per case (default 5; the CAD enumerations take seconds each).
use std::path::PathBuf;
use std::time::{Duration, Instant};

use pingrip_planner::{EnumerateOptions, Gripper, PreparedPart, Pruning, enumerate};
use pingrip_store::{JobMeta, JobStore};
use pingrip_test_fixtures::{cad_path, gripper, part_path};

/// (label, part file, format, gripper, shards)
fn cases() -> Vec<(&'static str, PathBuf, &'static str, Gripper, u32)> {
    vec![
        (
            "tetrahedron, 4×4 (the demo's job)",
            part_path("tetrahedron.obj"),
            "obj",
            gripper(4),
            2,
        ),
        (
            "poly10, default cell",
            part_path("poly10.obj"),
            "obj",
            Gripper::default(),
            2,
        ),
        (
            "filleted block (CAD), default cell",
            cad_path("filleted_block.stl"),
            "stl",
            Gripper::default(),
            2,
        ),
        (
            "hex nut (CAD), default cell",
            cad_path("hex_nut.stl"),
            "stl",
            Gripper::default(),
            2,
        ),
    ]
}

fn median(mut v: Vec<Duration>) -> f64 {
    v.sort();
    v[v.len() / 2].as_secs_f64() * 1e3
}

fn main() {
    let runs: usize = std::env::var("PINGRIP_BENCH_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(5)
        .max(1);
    let base = if std::path::Path::new("/dev/shm").is_dir() {
        PathBuf::from("/dev/shm")
    } else {
        std::env::temp_dir()
    };
    let dir = tempfile::tempdir_in(base).expect("a scratch store");
    let store = JobStore::open(dir.path()).expect("the store");
    println!(
        "# Restart of one grasp-enum shard: shard file against recomputing ({runs} runs, medians, ms)\n"
    );
    println!(
        "| job | grasps in shard 0 | file size | from the file | recomputed | recomputed / file |"
    );
    println!("|---|---|---|---|---|---|");
    for (job, (label, path, format, gripper, shards)) in cases().into_iter().enumerate() {
        let job = job as u64 + 1;
        let bytes = std::fs::read(&path).expect("the part file");
        let meta = JobMeta {
            name: label.into(),
            format: format.into(),
            gripper: gripper.clone(),
            shard_count: shards,
        };
        store.write_job(job, &meta, &bytes).expect("store the job");
        let opts = EnumerateOptions {
            pruning: Pruning::ProjectionShell,
            shard: Some((0, shards)),
            ..EnumerateOptions::default()
        };
        // Recompute: what a restarted instance does without the file.
        let mut recompute = Vec::new();
        let mut grasps = Vec::new();
        for _ in 0..runs {
            let t = Instant::now();
            let stored = store.read_job(job).expect("read the job");
            let prep = PreparedPart::new(&stored.part, &stored.meta.gripper);
            // `enumerate` plans the work itself.
            grasps = enumerate(&prep, &stored.meta.gripper, &opts).grasps;
            recompute.push(t.elapsed());
        }
        store
            .write_shard(job, 0, shards, &grasps)
            .expect("write the shard");
        let size = std::fs::metadata(store.shard_path(job, 0, shards))
            .map(|m| m.len())
            .unwrap_or(0);
        // From the file: what it does with it.
        let mut from_file = Vec::new();
        for _ in 0..runs.max(20) {
            let t = Instant::now();
            let _ = store.read_job(job).expect("read the job");
            let back = store
                .read_shard(job, 0, shards)
                .expect("read the shard")
                .expect("the shard is there");
            from_file.push(t.elapsed());
            assert_eq!(back.len(), grasps.len());
        }
        let (f, r) = (median(from_file), median(recompute));
        println!(
            "| {label} | {} | {:.1} MB | {f:.2} | {r:.2} | {:.1}× |",
            grasps.len(),
            size as f64 / 1e6,
            r / f
        );
    }
}
