//! `NODE` on the command line: a node index, or a grasp and a shift (`g3@1,2`, `3:1,2`),
//! resolved against a built graph.

use std::fmt;
use std::str::FromStr;

use pingrip_planner::ManipulationGraph;
use thiserror::Error;

/// A node as the operator names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NodeSpec {
    /// The node's index.
    Index(u32),
    /// A grasp of the graph shifted by (sq, sr).
    Shifted {
        /// Grasp id (index into the graph's grasps).
        grasp: u32,
        /// Shift along q.
        sq: u32,
        /// Shift along r.
        sr: u32,
    },
}

/// `NODE` is not of the form `N`, `gGRASP@SQ,SR` or `GRASP:SQ,SR`.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("'{0}' is not a node: use its index (17), gGRASP@SQ,SR (g3@1,2) or GRASP:SQ,SR (3:1,2)")]
pub struct ParseNodeError(String);

/// The node does not exist in this graph.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum NodeError {
    /// The index is not below the node count.
    #[error("node {index}: no such node, the graph has {nodes} nodes (0..={last})", last = nodes.saturating_sub(1))]
    NoSuchNode {
        /// The index given.
        index: u32,
        /// The graph's node count.
        nodes: u32,
    },
    /// The grasp id is not below the graph's grasp count.
    #[error("{spec}: no such grasp, the graph has {grasps} grasps (see `pingrip graph --json`)")]
    NoSuchGrasp {
        /// The node as given.
        spec: NodeSpec,
        /// The graph's grasp count.
        grasps: usize,
    },
    /// The shifted prototype leaves the plate.
    #[error(
        "{spec}: shift ({sq}, {sr}) does not fit the {k}×{k} plate: grasp {grasp} takes {fits}"
    )]
    ShiftDoesNotFit {
        /// The node as given.
        spec: NodeSpec,
        /// Grasp id.
        grasp: u32,
        /// Shift along q.
        sq: u32,
        /// Shift along r.
        sr: u32,
        /// K.
        k: u32,
        /// The shifts that fit, in words.
        fits: String,
    },
}

impl FromStr for NodeSpec {
    type Err = ParseNodeError;

    fn from_str(s: &str) -> Result<Self, ParseNodeError> {
        let bad = || ParseNodeError(s.to_owned());
        let t = s.trim();
        if let Ok(i) = t.parse::<u32>() {
            return Ok(NodeSpec::Index(i));
        }
        let (grasp, shift) = if let Some(rest) = t.strip_prefix(['g', 'G']) {
            rest.split_once('@').ok_or_else(bad)?
        } else {
            t.split_once(':').ok_or_else(bad)?
        };
        let (sq, sr) = shift.split_once(',').ok_or_else(bad)?;
        let num = |x: &str| x.trim().parse::<u32>().map_err(|_| bad());
        Ok(NodeSpec::Shifted {
            grasp: num(grasp)?,
            sq: num(sq)?,
            sr: num(sr)?,
        })
    }
}

impl fmt::Display for NodeSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NodeSpec::Index(i) => write!(f, "node {i}"),
            NodeSpec::Shifted { grasp, sq, sr } => write!(f, "g{grasp}@{sq},{sr}"),
        }
    }
}

impl NodeSpec {
    /// The node's index in `graph` (`k` = K, the plate size).
    pub fn resolve(&self, graph: &ManipulationGraph, k: u32) -> Result<u32, NodeError> {
        match *self {
            NodeSpec::Index(index) => {
                if index < graph.num_nodes() {
                    Ok(index)
                } else {
                    Err(NodeError::NoSuchNode {
                        index,
                        nodes: graph.num_nodes(),
                    })
                }
            }
            NodeSpec::Shifted { grasp, sq, sr } => {
                let Some(g) = graph.grasps.get(grasp as usize) else {
                    return Err(NodeError::NoSuchGrasp {
                        spec: *self,
                        grasps: graph.grasps.len(),
                    });
                };
                let found = match (u16::try_from(sq), u16::try_from(sr)) {
                    (Ok(q), Ok(r)) => graph.nodes.find(grasp, q, r),
                    _ => None,
                };
                found.ok_or_else(|| {
                    let (w, h) = g.extent();
                    let (w, h) = (w.max(0) as u32, h.max(0) as u32);
                    let fits = if w >= k || h >= k {
                        format!("no shift (its prototype spans {}×{} pins)", w + 1, h + 1)
                    } else {
                        format!(
                            "shifts 0..={} along q and 0..={} along r",
                            k - 1 - w,
                            k - 1 - h
                        )
                    };
                    NodeError::ShiftDoesNotFit {
                        spec: *self,
                        grasp,
                        sq,
                        sr,
                        k,
                        fits,
                    }
                })
            }
        }
    }
}

/// `g3@1,2`: the grasp and shift of node `n`.
pub fn node_label(graph: &ManipulationGraph, n: u32) -> String {
    let node = graph.nodes.nodes[n as usize];
    format!("g{}@{},{}", node.grasp, node.sq, node.sr)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_every_form() {
        assert_eq!("17".parse(), Ok(NodeSpec::Index(17)));
        let s = NodeSpec::Shifted {
            grasp: 3,
            sq: 1,
            sr: 2,
        };
        assert_eq!("g3@1,2".parse(), Ok(s));
        assert_eq!("3:1,2".parse(), Ok(s));
        assert_eq!("G3@1, 2".parse(), Ok(s));
        assert_eq!(s.to_string(), "g3@1,2");
    }

    #[test]
    fn rejects_malformed_nodes() {
        for bad in [
            "", "x", "g3", "g3@1", "3:1", "-1", "g-1@0,0", "g1@a,b", "3@1,2",
        ] {
            let e = bad.parse::<NodeSpec>().unwrap_err();
            assert!(e.to_string().contains("is not a node"), "{bad}: {e}");
        }
    }
}
