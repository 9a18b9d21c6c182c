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
    let out = pingrip(&["render", "grasp", part.to_str().unwrap(), "--grasp", "99999999"]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(err.contains("--grasp 99999999") && err.contains("ids 0.."), "{err}");
}
