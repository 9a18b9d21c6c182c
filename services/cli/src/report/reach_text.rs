//! The human form of the reachability report of `plan --reach`.

use std::io::{self, Write};

use super::columns::write_columns;
use crate::reach::Reach;

/// Writes the report (`label` is the node's `gG@SQ,SR`).
pub fn write_reach(out: &mut dyn Write, r: &Reach, label: &str) -> io::Result<()> {
    writeln!(
        out,
        "reach:   node {} ({label}) on bottom {} reaches {} (itself included), {}; its weak \
         component has {}",
        r.node,
        r.bottom,
        count(r.reachable, "node", "nodes"),
        count(r.poses, "distinct pose", "distinct poses"),
        count(r.component, "node", "nodes")
    )?;
    writeln!(
        out,
        "components per bottom support (regrasps keep the bottom):"
    )?;
    let rows: Vec<Vec<String>> = r
        .per_bottom
        .iter()
        .map(|b| {
            vec![
                b.bottom.to_string(),
                b.nodes.to_string(),
                b.components.to_string(),
                b.largest.to_string(),
                b.reachable.to_string(),
            ]
        })
        .collect();
    write_columns(
        out,
        &["bottom", "nodes", "components", "largest", "reached"],
        &rows,
        &[],
    )
}

fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}
