//! `pingrip plan`: plans between nodes of one component chain their steps and respect
//! the cell; `--fastest` is never slower than the fewest-regrasps plan; nodes can be
//! named by index or grasp@shift; unknown nodes and unreachable goals are clear errors.

use std::path::PathBuf;
use std::sync::OnceLock;

use crate::common::{fails, json_of, pingrip, small, small_args, stderr, stdout, temp_dir};
use serde_json::Value;

/// One artifact shared by the tests of this file (built once, then loaded).
fn artifact() -> &'static str {
    static ART: OnceLock<PathBuf> = OnceLock::new();
    ART.get_or_init(|| {
        let art = temp_dir("plan").join("tetra.graph");
        let base = small();
        let out = pingrip(&small_args(
            "graph",
            &base,
            &["--artifact", art.to_str().unwrap()],
        ));
        assert!(out.status.success(), "{}", stderr(&out));
        art
    })
    .to_str()
    .unwrap()
}

/// `plan` on the small tetrahedron with the shared artifact and `extra`.
fn plan_args<'a>(base: &'a [String], extra: &[&'a str]) -> Vec<&'a str> {
    let mut e = vec!["--artifact", artifact()];
    e.extend_from_slice(extra);
    small_args("plan", base, &e)
}

fn u(v: &Value) -> u64 {
    v.as_u64().unwrap_or_else(|| panic!("not a count: {v}"))
}

/// The graph's JSON.
fn graph() -> &'static Value {
    static DOC: OnceLock<Value> = OnceLock::new();
    DOC.get_or_init(|| {
        let base = small();
        json_of(&small_args(
            "graph",
            &base,
            &["--artifact", artifact(), "--json", "-"],
        ))
    })
}

fn reach(node: &str) -> Value {
    let base = small();
    json_of(&plan_args(&base, &["--reach", node, "--json", "-"]))
}

/// A node that reaches at least 4 nodes, and the reachable node with the largest index.
fn connected_pair() -> (u64, u64) {
    let n = u(&graph()["nodes"]);
    (0..n)
        .step_by(((n / 40).max(1)) as usize)
        .find_map(|s| {
            let r = reach(&s.to_string());
            let nodes = r["nodes"].as_array().unwrap();
            (nodes.len() >= 4).then(|| (s, u(nodes.iter().rev().find(|&x| u(x) != s).unwrap())))
        })
        .expect("some node of the 4×4 tetrahedron graph reaches 3 others")
}

fn plan_json(from: &str, to: &str, extra: &[&str]) -> Value {
    let base = small();
    let mut e = vec!["--from", from, "--to", to, "--json", "-"];
    e.extend_from_slice(extra);
    json_of(&plan_args(&base, &e))
}

fn check_chain(p: &Value, from: u64, to: u64) {
    assert_eq!(p["schema"], "pingrip/plan@1");
    assert_eq!(u(&p["from"]), from);
    assert_eq!(u(&p["to"]), to);
    assert!(p["violation"].is_null(), "{p}");
    let steps = p["steps"].as_array().unwrap();
    assert!(!steps.is_empty());
    assert_eq!(u(&steps[0]["from"]), from);
    assert_eq!(u(&steps[steps.len() - 1]["to"]), to);
    for w in steps.windows(2) {
        assert_eq!(w[0]["to"], w[1]["from"], "steps chain");
    }
    let nodes: Vec<u64> = p["nodes"].as_array().unwrap().iter().map(u).collect();
    assert_eq!(nodes.len(), steps.len() + 1);
    let mut total = 0.0;
    for (i, s) in steps.iter().enumerate() {
        assert_eq!(u(&s["from"]), nodes[i]);
        for k in [
            "retract",
            "set",
            "open_to",
            "close_to",
            "pose_after",
            "seconds",
        ] {
            assert!(s.get(k).is_some(), "`{k}` in {s}");
        }
        assert_eq!(s["set"].as_array().unwrap().len(), 3);
        for c in s["set"].as_array().unwrap() {
            let (q, r, h) = (u(&c["q"]), u(&c["r"]), u(&c["h"]));
            assert!(q < 4 && r < 4 && h < 10, "on the plate: {c}");
        }
        let (open, close) = (
            s["open_to"].as_f64().unwrap(),
            s["close_to"].as_f64().unwrap(),
        );
        assert!(open >= close - 1e-9, "open to δ*′ ≥ close to δ′0: {s}");
        total += s["seconds"].as_f64().unwrap();
    }
    assert!((total - p["seconds"].as_f64().unwrap()).abs() < 1e-9);
}

