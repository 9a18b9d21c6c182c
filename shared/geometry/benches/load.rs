//! Load time of a part: the largest CAD fixture (deploy/parts/cad/turned_shaft.stl,
//! 7 872 triangles) and a generated 10 000-triangle sphere written as binary STL, each
//! read from a file with the default options (weld, sliver check, crossing sweep) and
//! with strict ones. Run with `cargo bench -p pingrip-geometry --bench load`.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use pingrip_geometry::mesh::{LoadOptions, load_part};

/// A UV sphere of radius 20 mm with `slices` × (`stacks` − 1) × 2 triangles, as binary STL.
fn sphere_stl(slices: usize, stacks: usize) -> Vec<u8> {
    let point = |i: usize, j: usize| -> [f32; 3] {
        // The poles and the seam exactly, so that strict loading closes the surface.
        let j = j % slices;
        if i == 0 || i == stacks {
            return [0.0, 0.0, if i == 0 { 20.0 } else { -20.0 }];
        }
        let theta = std::f64::consts::PI * i as f64 / stacks as f64;
        let phi = 2.0 * std::f64::consts::PI * j as f64 / slices as f64;
        let r = 20.0;
        [
            (r * theta.sin() * phi.cos()) as f32,
            (r * theta.sin() * phi.sin()) as f32,
            (r * theta.cos()) as f32,
        ]
    };
    let mut triangles = Vec::new();
    for i in 0..stacks {
        for j in 0..slices {
            let (a, b) = (point(i, j), point(i, j + 1));
            let (c, d) = (point(i + 1, j), point(i + 1, j + 1));
            if i > 0 {
                triangles.push([a, c, b]);
            }
            if i + 1 < stacks {
                triangles.push([b, c, d]);
            }
        }
    }
    let mut bytes = vec![b' '; 80];
    bytes.extend((triangles.len() as u32).to_le_bytes());
    for t in &triangles {
        bytes.extend([0u8; 12]);
        for p in t {
            for c in p {
                bytes.extend(c.to_le_bytes());
            }
        }
        bytes.extend([0u8; 2]);
    }
    bytes
}

fn bench_file(c: &mut Criterion, label: &str, path: &Path) {
    for (mode, opts) in [
        ("default", LoadOptions::default()),
        (
            "strict",
            LoadOptions {
                strict: true,
                ..LoadOptions::default()
            },
        ),
    ] {
        let part = load_part(path, &opts).unwrap_or_else(|e| panic!("{label}: {e}"));
        eprintln!(
            "{label} ({mode}): {} triangles, {} convex faces",
            part.report.triangles_in, part.report.convex_faces
        );
        c.bench_function(&format!("load {label} ({mode})"), |b| {
            b.iter(|| load_part(black_box(path), &opts).map(|p| p.faces.len()))
        });
    }
}

fn load(c: &mut Criterion) {
    let shaft = pingrip_test_fixtures::cad_path("turned_shaft.stl");
    bench_file(c, "turned_shaft.stl", &shaft);

    let sphere =
        std::env::temp_dir().join(format!("pingrip-bench-sphere-{}.stl", std::process::id()));
    // 100 slices × 50 rows of quads, less the pole triangles: 10 000 triangles.
    std::fs::write(&sphere, sphere_stl(100, 51)).expect("write the sphere");
    bench_file(c, "sphere10k.stl", &sphere);
    std::fs::remove_file(&sphere).ok();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = load
}
criterion_main!(benches);
