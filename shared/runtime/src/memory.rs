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