#[test]
fn plan_within_a_component_chains_its_steps() {
    let (a, b) = connected_pair();
    let p = plan_json(&a.to_string(), &b.to_string(), &[]);
    assert_eq!(p["fastest"], false);
    check_chain(&p, a, b);

    // The text: one block per step, the totals, the limit check.
    let base = small();
    let (sa, sb) = (a.to_string(), b.to_string());
    let out = pingrip(&plan_args(&base, &["--from", &sa, "--to", &sb]));
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    let steps = p["steps"].as_array().unwrap().len();
    for i in 1..=steps {
        assert!(text.contains(&format!("step {i}:")), "{text}");
    }
    for s in [
        "retract",
        "set",
        "open to",
        "close to",
        "pose",
        "total:",
        "within the cell",
    ] {
        assert!(text.contains(s), "`{s}` in {text}");
    }
}

#[test]
fn fastest_is_never_slower() {
    let (a, b) = connected_pair();
    let (sa, sb) = (a.to_string(), b.to_string());
    let bfs = plan_json(&sa, &sb, &[]);
    let fast = plan_json(&sa, &sb, &["--fastest"]);
    assert_eq!(fast["fastest"], true);
    check_chain(&fast, a, b);
    let (tb, tf) = (
        bfs["seconds"].as_f64().unwrap(),
        fast["seconds"].as_f64().unwrap(),
    );
    assert!(tf <= tb + 1e-9, "fastest {tf} s > BFS {tb} s");
    let steps = |p: &Value| p["steps"].as_array().unwrap().len();
    assert!(steps(&fast) >= steps(&bfs), "BFS has the fewest regrasps");
}

#[test]
fn grasp_at_shift_names_the_node_of_the_layout() {
    // Nodes are laid out grasp by grasp, for one grasp sr major then sq.
    let g = graph();
    let grasps = g["grasps"].as_array().unwrap();
    let extent = |x: &Value, k: &str| {
        x["pins"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| u(&p[k]))
            .max()
            .unwrap()
    };
    let gi = grasps
        .iter()
        .position(|x| extent(x, "q") <= 2 && extent(x, "r") <= 2)
        .expect("a grasp with two shifts each way");
    let first: u64 = grasps[..gi]
        .iter()
        .map(|x| (4 - extent(x, "q")) * (4 - extent(x, "r")))
        .sum();
    let width = 4 - extent(&grasps[gi], "q");
    let want = first + width + 1; // sq = 1, sr = 1
    for spec in [format!("g{gi}@1,1"), format!("{gi}:1,1"), want.to_string()] {
        assert_eq!(u(&reach(&spec)["node"]), want, "{spec}");
    }
    // And in a plan.
    let p = plan_json(&format!("g{gi}@1,1"), &want.to_string(), &[]);
    assert_eq!(u(&p["from"]), want);
    assert!(p["steps"].as_array().unwrap().is_empty(), "already there");
}

#[test]
fn unknown_nodes_exit_1() {
    let base = small();
    let n = u(&graph()["nodes"]);
    let too_big = n.to_string();
    let err = fails(&plan_args(&base, &["--from", "0", "--to", &too_big]));
    assert!(err.contains(&format!("--to node {n}")), "{err}");
    assert!(err.contains(&format!("the graph has {n} nodes")), "{err}");

    let err = fails(&plan_args(&base, &["--from", "g0@7,7", "--to", "0"]));
    assert!(err.contains("--from g0@7,7"), "{err}");
    assert!(err.contains("does not fit the 4×4 plate"), "{err}");

    let grasps = graph()["grasps"].as_array().unwrap().len();
    let spec = format!("g{grasps}@0,0");
    let err = fails(&plan_args(&base, &["--reach", &spec]));
    assert!(err.contains("no such grasp"), "{err}");

    // A malformed node is a usage error.
    let out = pingrip(&plan_args(&base, &["--from", "g1", "--to", "0"]));
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("is not a node"));
}

