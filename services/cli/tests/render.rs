//! `pingrip render grasp`: the SVG and PNG files of a grasp, its pins where
//! `grasps --json` puts them, and a clear error for an id the part does not have.

mod common;

use common::{grasps_json, pingrip, stderr, stdout, temp_dir, tetrahedron};

#[test]
fn render_grasp_writes_the_svg_and_png_with_the_grasps_pins() {
    let dir = temp_dir("render-grasp");
    let (svg, png) = (dir.join("g.svg"), dir.join("g.png"));
    let part = tetrahedron();
    let id = 7usize;
    let out = pingrip(&[
        "render",
        "grasp",
        part.to_str().unwrap(),
        "--grasp",
        &id.to_string(),
        "--out",
        svg.to_str().unwrap(),
        "--png",
        png.to_str().unwrap(),
        "--px-per-mm",
        "2",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stdout(&out).contains("wrote"), "{}", stdout(&out));
    let text = std::fs::read_to_string(&svg).expect("the SVG was written");
    let doc = grasps_json(&[]);
    let grasp = &doc["grasps"][id];
    assert_eq!(grasp["id"], id);
    for p in grasp["pins"].as_array().expect("pins") {
        let (q, r) = (p["q"].as_i64().unwrap(), p["r"].as_i64().unwrap());
        let needle = format!("data-q=\"{q}\" data-r=\"{r}\"");
        assert!(text.contains(&needle), "{needle} not in the SVG");
    }
    assert_eq!(text.matches("class=\"pin\"").count(), 3);
    let bytes = std::fs::read(&png).expect("the PNG was written");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn render_grasp_names_the_ids_the_part_has() {
    let part = tetrahedron();
    let out = pingrip(&[
        "render",
        "grasp",
        part.to_str().unwrap(),
        "--grasp",
        "99999999",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(
        err.contains("--grasp 99999999") && err.contains("ids 0.."),
        "{err}"
    );
}

/// `render plan` writes one SVG (and PNG) frame per step of the plan `plan` prints.
#[test]
fn render_plan_writes_one_frame_per_step() {
    let dir = temp_dir("render-plan");
    let part = tetrahedron();
    let p = part.to_str().unwrap();
    let nodes = ["--grid", "4", "--from", "30000", "--to", "34436"];
    let mut args = vec!["plan", p, "--json", "-"];
    args.extend_from_slice(&nodes);
    let doc = common::json_of(&args);
    let steps = doc["steps"].as_array().expect("steps").len();
    assert!(steps > 1, "{steps} steps");
    let frames = dir.join("frames");
    let mut args = vec![
        "render",
        "plan",
        p,
        "--out-dir",
        frames.to_str().unwrap(),
        "--png",
    ];
    args.extend_from_slice(&nodes);
    let out = pingrip(&args);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stdout(&out).contains(&format!("{steps} frames")),
        "{}",
        stdout(&out)
    );
    for i in 1..=steps {
        let svg = std::fs::read_to_string(frames.join(format!("step-{i}.svg"))).expect("frame");
        assert_eq!(svg.matches("class=\"pin\"").count(), 3, "step {i}");
        assert!(
            frames.join(format!("step-{i}.png")).is_file(),
            "step {i} png"
        );
    }
    assert!(!frames.join(format!("step-{}.svg", steps + 1)).exists());
}
