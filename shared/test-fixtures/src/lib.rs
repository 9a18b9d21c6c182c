//! Fixtures for the workspace's tests, as `geo-test-fixtures` is for geo: the parts
//! bundled in `deploy/parts` (names, paths, bytes, loaded), the CAD exports in
//! `deploy/parts/cad`, the cell file `deploy/cell.toml`, and the grippers the tests
//! plan with. A dev-dependency only; it depends on shared/ crates alone.
//!
//! ```
//! let part = pingrip_test_fixtures::bundled("tetrahedron.obj");
//! assert_eq!(part.faces.len(), 4);
//! let (g, _prep) = pingrip_test_fixtures::prepared("poly10.obj", 4);
//! assert_eq!(g.grid, 4);
//! ```
#![warn(missing_docs)]

use std::path::{Path, PathBuf};

use pingrip_geometry::Part;
use pingrip_geometry::mesh::{LoadOptions, load_part};
use pingrip_planner::{Gripper, PreparedPart};

/// The bundled OBJ parts.
pub const BUNDLED: [&str; 5] = [
    "tetrahedron.obj",
    "poly10.obj",
    "chamfered_block.obj",
    "dented_octahedron.obj",
    "ellipsoid136.obj",
];

/// The bundled parts small enough for the planner's brute-force twins.
pub const SMALL_PARTS: [&str; 4] = [
    "tetrahedron.obj",
    "poly10.obj",
    "dented_octahedron.obj",
    "chamfered_block.obj",
];

/// The workspace root (the directory of the top-level `Cargo.toml`).
pub fn workspace_root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// The folder of the bundled parts, `deploy/parts`.
pub fn parts_dir() -> PathBuf {
    workspace_root().join("deploy/parts")
}

/// Path of the bundled part `name` (`tetrahedron.obj`).
pub fn part_path(name: &str) -> PathBuf {
    parts_dir().join(name)
}

/// The bytes of the bundled part `name`.
pub fn part_bytes(name: &str) -> Vec<u8> {
    let path = part_path(name);
    std::fs::read(&path).unwrap_or_else(|e| panic!("read {}: {e}", path.display()))
}

/// The bundled part `name` loaded with default options (mm).
pub fn bundled(name: &str) -> Part {
    load_part(&part_path(name), &LoadOptions::default())
        .unwrap_or_else(|e| panic!("bundled part {name} must load: {e}"))
}

/// The tetrahedron shipped in `deploy/parts`.
pub fn tetrahedron() -> PathBuf {
    part_path("tetrahedron.obj")
}

/// The folder of the CAD-exported parts (binary STL from OpenSCAD), `deploy/parts/cad`.
pub fn cad_dir() -> PathBuf {
    parts_dir().join("cad")
}

/// Path of the CAD part `name` (`bracket.stl`).
pub fn cad_path(name: &str) -> PathBuf {
    cad_dir().join(name)
}

/// The default cell file, `deploy/cell.toml`.
pub fn cell_toml() -> PathBuf {
    workspace_root().join("deploy/cell.toml")
}

/// Load options with `strict` set (no repairs).
pub fn strict() -> LoadOptions {
    LoadOptions {
        strict: true,
        ..LoadOptions::default()
    }
}

/// The default gripper on a `grid`×`grid` plate.
pub fn gripper(grid: u32) -> Gripper {
    Gripper {
        grid,
        ..Gripper::default()
    }
}

/// The bundled part `name` prepared for [`gripper`]`(grid)`.
pub fn prepared(name: &str, grid: u32) -> (Gripper, PreparedPart) {
    let g = gripper(grid);
    let prep = PreparedPart::new(&bundled(name), &g);
    (g, prep)
}
