//! Not part of the API: the internals that the brute-force twins in the tests and the
//! benches compare against their references, gathered behind one door so that the API
//! at the crate root stays small. Nothing outside the tests and benches uses them.
pub use crate::dominance::{dominance_pairs, dominance_pairs_brute};
pub use crate::equilibrium::{
    EquilibriumLp, EquilibriumMap, LP_COUNT, PROJECTION_SLACK, positive_mu,
};
pub use crate::equilibrium_bound::may_balance;
pub use crate::graph::build::{build_edges, build_edges_brute};
pub use crate::graph::concat::EdgeRows;
pub use crate::graph::nodes::regions;
pub use crate::graph::rows::RowBlock;
pub use crate::grasp::brute::{enumerate_brute, enumerate_every_triple};
pub use crate::grasp::units::all_quadruples;
pub use crate::projection::exact_projection;
