//! Shared helpers of the planner's integration tests: the bundled test parts.
#![allow(dead_code)] // each test binary uses a subset

use pingrip_geometry::Part;
use pingrip_geometry::mesh::{LoadOptions, load_part};
use pingrip_planner::{Gripper, PreparedPart};
use std::path::PathBuf;

/// The bundled parts small enough for brute force.
pub const SMALL_PARTS: [&str; 4] = [
    "tetrahedron.obj",
    "poly10.obj",
    "dented_octahedron.obj",
    "chamfered_block.obj",
];

/// Path of a bundled part.
pub fn part_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../deploy/parts")
        .join(name)
}

/// Loads a bundled part (mm).
pub fn load(name: &str) -> Part {
    load_part(&part_path(name), &LoadOptions::default())
        .unwrap_or_else(|e| panic!("bundled part {name} must load: {e}"))
}

/// A bundled part prepared for the default gripper on a `grid`×`grid` plate.
pub fn prepared(name: &str, grid: u32) -> (Gripper, PreparedPart) {
    let g = Gripper {
        grid,
        ..Gripper::default()
    };
    let prep = PreparedPart::new(&load(name), &g);
    (g, prep)
}
