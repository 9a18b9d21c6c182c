//! `grasps --best N`: the N best grasps with their scores.

use std::io::{self, Write};

use super::columns::{mm, write_columns};
use crate::ranking::Ranking;

const HEADER: [&str; 10] = [
    "rank",
    "id",
    "bottom",
    "capture",
    "contact",
    "cop",
    "clearance",
    "combined",
    "δ0",
    "δ*",
];

/// Writes the ranking table (`pitch` turns δ0 and δ* into mm; `bottoms[i]` is the
/// bottom of grasp `i`).
pub fn write_ranking(
    out: &mut dyn Write,
    r: &Ranking,
    bottoms: &dyn Fn(usize) -> u32,
    pitch: f64,
) -> io::Result<()> {
    writeln!(
        out,
        "best {} of {} ranked grasps by {} (margins and δ in mm, combined 0..1):",
        r.best.len(),
        r.ranked,
        r.metric.name()
    )?;
    let rows: Vec<Vec<String>> = r
        .best
        .iter()
        .enumerate()
        .map(|(rank, b)| {
            let s = &b.scores;
            vec![
                (rank + 1).to_string(),
                b.id.to_string(),
                bottoms(b.id).to_string(),
                mm(s.capture),
                mm(s.contact),
                mm(s.cop),
                mm(s.clearance),
                format!("{:.3}", s.combined),
                mm(b.delta0 * pitch),
                mm(b.delta_star * pitch),
            ]
        })
        .collect();
    write_columns(out, &HEADER, &rows, &[])
}
