//! The geometry crate's integration tests, one binary with a module per topic (as
//! iceoryx2's `tests/tests.rs`): one link instead of one per file. Shared helpers are in
//! [`common`], the parts in `pingrip_test_fixtures`, the malformed meshes in
//! `tests/data/`. proptest keeps its regressions in `tests/proptest-regressions/`
//! (its default next to a `main.rs`).

mod common;

mod bundled_parts;
mod formats_agree;
mod import_broken;
mod import_cad;
mod import_ply;
mod import_slivers;
mod import_touch;
mod import_weld;
mod inverted_mesh;
mod malformed_meshes;
mod nonconvex_face_split;
mod planar_face_shapes;
mod polygon_offset;
mod proptest_convex_polyhedra;
mod proptest_star_shaped;
mod regress_near_coplanar_hull;
mod support_kinds;
mod units_scale;
