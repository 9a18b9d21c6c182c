//! A plain text table: a header, a rule, right-aligned cells (left-aligned where asked).

use std::io::{self, Write};

/// Writes `header` and `rows` in columns two spaces apart; the columns in `left` are
/// left-aligned, the others right-aligned.
pub fn write_columns(
    out: &mut dyn Write,
    header: &[&str],
    rows: &[Vec<String>],
    left: &[usize],
) -> io::Result<()> {
    let mut widths: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for row in rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let line = |out: &mut dyn Write, row: &mut dyn Iterator<Item = &str>| -> io::Result<()> {
        let mut text = String::new();
        for (i, (cell, &w)) in row.zip(&widths).enumerate() {
            if i > 0 {
                text.push_str("  ");
            }
            if left.contains(&i) {
                text.push_str(&format!("{cell:<w$}"));
            } else {
                text.push_str(&format!("{cell:>w$}"));
            }
        }
        writeln!(out, "{}", text.trim_end())
    };
    line(out, &mut header.iter().copied())?;
    let rule = widths.iter().sum::<usize>() + 2 * widths.len().saturating_sub(1);
    writeln!(out, "{}", "-".repeat(rule))?;
    for row in rows {
        line(out, &mut row.iter().map(String::as_str))?;
    }
    Ok(())
}

/// A length in mm with three decimals, `inf` when not finite.
pub fn mm(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.3}")
    } else {
        "inf".to_owned()
    }
}