#[test]
fn unreachable_goal_exits_1_with_component_sizes() {
    // Regrasps keep the bottom support: two nodes on different bottoms.
    let grasps = graph()["grasps"].as_array().unwrap();
    let a = 0;
    let b = grasps
        .iter()
        .position(|g| g["bottom"] != grasps[a]["bottom"])
        .expect("grasps on two bottoms");
    let base = small();
    let (fa, fb) = (format!("g{a}@0,0"), format!("g{b}@0,0"));
    for extra in [&[][..], &["--fastest"][..]] {
        let mut e = vec!["--from", fa.as_str(), "--to", fb.as_str()];
        e.extend_from_slice(extra);
        let err = fails(&plan_args(&base, &e));
        assert!(err.contains("no plan from node"), "{err}");
        assert!(err.contains("unreachable"), "{err}");
        assert!(err.contains("start's component:"), "{err}");
        assert!(err.contains("goal's component:"), "{err}");
    }
}

#[test]
fn reach_report_counts() {
    let (a, _) = connected_pair();
    let r = reach(&a.to_string());
    assert_eq!(r["schema"], "pingrip/reach@1");
    let nodes = r["nodes"].as_array().unwrap();
    assert_eq!(u(&r["reachable"]), nodes.len() as u64);
    assert!(nodes.iter().any(|n| u(n) == a), "itself included");
    assert!(u(&r["poses"]) <= u(&r["reachable"]) && u(&r["poses"]) >= 1);
    assert!(u(&r["component"]) >= u(&r["reachable"]));
    let per = r["per_bottom"].as_array().unwrap();
    let g = graph();
    let sum = |k: &str| per.iter().map(|b| u(&b[k])).sum::<u64>();
    assert_eq!(sum("nodes"), u(&g["nodes"]));
    assert_eq!(sum("components"), u(&g["components"]));
    assert_eq!(sum("reachable"), u(&r["reachable"]));

    let base = small();
    let sa = a.to_string();
    let out = pingrip(&plan_args(&base, &["--reach", &sa]));
    assert!(out.status.success());
    let text = stdout(&out);
    assert!(text.contains("distinct poses"), "{text}");
    assert!(text.contains("components per bottom"), "{text}");
}

#[test]
fn plan_beyond_the_jaw_range_is_reported() {
    // --paper skips the physical checks, so the graph keeps grasps whose jaw separations
    // this cell (jaw at most 20 mm) cannot reach: the plan is printed, the violation
    // named, and the exit status is 1.
    let dir = temp_dir("plan-limits");
    let cell = dir.join("small_jaw.toml");
    let text = std::fs::read_to_string(pingrip_test_fixtures::cell_toml())
        .unwrap()
        .replace("jaw-max = 120.0", "jaw-max = 20.0");
    assert!(text.contains("jaw-max = 20.0"));
    std::fs::write(&cell, text).unwrap();
    let art = dir.join("tetra.graph");
    let mut base = small();
    base.extend(
        [
            "--paper",
            "--cell",
            cell.to_str().unwrap(),
            "--artifact",
            art.to_str().unwrap(),
            "--json",
            "-",
        ]
        .map(str::to_owned),
    );
    let n = u(&json_of(&small_args("graph", &base, &[]))["nodes"]);
    let (a, b) = (0..n)
        .step_by((n / 40).max(1) as usize)
        .find_map(|s| {
            let s_arg = s.to_string();
            let r = json_of(&small_args("plan", &base, &["--reach", &s_arg]));
            let reached = r["nodes"].as_array().unwrap().iter().map(u);
            reached.clone().find(|&t| t != s).map(|t| (s, t))
        })
        .expect("a node that reaches another");
    let (sa, sb) = (a.to_string(), b.to_string());
    let out = pingrip(&small_args("plan", &base, &["--from", &sa, "--to", &sb]));
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("the plan exceeds the cell's limits"), "{err}");
    assert!(err.contains("jaw separation"), "{err}");
    assert!(
        err.contains("limits:  VIOLATED"),
        "the text says so too: {err}"
    );
    let p: Value = serde_json::from_slice(&out.stdout).expect("the plan is still written");
    assert!(
        p["violation"]
            .as_str()
            .is_some_and(|s| s.contains("[0, 20] mm")),
        "{p}"
    );
}
