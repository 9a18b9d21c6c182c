//! Every bad input gives one clear message naming the problem and exit status 1, never a
//! panic; a usage error exits 2.

use crate::common::{pingrip, pingrip_env, stderr, stdout, temp_dir};
use pingrip_test_fixtures::{cell_toml, tetrahedron};

/// Runs `args`, expects exit status 1 and a message containing every one of `needles`.
fn fails_with(args: &[&str], needles: &[&str]) -> String {
    let out = pingrip(args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "exit status of {args:?}: {err}");
    assert!(out.stdout.is_empty(), "nothing on stdout: {args:?}");
    assert!(!err.contains("panicked"), "no panic: {err}");
    assert!(err.starts_with("pingrip: "), "{err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in {err}");
    }
    err
}

#[test]
fn missing_part_file() {
    fails_with(
        &["grasps", "/nonexistent/missing_part.obj"],
        &["missing_part.obj", "cannot read"],
    );
}

#[test]
fn unsupported_extension() {
    fails_with(&["grasps", "part.txt"], &["part.txt", ".obj"]);
}

#[test]
fn bad_unit() {
    let part = tetrahedron();
    fails_with(
        &["grasps", part.to_str().unwrap(), "--unit", "furlong"],
        &["--unit", "furlong"],
    );
}

#[test]
fn grid_zero() {
    let part = tetrahedron();
    fails_with(
        &["grasps", part.to_str().unwrap(), "--grid", "0"],
        &["--grid 0"],
    );
}

#[test]
fn negative_pitch() {
    let part = tetrahedron();
    fails_with(
        &["grasps", part.to_str().unwrap(), "--pitch", "-1"],
        &["--pitch -1", "positive"],
    );
}

#[test]
fn malformed_mesh_names_file_and_line() {
    let dir = temp_dir("malformed");
    let bad = dir.join("broken.obj");
    std::fs::write(&bad, "v 0 0 0\nv 1 0 0\nv 0 1 zero\nf 1 2 3\n").unwrap();
    fails_with(&["grasps", bad.to_str().unwrap()], &["broken.obj:3"]);
}

#[test]
fn open_mesh_is_rejected() {
    let dir = temp_dir("open");
    let open = dir.join("open.obj");
    std::fs::write(
        &open,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\n",
    )
    .unwrap();
    fails_with(
        &["grasps", open.to_str().unwrap()],
        &["open.obj", "not closed"],
    );
}

#[test]
fn missing_cell_file() {
    let part = tetrahedron();
    fails_with(
        &[
            "grasps",
            part.to_str().unwrap(),
            "--cell",
            "/nonexistent/no_cell.toml",
        ],
        &["no_cell.toml", "cannot read"],
    );
}

#[test]
fn unknown_cell_key_names_file_line_and_key() {
    let dir = temp_dir("cell-key");
    let cell = dir.join("cell.toml");
    let text = std::fs::read_to_string(cell_toml())
        .unwrap()
        .replace("pin-radius = 1.0", "pin-radius = 1.0\npin-radiuss = 2.0");
    std::fs::write(&cell, &text).unwrap();
    let line = text
        .lines()
        .position(|l| l.starts_with("pin-radiuss"))
        .unwrap()
        + 1;
    let part = tetrahedron();
    fails_with(
        &[
            "grasps",
            part.to_str().unwrap(),
            "--cell",
            cell.to_str().unwrap(),
        ],
        &[
            &format!("cell.toml:{line}"),
            "gripper.pin-radiuss",
            "unknown field",
        ],
    );
}

#[test]
fn invalid_cell_value_from_the_environment() {
    let dir = temp_dir("cell-env");
    let cell = dir.join("env_cell.toml");
    let text = std::fs::read_to_string(cell_toml())
        .unwrap()
        .replace("height-step = 2.5", "height-step = 0.0");
    std::fs::write(&cell, text).unwrap();
    let part = tetrahedron();
    let out = pingrip_env(&["grasps", part.to_str().unwrap()], Some(&cell));
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("env_cell.toml"), "{err}");
    assert!(err.contains("PINGRIP_CELL"), "{err}");
    assert!(err.contains("gripper.height-step = 0"), "{err}");
}

#[test]
fn unwritable_json_path() {
    let part = tetrahedron();
    fails_with(
        &[
            "grasps",
            part.to_str().unwrap(),
            "--json",
            "/nonexistent/dir/out.json",
        ],
        &["--json /nonexistent/dir/out.json"],
    );
}

#[test]
fn usage_errors_exit_2() {
    let part = tetrahedron();
    for args in [
        vec!["grasps"],
        vec!["grasps", part.to_str().unwrap(), "--grid", "four"],
        vec!["grasps", part.to_str().unwrap(), "--no-such-flag"],
        vec!["grasps", part.to_str().unwrap(), "--weld-mm=-1"],
        vec!["grasps", part.to_str().unwrap(), "--weld-tolerance", "NaN"],
        vec![
            "grasps",
            part.to_str().unwrap(),
            "--strict",
            "--weld-mm",
            "0.01",
        ],
        vec!["no-such-command"],
    ] {
        let out = pingrip(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
    }
}

#[test]
fn strict_refuses_what_the_default_accepts_and_reports() {
    // Two tetrahedra, the corner of one resting on a face of the other: a contact by
    // default (loaded, two shells noted), a self-touching mesh under --strict.
    let dir = temp_dir("strict");
    let touching = dir.join("touching.obj");
    std::fs::write(
        &touching,
        "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\nv 3 3 4\nv 13 3 4\nv 3 13 4\nv 3 3 14\n\
         f 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\nf 5 7 6\nf 5 6 8\nf 6 7 8\nf 5 8 7\n",
    )
    .unwrap();
    let path = touching.to_str().unwrap();
    let out = pingrip(&["grasps", path]);
    let text = stdout(&out);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(text.contains("repairs: none"), "{text}");
    assert!(
        text.contains("note:    touching.obj: the mesh has 2 separate shells"),
        "{text}"
    );
    fails_with(
        &["grasps", path, "--strict"],
        &[
            "touching.obj:11",
            "face 3 and face 5 (line 13) intersect or touch",
        ],
    );
}

/// A graph over a partial enumeration is refused, with the limit that ended it.
#[test]
fn graph_refuses_a_partial_enumeration() {
    let part = tetrahedron();
    let out = pingrip(&[
        "graph",
        part.to_str().unwrap(),
        "--grid",
        "4",
        "--max-grasps",
        "1",
    ]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in [
        "stopped early",
        "grasp limit (--max-grasps)",
        "would miss edges",
    ] {
        assert!(err.contains(n), "`{n}` not in {err}");
    }
}
