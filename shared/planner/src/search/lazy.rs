//! Shortest paths through edges that must pass a costly check (an edge simulated on
//! the real part, say), checking as few edges as it can.
//!
//! Lazy shortest path: plan on the whole graph as if every unchecked edge passed,
//! check the unchecked edges of that path only, drop the ones that fail, plan again.
//! Unchecked edges are optimistic, so the first path whose edges have all passed is a
//! cheapest path of the graph of passing edges; every round removes at least one edge,
//! so the search ends.

use std::collections::{HashMap, HashSet};

use super::dijkstra_path;
use crate::graph::csr::Csr;

/// What a lazy search found and what it cost.
#[derive(Debug, Clone, PartialEq)]
pub struct LazyPath {
    /// A cheapest path through passing edges, `from ..= to` (`None`: there is none).
    pub path: Option<Vec<u32>>,
    /// Its cost (edges, or the cost function's sum).
    pub cost: f64,
    /// Edges checked.
    pub checked: usize,
    /// Of them, edges that failed.
    pub rejected: usize,
    /// Plans made (one per round).
    pub rounds: usize,
}

/// A cheapest path from `from` to `to` under `cost` (non-negative; `|_, _| 1.0` for the
/// fewest edges) using only edges for which `check` says true. `check` gets every
/// unchecked edge of a candidate path at once (so it can check them in parallel) and
/// answers one bool per edge, or an error that ends the search (a budget, say).
///
/// ```
/// use pingrip_planner::Csr;
/// use pingrip_planner::search::lazy_path;
///
/// let g = Csr::from_edges(4, &mut vec![(0, 1), (1, 3), (0, 2), (2, 3)])?;
/// // The edge 1 → 3 fails its check: the path goes through 2.
/// let found = lazy_path(&g, 0, 3, |_, _| 1.0, |edges| {
///     Ok::<_, ()>(edges.iter().map(|&e| e != (1, 3)).collect())
/// }).unwrap();
/// assert_eq!(found.path, Some(vec![0, 2, 3]));
/// assert_eq!((found.rejected, found.rounds), (1, 3));
/// # Ok::<(), pingrip_planner::CsrError>(())
/// ```
pub fn lazy_path<E>(
    g: &Csr,
    from: u32,
    to: u32,
    cost: impl Fn(u32, u32) -> f64,
    mut check: impl FnMut(&[(u32, u32)]) -> Result<Vec<bool>, E>,
) -> Result<LazyPath, E> {
    let mut verdicts: HashMap<(u32, u32), bool> = HashMap::new();
    let mut failed: HashSet<(u32, u32)> = HashSet::new();
    let mut rounds = 0;
    loop {
        rounds += 1;
        let found = dijkstra_path(g, from, to, |u, v| {
            if failed.contains(&(u, v)) {
                f64::INFINITY
            } else {
                cost(u, v)
            }
        });
        let done = |path, cost| LazyPath {
            path,
            cost,
            checked: verdicts.len(),
            rejected: failed.len(),
            rounds,
        };
        let Some((total, path)) = found else {
            return Ok(done(None, f64::INFINITY));
        };
        let unchecked: Vec<(u32, u32)> = path
            .windows(2)
            .map(|w| (w[0], w[1]))
            .filter(|e| !verdicts.contains_key(e))
            .collect();
        if unchecked.is_empty() {
            return Ok(done(Some(path), total));
        }
        let answers = check(&unchecked)?;
        for (e, ok) in unchecked.into_iter().zip(answers) {
            verdicts.insert(e, ok);
            if !ok {
                failed.insert(e);
            }
        }
    }
}
