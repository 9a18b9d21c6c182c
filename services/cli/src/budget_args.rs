//! The limits of an enumeration and of the graph built on it (`#[command(flatten)]`):
//! `--max-seconds`, `--max-grasps` and `--max-memory`. Past one the enumeration ends with
//! its results marked partial, and a graph build ends with an error saying which limit.

use clap::Args;
use pingrip_planner::Budget;

/// `--max-seconds`, `--max-grasps`, `--max-memory`.
#[derive(Debug, Clone, Args)]
pub struct BudgetArgs {
    /// Stop the enumeration after this many seconds of wall time; the grasps found so
    /// far are reported, marked partial. `graph` and `plan` build the graph within what
    /// is left of it. 0 means no limit.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 600.0,
        help_heading = "Limits"
    )]
    pub max_seconds: f64,
    /// Stop once this many grasps are kept (results marked partial). 0: no limit.
    #[arg(
        long,
        value_name = "N",
        default_value_t = 20_000_000,
        help_heading = "Limits"
    )]
    pub max_grasps: u64,
    /// Stop before the grasps and the prepared part take more than this much memory,
    /// e.g. 512M, 8G (binary units; a plain number is bytes); the same limit holds for
    /// the graph's nodes and edges. 0: no limit.
    #[arg(long, value_name = "SIZE", default_value = "8G", value_parser = parse_size,
          help_heading = "Limits")]
    pub max_memory: u64,
}

impl BudgetArgs {
    /// The budget these flags give.
    pub fn budget(&self) -> Budget {
        let positive = |x: f64| (x > 0.0 && x.is_finite()).then_some(x);
        Budget {
            max_seconds: positive(self.max_seconds),
            max_grasps: (self.max_grasps > 0).then_some(self.max_grasps),
            max_memory: (self.max_memory > 0).then_some(self.max_memory),
        }
    }
}

/// A `--max-memory` value that is not a size.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SizeError {
    /// Not a number with an optional suffix.
    #[error("{0:?} is not a size (e.g. 512M, 8G, 4096)")]
    NotASize(String),
    /// A negative or infinite size.
    #[error("{0:?}: a size must be 0 or more")]
    Negative(String),
}

/// `512M`, `8G`, `1.5G`, `4096`: a size in bytes with an optional K, M, G or T suffix
/// (powers of 1024, an optional trailing `B` or `iB`).
pub fn parse_size(s: &str) -> Result<u64, SizeError> {
    let t = s.trim();
    let t = t
        .strip_suffix("iB")
        .or_else(|| t.strip_suffix('B'))
        .unwrap_or(t);
    let (num, shift) = match t.chars().last().map(|c| c.to_ascii_uppercase()) {
        Some('K') => (&t[..t.len() - 1], 10),
        Some('M') => (&t[..t.len() - 1], 20),
        Some('G') => (&t[..t.len() - 1], 30),
        Some('T') => (&t[..t.len() - 1], 40),
        _ => (t, 0),
    };
    let x: f64 = num
        .trim()
        .parse()
        .map_err(|_| SizeError::NotASize(s.to_owned()))?;
    if !(x >= 0.0 && x.is_finite()) {
        return Err(SizeError::Negative(s.to_owned()));
    }
    Ok((x * (1u64 << shift) as f64) as u64)
}

#[cfg(test)]
mod tests {
    use super::{SizeError, parse_size};

    #[test]
    fn sizes_parse_with_binary_suffixes() {
        assert_eq!(parse_size("4096"), Ok(4096));
        assert_eq!(parse_size("512M"), Ok(512 << 20));
        assert_eq!(parse_size("8G"), Ok(8 << 30));
        assert_eq!(parse_size("8GiB"), Ok(8 << 30));
        assert_eq!(parse_size("1.5k"), Ok(1536));
        assert_eq!(parse_size("lots"), Err(SizeError::NotASize("lots".into())));
        assert_eq!(parse_size("-1G"), Err(SizeError::Negative("-1G".into())));
    }
}
