//! Per-child memory cgroups (cgroup v2), where the cell may create them: the unit
//! delegates its cgroup to the supervisor (`Delegate=yes`) and the deployment asks for
//! them (`[supervisor] memory-cgroups = true`). Then each child with a memory limit
//! runs in `<the supervisor's cgroup>/<service>-<instance>` with `memory.max` set (and
//! `memory.swap.max` 0, so a runaway job does not swap the cell to a halt); the kernel
//! OOM-kills it there, alone. Elsewhere (cgroup v1, no delegation, not asked), the
//! children get `RLIMIT_AS` instead ([`crate::child`]).
//!
//! cgroup v2 allows processes only in leaves of a cgroup whose controllers are enabled
//! for its children, so [`Cgroups::setup`] first moves the supervisor into
//! `<its cgroup>/supervisor`, then enables `+memory` in `cgroup.subtree_control`.
use std::path::{Path, PathBuf};

/// The supervisor's delegated cgroup, with the memory controller on for its children.
#[derive(Debug, Clone)]
pub struct Cgroups {
    base: PathBuf,
}

/// The cgroup path of this process in the unified hierarchy, from `/proc/self/cgroup`
/// text; `None` on a v1 or hybrid system (a line with named controllers).
pub fn unified_path(proc_self_cgroup: &str) -> Option<String> {
    let mut unified = None;
    for line in proc_self_cgroup.lines().filter(|l| !l.trim().is_empty()) {
        match line.strip_prefix("0::") {
            Some(p) => unified = Some(p.trim().to_string()),
            None => return None,
        }
    }
    unified
}

/// Why the per-child memory cgroups cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum CgroupError {
    /// This process is not in a cgroup v2 (unified) hierarchy.
    #[error("not a cgroup v2 (unified) hierarchy")]
    NotUnified,
    /// The delegated cgroup has no memory controller.
    #[error("no memory controller in {}", .0.display())]
    NoMemoryController(PathBuf),
    /// A cgroup file or directory could not be read or written.
    #[error("{}: {error}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// What the system said.
        error: std::io::Error,
    },
}

fn io_at(path: &Path) -> impl FnOnce(std::io::Error) -> CgroupError + '_ {
    move |error| CgroupError::Io {
        path: path.to_path_buf(),
        error,
    }
}

fn write(path: &Path, text: &str) -> Result<(), CgroupError> {
    std::fs::write(path, text).map_err(io_at(path))
}

impl Cgroups {
    /// Sets up the per-child cgroups under `mount` (`/sys/fs/cgroup`) for this process,
    /// whose `/proc/self/cgroup` is `proc_self_cgroup`; the reason when they are not
    /// available.
    pub fn setup(mount: &Path, proc_self_cgroup: &str) -> Result<Self, CgroupError> {
        let own = unified_path(proc_self_cgroup).ok_or(CgroupError::NotUnified)?;
        let base = mount.join(own.trim_start_matches('/'));
        let file = base.join("cgroup.controllers");
        let controllers = std::fs::read_to_string(&file).map_err(io_at(&file))?;
        if !controllers.split_whitespace().any(|c| c == "memory") {
            return Err(CgroupError::NoMemoryController(base));
        }
        let leaf = base.join("supervisor");
        std::fs::create_dir_all(&leaf).map_err(io_at(&leaf))?;
        write(&leaf.join("cgroup.procs"), &std::process::id().to_string())?;
        write(&base.join("cgroup.subtree_control"), "+memory")?;
        Ok(Self { base })
    }

    /// The cgroup of child `label` (`name-instance`) with `memory.max` = `bytes`:
    /// created if needed; returns its `cgroup.procs`, for the child to move itself in.
    pub fn child(&self, label: &str, bytes: u64) -> Result<PathBuf, CgroupError> {
        let dir = self.base.join(label);
        std::fs::create_dir_all(&dir).map_err(io_at(&dir))?;
        write(&dir.join("memory.max"), &bytes.to_string())?;
        if dir.join("memory.swap.max").exists() {
            write(&dir.join("memory.swap.max"), "0")?;
        }
        Ok(dir.join("cgroup.procs"))
    }

    /// How often the kernel OOM-killed in child `label`'s cgroup (`memory.events`).
    pub fn oom_kills(&self, label: &str) -> u64 {
        std::fs::read_to_string(self.base.join(label).join("memory.events"))
            .ok()
            .and_then(|t| {
                t.lines()
                    .find_map(|l| l.strip_prefix("oom_kill ")?.trim().parse().ok())
            })
            .unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_a_unified_hierarchy_counts() {
        assert_eq!(
            unified_path("0::/system.slice/pingrip.service\n").as_deref(),
            Some("/system.slice/pingrip.service")
        );
        // This machine's kind: v1 memory controller beside the unified mount.
        assert_eq!(unified_path("4:memory:/x\n0::/\n"), None);
        assert_eq!(unified_path(""), None);
    }

    #[test]
    fn setup_moves_the_supervisor_to_a_leaf_and_a_child_gets_its_limit() {
        let root = std::env::temp_dir().join(format!("pingrip-cgroup-{}", std::process::id()));
        let base = root.join("system.slice/pingrip.service");
        std::fs::create_dir_all(&base).unwrap();
        let own = "0::/system.slice/pingrip.service\n";
        let e = Cgroups::setup(&root, own).expect_err("no controllers file");
        assert!(matches!(e, CgroupError::Io { .. }), "{e}");
        assert!(e.to_string().contains("cgroup.controllers"), "{e}");
        std::fs::write(base.join("cgroup.controllers"), "cpu io pids\n").unwrap();
        let e = Cgroups::setup(&root, own).expect_err("no memory controller");
        assert!(matches!(e, CgroupError::NoMemoryController(_)), "{e}");
        std::fs::write(base.join("cgroup.controllers"), "cpu io memory pids\n").unwrap();
        let cg = Cgroups::setup(&root, own).expect("set up");
        let read = |p: &Path| std::fs::read_to_string(p).unwrap();
        assert_eq!(
            read(&base.join("supervisor/cgroup.procs")),
            std::process::id().to_string()
        );
        assert_eq!(read(&base.join("cgroup.subtree_control")), "+memory");
        std::fs::create_dir_all(base.join("grasp-enum-1")).unwrap();
        std::fs::write(base.join("grasp-enum-1/memory.swap.max"), "max").unwrap();
        let procs = cg.child("grasp-enum-1", 6 << 30).expect("child cgroup");
        assert_eq!(procs, base.join("grasp-enum-1/cgroup.procs"));
        assert_eq!(read(&base.join("grasp-enum-1/memory.max")), "6442450944");
        assert_eq!(read(&base.join("grasp-enum-1/memory.swap.max")), "0");
        assert_eq!(cg.oom_kills("grasp-enum-1"), 0);
        std::fs::write(
            base.join("grasp-enum-1/memory.events"),
            "low 0\nhigh 0\nmax 12\noom 2\noom_kill 2\n",
        )
        .unwrap();
        assert_eq!(cg.oom_kills("grasp-enum-1"), 2);
        std::fs::remove_dir_all(&root).unwrap();
    }
}
