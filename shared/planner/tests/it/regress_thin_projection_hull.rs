//! Regression: projection pruning lost grasps that shell pruning finds. On the filleted
//! block (OpenSCAD, float32 STL) at K = 4 the exact projection of the equilibrium
//! polytope cut 1 304 grasps of 151 quadruples away (17 568 against 18 872): on a thin
//! polytope W the computed 3-D hull kept a facet that some vertex sum lay outside of,
//! and clipping by it excluded valid contacts. Such a hull now falls back to the LP
//! projection.

use pingrip_test_fixtures as fixtures;

use pingrip_geometry::mesh::{LoadOptions, load_part};
use pingrip_planner::enumerate;
use pingrip_planner::{EnumerateOptions, PreparedPart, Pruning};

#[test]
fn projection_pruning_keeps_every_grasp_of_shell_pruning_on_a_cad_part() {
    let path = fixtures::cad_path("filleted_block.stl");
    let part = load_part(&path, &LoadOptions::default()).expect("the fixture loads");
    let g = fixtures::gripper(4);
    let prep = PreparedPart::new(&part, &g);
    let keys = |pruning| {
        let opts = EnumerateOptions {
            pruning,
            ..EnumerateOptions::default()
        };
        enumerate(
            &prep,
            &g,
            &EnumerateOptions {
                paper: true,
                ..opts
            },
        )
        .canonical_keys(&prep)
    };
    let shell = keys(Pruning::Shell);
    let projected = keys(Pruning::ProjectionShell);
    assert!(shell.len() > 10_000, "{} grasps", shell.len());
    assert_eq!(
        projected.len(),
        shell.len(),
        "grasps lost by projection pruning"
    );
    assert_eq!(projected, shell);
}
