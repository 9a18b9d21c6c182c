//! Prints graph sizes and phase times (quick look; benches measure).
use pingrip_geometry::mesh::{LoadOptions, load_part};
use pingrip_planner::ManipulationGraph;
use pingrip_planner::enumerate;
use pingrip_planner::{EnumerateOptions, Gripper, PreparedPart};
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .unwrap_or_else(|| "deploy/parts/tetrahedron.obj".into());
    let k: u32 = args.next().map(|s| s.parse().expect("K")).unwrap_or(5);
    let part = load_part(path.as_ref(), &LoadOptions::default()).expect("part loads");
    let g = Gripper {
        grid: k,
        ..Gripper::default()
    };
    let t = Instant::now();
    let prep = PreparedPart::new(&part, &g);
    let set = enumerate(
        &prep,
        &g,
        &EnumerateOptions {
            paper: std::env::var("PAPER").is_ok(),
            ..EnumerateOptions::default()
        },
    );
    println!("feasible {}", set.feasible());
    println!(
        "grasps {} prototypes {} in {:?}",
        set.grasps.len(),
        set.prototypes(),
        t.elapsed()
    );
    let graph = ManipulationGraph::build(&prep, set.grasps, &g).expect("graph");
    println!(
        "nodes {} edges {} layers {} times {:?}",
        graph.num_nodes(),
        graph.edges.num_edges(),
        graph.num_layers(),
        graph.times
    );
}
