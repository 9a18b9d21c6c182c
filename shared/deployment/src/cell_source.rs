//! Where the cell file is found (`--cell FILE`, else `$PINGRIP_CELL`, else the copy of
//! `deploy/cell.toml` compiled in, so every binary runs from any directory), and reading
//! it: [`locate`], [`load`], [`load_gripper`].

use std::fmt;
use std::path::{Path, PathBuf};

use pingrip_planner::Gripper;
use thiserror::Error;

use crate::cell_file::{CellFile, parse};
use crate::error::InvalidValue;

/// The environment variable naming a cell file when `--cell` is not given. The
/// supervisor sets it for every child to the deployment's `cell`.
pub const CELL_ENV: &str = "PINGRIP_CELL";

/// `deploy/cell.toml` as it was when the binary was built.
pub const EMBEDDED_CELL: &str = include_str!("../../../deploy/cell.toml");

/// Where the cell came from (for messages and the summary).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CellSource {
    /// `--cell FILE`.
    Flag(PathBuf),
    /// `$PINGRIP_CELL`.
    Env(PathBuf),
    /// The copy compiled into the binary.
    Embedded,
}

impl CellSource {
    /// `file:line (from $PINGRIP_CELL)`: the source with a line, for messages.
    pub fn at(&self, line: Option<usize>) -> String {
        let line = line.map(|l| format!(":{l}")).unwrap_or_default();
        match self {
            CellSource::Flag(p) => format!("{}{line}", p.display()),
            CellSource::Env(p) => format!("{}{line} (from ${CELL_ENV})", p.display()),
            CellSource::Embedded => format!("built-in deploy/cell.toml{line}"),
        }
    }
}

impl fmt::Display for CellSource {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.at(None))
    }
}

/// Why the cell could not be read.
#[derive(Debug, Error)]
pub enum CellError {
    /// The file could not be read.
    #[error("cell file {source_name}: cannot read it: {error}")]
    Read {
        /// Where it was looked for.
        source_name: CellSource,
        /// The I/O failure.
        error: std::io::Error,
    },
    /// The TOML is malformed, a key is unknown or missing, or a value has the wrong type.
    #[error("cell file {}: {message}", source_name.at(*line))]
    Parse {
        /// Which file.
        source_name: CellSource,
        /// 1-based line of the problem, when TOML gives a position.
        line: Option<usize>,
        /// What is wrong, with the key when it can be told.
        message: String,
    },
    /// A value parses but makes no sense (a gripper parameter, a tolerance).
    #[error("cell file {source_name}: {problem}")]
    Invalid {
        /// Which file.
        source_name: CellSource,
        /// The key, its value and the rule it breaks.
        #[source]
        problem: InvalidValue,
    },
}

/// A cell read from its source, before flag overrides.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedCell {
    /// The parsed file.
    pub file: CellFile,
    /// Where it came from.
    pub source: CellSource,
}

/// Finds the cell: `flag`, else `$PINGRIP_CELL` (when set and not empty), else the
/// embedded copy.
pub fn locate(flag: Option<&Path>) -> CellSource {
    if let Some(p) = flag {
        return CellSource::Flag(p.to_path_buf());
    }
    match std::env::var_os(CELL_ENV) {
        Some(p) if !p.is_empty() => CellSource::Env(PathBuf::from(p)),
        _ => CellSource::Embedded,
    }
}

/// Reads and parses the cell from `source`. Values are not validated here: flags may
/// still override them (the CLI's gripper flags, say).
pub fn load(source: CellSource) -> Result<LoadedCell, CellError> {
    let text = match &source {
        CellSource::Flag(p) | CellSource::Env(p) => match std::fs::read_to_string(p) {
            Ok(t) => t,
            Err(error) => {
                return Err(CellError::Read {
                    source_name: source,
                    error,
                });
            }
        },
        CellSource::Embedded => EMBEDDED_CELL.to_owned(),
    };
    let file = parse(&text).map_err(|(line, message)| CellError::Parse {
        source_name: source.clone(),
        line,
        message,
    })?;
    Ok(LoadedCell { file, source })
}

/// The validated gripper of the cell `flag`, else `$PINGRIP_CELL`, else the built-in
/// cell: what a service that plans for the gripper runs on.
pub fn load_gripper(flag: Option<&Path>) -> Result<Gripper, CellError> {
    load_cell(flag).map(|cell| cell.gripper)
}

/// The validated cell file `flag`, else `$PINGRIP_CELL`, else the built-in cell: the
/// gripper with the actuators' timing, what a service that drives the gripper runs on.
pub fn load_cell(flag: Option<&Path>) -> Result<CellFile, CellError> {
    let loaded = load(locate(flag))?;
    loaded
        .file
        .validate()
        .map_err(|problem| CellError::Invalid {
            source_name: loaded.source.clone(),
            problem,
        })?;
    Ok(loaded.file)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_named_cell_file_gives_its_gripper() {
        let dir = std::env::temp_dir().join(format!("pingrip-cell-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("cell.toml");
        std::fs::write(
            &path,
            EMBEDDED_CELL.replace("jaw-max = 120.0", "jaw-max = 55.0"),
        )
        .unwrap();
        let g = load_gripper(Some(&path)).unwrap();
        assert_eq!(g.jaw_max, 55.0);
        std::fs::write(
            &path,
            EMBEDDED_CELL.replace("settle-s = 0.05", "settle-s = 0.125"),
        )
        .unwrap();
        assert_eq!(load_cell(Some(&path)).unwrap().actuation.settle_s, 0.125);
        std::fs::write(&path, EMBEDDED_CELL.replace("grid = 8", "grid = 0")).unwrap();
        let e = load_gripper(Some(&path)).unwrap_err().to_string();
        assert!(e.contains("gripper.grid") && e.contains("cell.toml"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
