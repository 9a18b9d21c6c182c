//! Progress on a terminal only: a bar over the enumeration's estimated work once it has
//! run for [`BAR_AFTER`], a spinner for phases without a count (graph build, artifact
//! load and save). Nothing is drawn when stderr is not a terminal (piped, redirected,
//! tests).

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::thread;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// How often the bar reads the counter.
const REFRESH: Duration = Duration::from_millis(100);

/// A run shorter than this shows no bar.
pub const BAR_AFTER: Duration = Duration::from_secs(1);

/// Runs `work` with a counter it advances by the work it finished, out of `total`. When
/// stderr is a terminal and the work lasts more than [`BAR_AFTER`], a scoped thread
/// shows a bar until `work` returns; otherwise nothing is drawn.
pub fn with_progress<T>(total: u64, label: &str, work: impl FnOnce(&AtomicU64) -> T) -> T {
    let done = AtomicU64::new(0);
    if !std::io::stderr().is_terminal() {
        return work(&done);
    }
    let finished = AtomicBool::new(false);
    thread::scope(|s| {
        let watcher = s.spawn(|| {
            let start = std::time::Instant::now();
            while start.elapsed() < BAR_AFTER {
                if finished.load(Ordering::Acquire) {
                    return;
                }
                thread::park_timeout(REFRESH);
            }
            let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
            if let Ok(style) = ProgressStyle::with_template(
                "{prefix} [{bar:40}] {percent:>3}% of the estimated work, {elapsed} (eta {eta})",
            ) {
                bar.set_style(style.progress_chars("=> "));
            }
            bar.set_prefix(label.to_owned());
            while !finished.load(Ordering::Acquire) {
                bar.set_position(done.load(Ordering::Relaxed));
                // Woken early by `unpark` when the work ends.
                thread::park_timeout(REFRESH);
            }
            bar.finish_and_clear();
        });
        // Stops the bar even if `work` panics (the scope would otherwise wait forever).
        let _stop = StopOnDrop {
            finished: &finished,
            watcher: watcher.thread().clone(),
        };
        work(&done)
    })
}

/// Runs `work` under a spinner labelled `label` (with the elapsed time) when stderr is
/// a terminal; the spinner is cleared when `work` returns, even by a panic.
pub fn with_spinner<T>(label: &str, work: impl FnOnce() -> T) -> T {
    if !std::io::stderr().is_terminal() {
        return work();
    }
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template("{spinner} {prefix}, {elapsed}") {
        bar.set_style(style);
    }
    bar.set_prefix(label.to_owned());
    bar.enable_steady_tick(REFRESH);
    let _clear = ClearOnDrop(bar);
    work()
}

/// Clears a spinner when dropped.
struct ClearOnDrop(ProgressBar);

impl Drop for ClearOnDrop {
    fn drop(&mut self) {
        self.0.finish_and_clear();
    }
}

/// Ends the watcher loop when dropped.
struct StopOnDrop<'a> {
    finished: &'a AtomicBool,
    watcher: thread::Thread,
}

impl Drop for StopOnDrop<'_> {
    fn drop(&mut self) {
        self.finished.store(true, Ordering::Release);
        self.watcher.unpark();
    }
}

/// A bar over a job's enumeration in a cell, fed by its shards' `Progress` events (each
/// shard's part of the job, in parts per million): drawn on a terminal only, from the
/// first event on, and cleared by [`CellProgress::finish`] or when dropped.
#[derive(Debug)]
pub struct CellProgress {
    bar: Option<ProgressBar>,
    /// The newest count of each shard.
    shards: std::collections::BTreeMap<u32, u32>,
}

impl CellProgress {
    /// No bar yet.
    pub fn new() -> Self {
        CellProgress {
            bar: None,
            shards: Default::default(),
        }
    }

    /// Takes shard `shard`'s newest count (parts per million of the job); gives the
    /// job's, the shards' counts added.
    pub fn update(&mut self, shard: u32, parts_per_million: u32) -> u64 {
        self.shards.insert(shard, parts_per_million);
        let whole: u64 = self.shards.values().map(|&c| u64::from(c)).sum();
        let whole = whole.min(u64::from(pingrip_wire::pipeline::PROGRESS_WHOLE));
        if self.bar.is_none() && std::io::stderr().is_terminal() {
            let total = u64::from(pingrip_wire::pipeline::PROGRESS_WHOLE);
            let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
            if let Ok(style) = ProgressStyle::with_template(
                "enumerating in the cell [{bar:40}] {percent:>3}% of the estimated work, {elapsed} (eta {eta})",
            ) {
                bar.set_style(style.progress_chars("=> "));
            }
            self.bar = Some(bar);
        }
        if let Some(bar) = &self.bar {
            bar.set_position(whole);
        }
        whole
    }

    /// Clears the bar (the enumeration is over).
    pub fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}

impl Default for CellProgress {
    fn default() -> Self {
        Self::new()
    }
}

impl Drop for CellProgress {
    fn drop(&mut self) {
        self.finish();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_job_s_progress_is_the_newest_count_of_each_shard_added() {
        let mut p = CellProgress::new();
        assert_eq!(p.update(0, 100_000), 100_000);
        assert_eq!(p.update(1, 250_000), 350_000);
        assert_eq!(
            p.update(0, 300_000),
            550_000,
            "shard 0's newer count replaces its older"
        );
        assert_eq!(p.update(1, 900_000), 1_000_000, "never past the whole job");
    }
}
