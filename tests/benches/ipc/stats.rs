//! Percentiles, medians and the load average for the tables.

#[allow(clippy::wildcard_imports)] // the bench's own imports
use super::*;

/// Percentile `q` (0..1) of sorted nanoseconds, in µs.
pub(crate) fn pct(sorted: &[u64], q: f64) -> f64 {
    let i = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len()) - 1;
    sorted[i] as f64 / 1e3
}

#[derive(Debug, Clone, Copy)]
pub(crate) struct Stats {
    pub(crate) p50: f64,
    pub(crate) p99: f64,
    pub(crate) p999: f64,
    pub(crate) max: f64,
}

pub(crate) fn stats(mut ns: Vec<u64>) -> Stats {
    ns.sort_unstable();
    Stats {
        p50: pct(&ns, 0.5),
        p99: pct(&ns, 0.99),
        p999: pct(&ns, 0.999),
        max: pct(&ns, 1.0),
    }
}

pub(crate) fn median_ms(v: &[Duration]) -> f64 {
    let mut ms: Vec<f64> = v.iter().map(|d| d.as_secs_f64() * 1e3).collect();
    ms.sort_by(f64::total_cmp);
    ms[ms.len() / 2]
}

pub(crate) fn min_med_max(v: &[Duration]) -> (f64, f64, f64) {
    let mut ms: Vec<f64> = v.iter().map(|d| d.as_secs_f64() * 1e3).collect();
    ms.sort_by(f64::total_cmp);
    (ms[0], ms[ms.len() / 2], ms[ms.len() - 1])
}

pub(crate) fn load_avg() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_default()
}
