//! The QP's settled pose against an independent check: on thousands of random small
//! cases (a bundled part at a random pose under a 4×4 pin array with random
//! extensions), whenever the simulator settles, the brute-force distance from every
//! pin axis to every mesh triangle is at least the pin radius (within tolerance).

use pingrip_gripper::sim::motion::centroid;
use pingrip_gripper::sim::{Config, MotionSettings, PinArray, Scene, settle};

use crate::common::{Rng, brute_depth};

const PARTS: [&str; 4] = [
    "tetrahedron.obj",
    "poly10.obj",
    "chamfered_block.obj",
    "dented_octahedron.obj",
];

#[test]
fn settled_poses_have_no_penetration_by_an_independent_check() {
    let pins = PinArray {
        grid: 4,
        pitch: 10.0,
        radius: 1.0,
    };
    let settings = MotionSettings::default();
    let scenes: Vec<Scene> = PARTS
        .iter()
        .flat_map(|name| {
            let part = pingrip_test_fixtures::bundled(name);
            (0..part.hull.len().min(3)).map(move |b| Scene::on_bottom(&part, b).unwrap())
        })
        .collect();
    let mut rng = Rng::new(17);
    let (mut cases, mut penetrating, mut settled, mut pushed) = (0, 0, 0, 0);
    while cases < 6000 {
        let scene = &scenes[rng.below(scenes.len() as u64) as usize];
        let pose = [
            rng.range(0.0, 30.0),
            rng.range(0.0, 30.0),
            rng.range(-3.2, 3.2),
        ];
        let jaw = scene.top + rng.range(0.5, 10.0);
        let mut config = Config {
            jaw,
            ext: vec![0.0; 16],
        };
        // Tips anywhere from the plate to just over the part's top.
        // over the part.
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
        for _ in 0..4 {
            config.ext[over[rng.below(over.len() as u64) as usize]] =
                (jaw - rng.range(0.0, scene.top + 2.0)).max(0.0);
        }
        let before = brute_depth(scene, &pins, &config, pose);
        // Deeper than half the radius the axis may already be in the part: no push
        // direction, not a case the QP is for.
        if before > 0.5 * pins.radius {
            continue;
        }
        cases += 1;
        if before > settings.tolerance {
            penetrating += 1;
        }
        let mut after = pose;
        if settle(scene, &pins, &config, &mut after, &settings).is_ok() {
            settled += 1;
            let depth = brute_depth(scene, &pins, &config, after);
            assert!(
                depth <= 1e-5,
                "{} bottom {}: pose {pose:?} → {after:?}, config {config:?}: still {depth} mm deep",
                scene.name,
                scene.bottom
            );
            if before <= settings.tolerance {
                assert_eq!(after, pose, "a clear pose must not move");
            } else {
                pushed += 1;
            }
        }
    }
    eprintln!("{cases} cases, {penetrating} penetrating, {settled} settled, {pushed} pushed clear");
    assert!(
        pushed >= 500,
        "only {pushed} of {penetrating} penetrating cases pushed clear"
    );
    assert!(
        settled * 10 >= cases * 9,
        "only {settled} of {cases} cases settled"
    );
}
