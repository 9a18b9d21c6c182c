//! Prints Table-1 style counts for a part over K = 3..7 (quick look; benches measure).
use pingrip_geometry::mesh::{LoadOptions, load_part};
use pingrip_planner::enumerate;
use pingrip_planner::{EnumerateOptions, Gripper, PreparedPart};
use std::time::Instant;

fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "deploy/parts/tetrahedron.obj".into());
    let part = load_part(path.as_ref(), &LoadOptions::default()).expect("part loads");
    for k in 3..=7 {
        let g = Gripper {
            grid: k,
            ..Gripper::default()
        };
        let t = Instant::now();
        let prep = PreparedPart::new(&part, &g);
        let set = enumerate(&prep, &g, &EnumerateOptions::paper());
        let el = t.elapsed();
        let mut c = pingrip_planner::Candidates::default();
        for b in &set.per_bottom {
            c.add(&b.candidates);
        }
        println!(
            "K={k} grasps={} prototypes={} N={} S={} PS={} feasible={} t={:?}",
            set.grasps.len(),
            set.prototypes(),
            c.none,
            c.shell,
            c.projection_shell,
            set.feasible(),
            el
        );
        if k == 5 {
            let t = Instant::now();
            let b = pingrip_planner::twins::enumerate_brute(&prep, &g, true);
            println!("  brute grasps={} t={:?}", b.grasps.len(), t.elapsed());
        }
    }
}
