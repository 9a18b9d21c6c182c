//! The whole motion loop (increments, halving, jams) against the independent check: on
//! random closing motions of a bundled part under a 4×4 pin array, every motion that
//! ends without a jam leaves no pin in the part, by the brute-force distances.

use pingrip_gripper::sim::motion::centroid;
use pingrip_gripper::sim::{Config, MotionSettings, PinArray, Scene, run_motion};

use crate::common::{Rng, brute_depth};

#[test]
fn closing_motions_end_clear_of_the_part_by_an_independent_check() {
    let pins = PinArray {
        grid: 4,
        pitch: 10.0,
        radius: 1.0,
    };
    let settings = MotionSettings::default();
    let scenes: Vec<Scene> = ["tetrahedron.obj", "poly10.obj", "dented_octahedron.obj"]
        .iter()
        .flat_map(|name| {
            let part = pingrip_test_fixtures::bundled(name);
            (0..2).map(move |b| Scene::on_bottom(&part, b).unwrap())
        })
        .collect();
    let mut rng = Rng::new(4);
    let (mut cases, mut moved, mut clear) = (0, 0, 0);
    while cases < 300 {
        let scene = &scenes[rng.below(scenes.len() as u64) as usize];
        let pose = [
            rng.range(5.0, 25.0),
            rng.range(5.0, 25.0),
            rng.range(-3.2, 3.2),
        ];
        let c = centroid(scene, pose);
        let over: Vec<usize> = (0..16)
            .filter(|&i| {
                let (q, r) = pins.cell(i);
                (f64::from(q) * 10.0 - c[0]).hypot(f64::from(r) * 10.0 - c[1]) < scene.radius
            })
            .collect();
        if over.is_empty() {
            continue;
        }
        // Start clear: the jaw high enough that every tip is above the part.
        let mut from = Config {
            jaw: 0.0,
            ext: vec![0.0; 16],
        };
        for _ in 0..3 {
            from.ext[over[rng.below(over.len() as u64) as usize]] = rng.range(0.0, 10.0);
        }
        let longest = from.ext.iter().cloned().fold(0.0, f64::max);
        from.jaw = scene.top + longest + pins.radius + 0.01;
        if brute_depth(scene, &pins, &from, pose) > 0.0 {
            continue;
        }
        // Lower it while everything stays clear, so that the closing meets the part.
        loop {
            let lower = Config {
                jaw: from.jaw - 0.5,
                ..from.clone()
            };
            if lower.jaw < scene.top || brute_depth(scene, &pins, &lower, pose) > 0.0 {
                break;
            }
            from = lower;
        }
        cases += 1;
        let to = Config {
            jaw: (from.jaw - rng.range(0.5, 4.0)).max(scene.top + 0.01),
            ..from.clone()
        };
        let out = run_motion(scene, &pins, &from, &to, pose, &settings, &|| false);
        if out.pose != pose {
            moved += 1;
        }
        if out.jam.is_none() {
            clear += 1;
            assert_eq!(out.progress, 1.0);
            assert_eq!(out.config, to);
            let depth = brute_depth(scene, &pins, &out.config, out.pose);
            assert!(
                depth <= 1e-5,
                "{} bottom {}: {depth} mm deep after {from:?} → {to:?} from {pose:?}",
                scene.name,
                scene.bottom
            );
        } else {
            // A jam stops where the last increment was followed: clear there too.
            let depth = brute_depth(scene, &pins, &out.config, out.pose);
            assert!(depth <= 1e-5, "jammed {depth} mm deep");
            assert!(out.progress < 1.0);
        }
    }
    eprintln!("{cases} motions, {moved} moved the part, {clear} ended without a jam");
    assert!(moved >= 70, "only {moved} motions moved the part");
    assert!(clear >= 250, "only {clear} motions ended without a jam");
}
