//! Section 2: every immobilizing grasp of a part (Lemma 1), with the paper's pruning.
//!
//! - [`shell`]: scan-line enumeration of integer points in circular shells.
//! - [`lemma1`]: the exact test of one pin-position and height combination.
//! - [`quadruple`]: steps (1)–(4) of the algorithm for one bottom and face triple.
//! - [`enumerate`]: every quadruple of a part, in parallel, deterministic.
//! - [`brute`]: the brute-force reference (every position and height, Lemma 1 directly).
//! - [`feasibility`]: what the paper ignores and a cell cannot (plate, shafts, limits).

pub mod brute;
pub mod budget;
pub mod enumerate;
pub mod estimate;
pub mod feasibility;
pub mod lemma1;
pub mod quadruple;
pub mod reach;
pub mod shell;
pub mod triples;
pub mod units;

use serde::{Deserialize, Serialize};

/// Which pruning the enumeration uses (the paper's Table 1 columns N, S, P+S).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Pruning {
    /// Every pin-position triple in the window.
    None,
    /// Circular-shell pruning with the grown faces.
    Shell,
    /// Shells of the faces shrunk to the projection of the equilibrium polytope.
    #[default]
    ProjectionShell,
}

/// Options of one enumeration.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EnumerateOptions {
    /// The pruning used for the candidates actually examined.
    pub pruning: Pruning,
    /// The paper's model: skip the physical checks (plate, shafts, jaw range), so every
    /// grasp is feasible.
    pub paper: bool,
    /// Only shard `index` of `count` (one grasp-enum instance of a job): the work units
    /// shared out by their estimated cost ([`units::WorkPlan::shard`]).
    pub shard: Option<(u32, u32)>,
    /// Limits of the run; past one the result is partial ([`GraspSet::partial`]).
    pub budget: budget::Budget,
}

impl EnumerateOptions {
    /// The defaults in the paper's model ([`EnumerateOptions::paper`] set).
    pub fn paper() -> Self {
        EnumerateOptions {
            paper: true,
            ..EnumerateOptions::default()
        }
    }
}

pub use pingrip_types::{CanonicalKey, Grasp, Pin};

/// Candidate counts (pin-position triples examined), as the paper's Table 1.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Candidates {
    /// No pruning (N).
    pub none: u64,
    /// Shell pruning (S).
    pub shell: u64,
    /// Projection + shell pruning (P+S).
    pub projection_shell: u64,
}

/// Why quadruples or candidates gave no grasp, counted (for "no grasp" diagnostics).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Rejections {
    /// Face triples examined.
    pub triples: u64,
    /// Triples whose normals do not positively span R³ with the bottom's (μ test).
    pub not_spanning: u64,
    /// Triples with no equilibrium at all (the LP is infeasible).
    pub no_equilibrium: u64,
    /// Triples with equilibrium whose candidates all fall outside the K×K window.
    pub grid_too_small: u64,
    /// Candidates with A = 0 or a singular height system.
    pub degenerate: u64,
    /// Height combinations failing the strict in-face test.
    pub face_test: u64,
    /// Height combinations failing the centre-of-pressure test.
    pub cop_test: u64,
    /// Candidates whose height combinations all exceed H levels.
    pub heights_out_of_range: u64,
}

impl Rejections {
    /// Adds another tally.
    pub fn add(&mut self, o: &Rejections) {
        self.triples += o.triples;
        self.not_spanning += o.not_spanning;
        self.no_equilibrium += o.no_equilibrium;
        self.grid_too_small += o.grid_too_small;
        self.degenerate += o.degenerate;
        self.face_test += o.face_test;
        self.cop_test += o.cop_test;
        self.heights_out_of_range += o.heights_out_of_range;
    }
}

impl Candidates {
    /// Adds another tally.
    pub fn add(&mut self, o: &Candidates) {
        self.none += o.none;
        self.shell += o.shell;
        self.projection_shell += o.projection_shell;
    }
}

/// Counts for one bottom support.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BottomSummary {
    /// Bottom (hull facet) index.
    pub bottom: u32,
    /// Its kind.
    pub kind: pingrip_geometry::SupportKind,
    /// Outward normal, mesh frame.
    pub normal: [f64; 3],
    /// Grasps on this bottom (Lemma 1).
    pub grasps: u64,
    /// Physically feasible grasps on this bottom.
    pub feasible_grasps: u64,
    /// Distinct prototypes with a grasp (column G).
    pub prototypes: u64,
    /// Candidates examined per pruning.
    pub candidates: Candidates,
    /// Why candidates failed.
    pub rejections: Rejections,
}

impl BottomSummary {
    /// One summary per bottom of `prep`, every count 0.
    pub(crate) fn blank(prep: &crate::PreparedPart) -> Vec<BottomSummary> {
        prep.bottoms
            .iter()
            .enumerate()
            .map(|(i, b)| BottomSummary {
                bottom: i as u32,
                kind: b.kind,
                normal: [b.normal.x, b.normal.y, b.normal.z],
                grasps: 0,
                feasible_grasps: 0,
                prototypes: 0,
                candidates: Default::default(),
                rejections: Default::default(),
            })
            .collect()
    }

    /// Sets each summary's `prototypes` to the distinct prototypes of its bottom.
    pub(crate) fn count_prototypes(per_bottom: &mut [BottomSummary], grasps: &[Grasp]) {
        let mut protos: Vec<_> = grasps.iter().map(|g| (g.bottom, g.prototype())).collect();
        protos.sort_unstable();
        protos.dedup();
        for (b, _) in protos {
            per_bottom[b as usize].prototypes += 1;
        }
    }
}

/// Every grasp of a part on a gripper, with per-bottom counts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraspSet {
    /// All grasps, in quadruple order then candidate order (deterministic).
    pub grasps: Vec<Grasp>,
    /// Counts per bottom, in bottom order.
    pub per_bottom: Vec<BottomSummary>,
    /// Set when a limit of the budget ended the run early: the grasps are then those of
    /// the units that finished.
    pub partial: Option<budget::Partial>,
}

impl GraspSet {
    /// Distinct prototypes with a grasp over all bottoms.
    pub fn prototypes(&self) -> usize {
        let mut keys: Vec<_> = self.grasps.iter().map(|g| g.prototype()).collect();
        keys.sort_unstable();
        keys.dedup();
        keys.len()
    }

    /// Canonical keys of every grasp, sorted (for comparing grasp sets).
    pub fn canonical_keys(&self, prep: &crate::PreparedPart) -> Vec<CanonicalKey> {
        let mut keys: Vec<CanonicalKey> = self
            .grasps
            .iter()
            .map(|g| {
                let n = prep.bottoms[g.bottom as usize].normal;
                g.canonical_key([n.x, n.y, n.z])
            })
            .collect();
        keys.sort_unstable();
        keys
    }

    /// Number of physically feasible grasps.
    pub fn feasible(&self) -> usize {
        self.grasps.iter().filter(|g| g.feasible()).count()
    }
}
