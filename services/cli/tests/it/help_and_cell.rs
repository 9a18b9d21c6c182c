//! `--help` documents every flag and column; the cell is found by flag, environment or
//! the built-in copy, from any directory.

use crate::common::{pingrip, pingrip_env, stderr, stdout, temp_dir};
use pingrip_test_fixtures::{cell_toml, tetrahedron};

#[test]
fn top_level_help_lists_subcommands() {
    let out = pingrip(&["--help"]);
    assert!(out.status.success());
    let text = stdout(&out);
    for s in ["grasps", "graph", "plan", "cell", "Exit status"] {
        assert!(text.contains(s), "`{s}` in {text}");
    }
}

#[test]
fn grasps_help_mentions_every_flag_and_column() {
    let out = pingrip(&["grasps", "--help"]);
    assert!(out.status.success());
    let text = stdout(&out);
    for flag in [
        "<PART>",
        "--cell",
        "--grid",
        "--pitch",
        "--pin-radius",
        "--height-levels",
        "--height-step",
        "--unit",
        "--paper",
        "--json",
        "--verbose",
        "PINGRIP_CELL",
    ] {
        assert!(text.contains(flag), "`{flag}` in grasps --help");
    }
    for column in [
        "bottom", "kind", "grasps", "feasible", "G ", "N ", "S ", "P+S",
    ] {
        assert!(
            text.contains(&format!("\n  {column}")),
            "column `{column}` explained"
        );
    }
}

#[test]
fn built_in_cell_works_from_any_directory() {
    let dir = temp_dir("anywhere");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_pingrip"))
        .args(["cell"])
        .current_dir(&dir)
        .env_remove("PINGRIP_CELL")
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("built-in"), "{text}");
    assert!(text.contains("grid = 8"), "{text}");
}

#[test]
fn cell_flag_then_environment_then_built_in() {
    let dir = temp_dir("cell-order");
    let five = dir.join("five.toml");
    let six = dir.join("six.toml");
    let base = std::fs::read_to_string(cell_toml()).unwrap();
    std::fs::write(&five, base.replace("grid = 8", "grid = 5")).unwrap();
    std::fs::write(&six, base.replace("grid = 8", "grid = 6")).unwrap();
    let grid = |args: &[&str], env: Option<&std::path::Path>| {
        let out = pingrip_env(args, env);
        assert!(out.status.success(), "{}", stderr(&out));
        stdout(&out)
    };
    assert!(grid(&["cell"], None).contains("grid = 8"));
    assert!(grid(&["cell"], Some(&six)).contains("grid = 6"));
    let both = grid(&["cell", "--cell", five.to_str().unwrap()], Some(&six));
    assert!(both.contains("grid = 5"), "{both}");
    let flag = grid(
        &["cell", "--cell", five.to_str().unwrap(), "--grid", "3"],
        Some(&six),
    );
    assert!(flag.contains("grid = 3"), "{flag}");
}

#[test]
fn printed_cell_reads_back() {
    let dir = temp_dir("cell-roundtrip");
    let out = pingrip(&["cell", "--pitch", "12.5"]);
    assert!(out.status.success());
    let file = dir.join("printed.toml");
    std::fs::write(&file, &out.stdout).unwrap();
    let part = tetrahedron();
    let run = pingrip(&[
        "grasps",
        part.to_str().unwrap(),
        "--cell",
        file.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(stdout(&run).contains("pitch 12.5 mm"));
}

#[test]
fn no_grasp_says_why_per_bottom() {
    // A 30 mm pitch under a part of about 22 mm: no pin-position triple reaches three
    // faces; every bottom must say so, with counts, and the totals are still printed.
    let part = tetrahedron();
    let out = pingrip(&["grasps", part.to_str().unwrap(), "--pitch", "30"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("total"), "{text}");
    assert!(text.contains("no grasp on any bottom support"), "{text}");
    let why: Vec<&str> = text
        .lines()
        .filter(|l| l.contains(": no grasp: "))
        .collect();
    assert_eq!(why.len(), 4, "one line per bottom: {text}");
    for line in why {
        assert!(line.contains("grid too small"), "the reason: {line}");
        assert!(line.contains("1 face triple"), "with counts: {line}");
    }
}

#[test]
fn graph_and_plan_help_mention_their_flags_and_node_syntax() {
    for (cmd, flags) in [
        (
            "graph",
            &[
                "<PART>",
                "--grid",
                "--paper",
                "--artifact",
                "--json",
                "pingrip/graph@1",
            ][..],
        ),
        (
            "plan",
            &[
                "--from",
                "--to",
                "--fastest",
                "--reach",
                "--artifact",
                "--paper",
                "pingrip/plan@1",
            ][..],
        ),
    ] {
        let out = pingrip(&[cmd, "--help"]);
        assert!(out.status.success());
        let text = stdout(&out);
        for f in flags.iter().chain(&["gGRASP@SQ,SR", "GRASP:SQ,SR"]) {
            assert!(text.contains(f), "`{f}` in {cmd} --help");
        }
    }
}
