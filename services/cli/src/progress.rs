//! A progress bar over face quadruples while the enumeration runs, on a terminal only.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::thread;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// How often the bar reads the counter.
const REFRESH: Duration = Duration::from_millis(100);

/// Runs `work` with a counter it should advance once per finished quadruple. When stderr
/// is a terminal a scoped thread shows a bar over `total` quadruples until `work`
/// returns; otherwise nothing is drawn.
pub fn with_progress<T>(total: u64, label: &str, work: impl FnOnce(&AtomicU64) -> T) -> T {
    let done = AtomicU64::new(0);
    if !std::io::stderr().is_terminal() {
        return work(&done);
    }
    let finished = AtomicBool::new(false);
    thread::scope(|s| {
        let watcher = s.spawn(|| {
            let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
            if let Ok(style) = ProgressStyle::with_template(
                "{prefix} [{bar:40}] {pos}/{len} quadruples, {elapsed} (eta {eta})",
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
