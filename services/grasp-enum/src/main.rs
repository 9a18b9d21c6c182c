//! `pingrip-grasp-enum`: see the library docs.

/// glibc's allocator, noting a refused allocation (the memory limit) for the restarted
/// instance to fail the job with "memory limit".
#[global_allocator]
static ALLOC: pingrip_runtime::NotingAlloc = pingrip_runtime::NotingAlloc;

fn main() -> std::process::ExitCode {
    pingrip_grasp_enum::main()
}
