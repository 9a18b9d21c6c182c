//! `pingrip render grasp`: the SVG and PNG files of a grasp, its pins where
//! `grasps --json` puts them, and a clear error for an id the part does not have.

use crate::common::{grasps_json, pingrip, stderr, stdout, temp_dir};
use pingrip_test_fixtures::tetrahedron;
use std::collections::HashMap;
use svg::node::element::tag::Type;
use svg::parser::Event;

/// The attributes of every element of class `class` in `svg` (attribute order in the
/// file is not fixed).
fn of_class(svg: &str, class: &str) -> Vec<HashMap<String, String>> {
    svg::read(svg)
        .expect("the SVG parses")
        .filter_map(|e| match e {
            Event::Tag(_, Type::Start | Type::Empty, a) => Some(
                a.iter()
                    .map(|(k, v)| (k.clone(), v.to_string()))
                    .collect::<HashMap<_, _>>(),
            ),
            _ => None,
        })
        .filter(|a| a.get("class").is_some_and(|c| c == class))
        .collect()
}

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
    let mut want: Vec<(String, String)> = grasp["pins"]
        .as_array()
        .expect("pins")
        .iter()
        .map(|p| (p["q"].to_string(), p["r"].to_string()))
        .collect();
    let mut drawn: Vec<(String, String)> = of_class(&text, "pin")
        .into_iter()
        .map(|a| (a["data-q"].clone(), a["data-r"].clone()))
        .collect();
    want.sort();
    drawn.sort();
    assert_eq!(drawn, want);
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
    let doc = crate::common::json_of(&args);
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
        assert_eq!(of_class(&svg, "pin").len(), 3, "step {i}");
        assert!(
            frames.join(format!("step-{i}.png")).is_file(),
            "step {i} png"
        );
    }
    assert!(!frames.join(format!("step-{}.svg", steps + 1)).exists());
    let animation = std::fs::read_to_string(frames.join("plan.svg")).expect("the animation");
    assert_eq!(of_class(&animation, "frame").len(), steps);
    let scene = std::fs::read(frames.join("plan.glb")).expect("the 3-D scene");
    assert_eq!(&scene[..4], b"glTF");
}

/// `render ics` writes the region's picture with δ* marked at the value it prints.
#[test]
fn render_ics_marks_delta_star() {
    let dir = temp_dir("render-ics");
    let (svg, glb) = (dir.join("ics.svg"), dir.join("ics.glb"));
    let part = tetrahedron();
    let out = pingrip(&[
        "render",
        "ics",
        part.to_str().unwrap(),
        "--grasp",
        "19",
        "--out",
        svg.to_str().unwrap(),
        "--glb",
        glb.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let bytes = std::fs::read(&glb).expect("the glTF was written");
    assert_eq!(&bytes[..4], b"glTF", "binary glTF");
    let text = stdout(&out);
    let star: f64 = text
        .split("δ* ")
        .nth(1)
        .and_then(|s| s.split(" mm").next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no δ* in {text}"));
    let drawn = std::fs::read_to_string(&svg).expect("the SVG was written");
    let line = of_class(&drawn, "delta-star");
    let value: f64 = line[0]["data-delta"].parse().expect("data-delta");
    assert!((value - star).abs() < 1e-3, "{value} against {star}");
    assert_eq!(of_class(&drawn, "slice").len(), 9);
}

/// The headless browser, if one is installed (`.ci/run` installs Debian's chromium).
fn chromium() -> Option<&'static str> {
    ["chromium", "chromium-browser", "google-chrome"]
        .into_iter()
        .find(|b| {
            std::process::Command::new(b)
                .arg("--version")
                .output()
                .is_ok_and(|o| o.status.success())
        })
}

/// `report` writes one page with the part's counts, six grasps, a region and a plan's
/// frames, all inline; headless Chromium renders it (a screenshot that is not blank, and
/// a DOM with the title and every picture).
#[test]
fn report_page_renders_in_a_browser() {
    let dir = temp_dir("report");
    let page = dir.join("tetrahedron.html");
    let part = tetrahedron();
    let out = pingrip(&[
        "report",
        part.to_str().unwrap(),
        "--grid",
        "4",
        "--out",
        page.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let html = std::fs::read_to_string(&page).expect("the page was written");
    assert!(html.contains("<title>pingrip report: tetrahedron.obj</title>"));
    let figures = |class: &str| html.matches(&format!("<figure class=\"{class}\">")).count();
    assert_eq!(figures("grasp"), 6);
    assert_eq!(figures("ics"), 1);
    let steps = figures("step");
    assert!(steps >= 2, "{steps} plan frames");
    let svgs = html.matches("<svg").count();
    assert_eq!(svgs, 6 + 1 + steps);
    assert!(
        !html.contains("http://") || html.matches("http://").count() == svgs,
        "no link but the SVG namespace"
    );

    let Some(browser) = chromium() else {
        assert!(
            std::env::var_os("PINGRIP_REQUIRE_CHROMIUM").is_none(),
            "PINGRIP_REQUIRE_CHROMIUM is set and no chromium is installed"
        );
        eprintln!("no chromium installed: the browser half of this test is skipped");
        return;
    };
    let url = format!("file://{}", page.display());
    let shot = dir.join("shot.png");
    let common = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--hide-scrollbars",
    ];
    let run = |extra: &[&str]| {
        std::process::Command::new("timeout")
            .arg("120")
            .arg(browser)
            .args(common)
            .args(extra)
            .arg(&url)
            .output()
            .expect("chromium runs")
    };
    let o = run(&[
        "--window-size=1280,2400",
        &format!("--screenshot={}", shot.display()),
    ]);
    assert!(
        o.status.success(),
        "chromium: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let png = std::fs::read(&shot).expect("a screenshot");
    let colours = pingrip_render::png_colours(&png, 64).expect("a PNG");
    assert!(colours > 8, "the screenshot has {colours} colours: blank");
    let o = run(&["--dump-dom"]);
    assert!(
        o.status.success(),
        "chromium: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let dom = String::from_utf8_lossy(&o.stdout);
    assert!(
        dom.contains("<title>pingrip report: tetrahedron.obj</title>"),
        "title"
    );
    assert_eq!(
        dom.matches("<svg").count(),
        svgs,
        "every picture is in the rendered page"
    );
}
