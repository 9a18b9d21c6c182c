//! Loading one 10 M element `u32` section of a graph artifact (the size of a large
//! graph's edge targets): streamed into place by `ArtifactFile::read_u32s`, against
//! `read_artifact` (every section as bytes) followed by `bytes_to_u32s`.
//!
//! Run: `cargo bench -p pingrip-planner --bench artifact`.

use criterion::{Criterion, criterion_group, criterion_main};
use pingrip_planner::artifact::{
    ArtifactFile, ArtifactKey, bytes_to_u32s, read_artifact, u32s_to_bytes, write_artifact,
};
use std::hint::black_box;

const KEY: ArtifactKey = ArtifactKey {
    part_hash: 0x1122_3344_5566_7788,
    gripper_hash: 0x99aa_bbcc_ddee_ff00,
    algorithm_version: 3,
};

fn bench(c: &mut Criterion) {
    let path = std::env::temp_dir().join(format!("pingrip-artifact-bench-{}", std::process::id()));
    let values: Vec<u32> = (0..10_000_000u32)
        .map(|i| i.wrapping_mul(2_654_435_761))
        .collect();
    write_artifact(&path, &KEY, &[("targets", &u32s_to_bytes(&values))]).expect("writes");
    let mut g = c.benchmark_group("artifact_10m_u32");
    g.sample_size(10);
    g.bench_function("read_u32s", |b| {
        b.iter(|| {
            let v = ArtifactFile::open(&path, &KEY)
                .and_then(|mut f| f.read_u32s("targets"))
                .expect("loads");
            assert_eq!(v.len(), values.len());
            black_box(v)
        })
    });
    g.bench_function("read_artifact_then_decode", |b| {
        b.iter(|| {
            let sections = read_artifact(&path, &KEY).expect("reads");
            black_box(bytes_to_u32s("targets", &sections[0].1).expect("decodes"))
        })
    });
    g.finish();
    let _ = std::fs::remove_file(&path);
}

criterion_group!(benches, bench);
criterion_main!(benches);
