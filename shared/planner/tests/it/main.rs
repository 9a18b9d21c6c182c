//! The planner's integration tests, one binary with a module per topic (as iceoryx2's
//! `tests/tests.rs`): one link instead of one per file. [`ics_twin`] (the numeric twin of
//! δ*) and [`verify`] (the independent grasp verifier) are used by several modules; the
//! parts and grippers come from `pingrip_test_fixtures`.

mod ics_twin;
mod verify;

mod cad_parts;
mod enumerate_steps;
mod equilibrium_bound_twin;
mod graph_edges;
mod graph_persist_and_plan;
mod grasp_lossless;
mod ics_bisection;
mod ics_escape;
mod ics_parts;
mod ics_pieces;
mod projection_twin;
mod regress_thin_projection_hull;
mod verify_grasps;
mod verify_random_polyhedra;
