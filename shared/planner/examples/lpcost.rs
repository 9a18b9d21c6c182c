//! Rough cost of the equilibrium LPs (quick look; benches measure).
use pingrip_geometry::mesh::{LoadOptions, load_part};
use pingrip_planner::twins::all_quadruples;
use pingrip_planner::twins::{EquilibriumLp, EquilibriumMap, positive_mu};
use pingrip_planner::{Gripper, PreparedPart};
use std::time::Instant;

fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "deploy/parts/poly10.obj".into());
    let part = load_part(path.as_ref(), &LoadOptions::default()).expect("part loads");
    let g = Gripper::default();
    let t = Instant::now();
    let prep = PreparedPart::new(&part, &g);
    println!("prepare {:?}", t.elapsed());
    let t = Instant::now();
    let mut n = 0;
    let mut feas = 0;
    for q in all_quadruples(&prep) {
        let b = &prep.bottoms[q.bottom as usize];
        let f = q.faces.map(|i| &b.pin_faces[i as usize]);
        if let Some(mu) = positive_mu(f) {
            n += 1;
            let map = EquilibriumMap::new(f, mu);
            let mut lp = EquilibriumLp::new(&b.support, f, &map);
            if lp.feasible().is_some() {
                feas += 1;
                for i in 0..3 {
                    lp.project(i);
                }
            }
        }
    }
    println!(
        "LPs solved: {}",
        pingrip_planner::twins::LP_COUNT.load(std::sync::atomic::Ordering::Relaxed)
    );
    println!(
        "{n} spanning quadruples, {feas} feasible, LPs {:?}",
        t.elapsed()
    );
}
