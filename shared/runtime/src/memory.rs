//! Allocator settings for long-running processes that repeat large jobs.

/// Blocks up to this size come from glibc's heap instead of a fresh `mmap` (unmapped
/// again on free); also the heap's trim threshold. 32 MiB is the largest mmap threshold
/// glibc accepts on 64-bit targets (mallopt(3)).
pub const KEEP_BYTES: i32 = 32 << 20;

/// Keeps freed memory for the next job (glibc): blocks up to `KEEP_BYTES` (32 MiB) come from
/// the heap and freed heap memory is not returned to the kernel below that size.
///
/// A job allocates a few MB per phase (grasp lists, regions, CSR) and frees them. By
/// default glibc maps each such block fresh and unmaps it on free, so every job page-faults
/// its memory in again, on the job's path. A service runs job after job and keeps its
/// peak instead. Other C libraries: a no-op.
///
/// For the job services (grasp-enum, graph-build) only: in path-search it lengthened the
/// tail of warm plan queries (BENCHMARKS.md, "The plan query: the floor and the p99"),
/// so the latency services keep glibc's defaults.
pub fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt(3) with documented parameters, before the threads that allocate.
    #[allow(unsafe_code, reason = "mallopt needs libc")]
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, KEEP_BYTES);
        libc::mallopt(libc::M_TRIM_THRESHOLD, KEEP_BYTES);
    }
}

/// A global allocator that is glibc's (`System`), except that a refused allocation is
/// first written down in the file of [`note_allocation_failures_in`]: the process then
/// aborts as usual (`handle_alloc_error`), and its restarted successor reads with
/// [`take_allocation_failure`] that the previous run died of its memory limit
/// (`RLIMIT_AS`), not of a crash. Install it in a service's `main.rs`:
///
/// ```no_run
/// #[global_allocator]
/// static ALLOC: pingrip_runtime::NotingAlloc = pingrip_runtime::NotingAlloc;
/// # fn main() {}
/// ```
#[derive(Debug, Clone, Copy, Default)]
pub struct NotingAlloc;

/// The descriptor [`NotingAlloc`] writes to (-1: none).
static NOTE_FD: std::sync::atomic::AtomicI32 = std::sync::atomic::AtomicI32::new(-1);

/// What [`NotingAlloc`] writes when an allocation is refused.
pub const ALLOCATION_FAILED: &[u8] = b"memory limit: an allocation was refused\n";

fn note_refusal() {
    let fd = NOTE_FD.load(std::sync::atomic::Ordering::Relaxed);
    if fd >= 0 {
        // SAFETY: write(2) of a static buffer to a descriptor this process opened; no
        // allocation (the allocator just failed).
        #[allow(unsafe_code, reason = "write(2) without allocating")]
        unsafe {
            libc::write(
                fd,
                ALLOCATION_FAILED.as_ptr().cast(),
                ALLOCATION_FAILED.len(),
            );
        }
    }
}

// SAFETY: every call is forwarded to `System` unchanged; only a null result is noted.
#[allow(unsafe_code, reason = "a GlobalAlloc impl is unsafe by definition")]
unsafe impl std::alloc::GlobalAlloc for NotingAlloc {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        // SAFETY: the caller's contract, forwarded.
        let p = unsafe { std::alloc::System.alloc(layout) };
        if p.is_null() {
            note_refusal();
        }
        p
    }

    unsafe fn alloc_zeroed(&self, layout: std::alloc::Layout) -> *mut u8 {
        // SAFETY: the caller's contract, forwarded.
        let p = unsafe { std::alloc::System.alloc_zeroed(layout) };
        if p.is_null() {
            note_refusal();
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        // SAFETY: the caller's contract, forwarded.
        unsafe { std::alloc::System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: std::alloc::Layout, new: usize) -> *mut u8 {
        // SAFETY: the caller's contract, forwarded.
        let p = unsafe { std::alloc::System.realloc(ptr, layout, new) };
        if p.is_null() {
            note_refusal();
        }
        p
    }
}

/// From now on, a refused allocation ([`NotingAlloc`]) is written to `path` (created,
/// appended to). The descriptor stays open for the process's life.
pub fn note_allocation_failures_in(path: &std::path::Path) -> std::io::Result<()> {
    use std::os::fd::IntoRawFd;
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let f = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)?;
    let old = NOTE_FD.swap(f.into_raw_fd(), std::sync::atomic::Ordering::Relaxed);
    if old >= 0 {
        // SAFETY: a descriptor this function opened earlier and nobody else holds.
        #[allow(unsafe_code, reason = "close(2) of our own descriptor")]
        unsafe {
            libc::close(old);
        }
    }
    Ok(())
}

/// Whether a previous process noted a refused allocation in `path`; empties the file.
pub fn take_allocation_failure(path: &std::path::Path) -> bool {
    let noted = std::fs::metadata(path).is_ok_and(|m| m.len() > 0);
    if noted {
        let _ = std::fs::write(path, b"");
    }
    noted
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_noted_refusal_is_taken_once() {
        let path = std::env::temp_dir().join(format!("pingrip-oom-{}", std::process::id()));
        let _ = std::fs::remove_file(&path);
        assert!(!take_allocation_failure(&path), "no file: nothing noted");
        note_allocation_failures_in(&path).unwrap();
        assert!(!take_allocation_failure(&path), "empty: nothing noted");
        note_refusal();
        assert_eq!(std::fs::read(&path).unwrap(), ALLOCATION_FAILED);
        assert!(take_allocation_failure(&path));
        assert!(!take_allocation_failure(&path), "taken");
        NOTE_FD.store(-1, std::sync::atomic::Ordering::Relaxed);
        std::fs::remove_file(&path).unwrap();
    }
}
