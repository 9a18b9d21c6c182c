//! `grasps --best N --by METRIC`: the inescapable region of every rankable grasp (in
//! parallel), its scores, and the N best.

use pingrip_planner::ics_input;
use pingrip_planner::rank::{self, Scores};
use pingrip_planner::{GraspSet, Gripper, PreparedPart, ics};
use rayon::prelude::*;

use crate::cli::MetricArg;

/// The N best grasps of a set.
#[derive(Debug, Clone)]
pub struct Ranking {
    /// What they are ranked by.
    pub metric: MetricArg,
    /// How many grasps were ranked (the feasible ones, or all with `--paper`).
    pub ranked: usize,
    /// The best, best first.
    pub best: Vec<Ranked>,
}

/// One ranked grasp.
#[derive(Debug, Clone, Copy)]
pub struct Ranked {
    /// Its id: position in the enumerated set (`pingrip/grasps@1` `id`).
    pub id: usize,
    /// Its scores (mm; `combined` 0..1).
    pub scores: Scores,
    /// δ0 (grid units).
    pub delta0: f64,
    /// δ* (grid units, may be infinite).
    pub delta_star: f64,
}

/// Ranks the feasible grasps of `set` (every grasp when `paper`) and keeps the `n` best.
pub fn rank_best(
    prep: &PreparedPart,
    set: &GraspSet,
    gripper: &Gripper,
    paper: bool,
    n: usize,
    metric: MetricArg,
) -> Ranking {
    let ids: Vec<usize> = (0..set.grasps.len())
        .filter(|&i| paper || set.grasps[i].feasible())
        .collect();
    let grasps: Vec<_> = ids.iter().map(|&i| set.grasps[i]).collect();
    let step = gripper.step();
    let regions: Vec<ics::Ics> = grasps
        .par_iter()
        .map(|g| ics::compute(&ics_input(prep, g, step)))
        .collect();
    let scores = rank::score_all(prep, &grasps, &regions, gripper);
    let best = rank::best(&scores, n, metric.into())
        .into_iter()
        .map(|k| Ranked {
            id: ids[k],
            scores: scores[k],
            delta0: regions[k].delta0,
            delta_star: regions[k].delta_star,
        })
        .collect();
    Ranking {
        metric,
        ranked: ids.len(),
        best,
    }
}
