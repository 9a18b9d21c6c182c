//! The gripper flags every subcommand shares (`#[command(flatten)]`): which cell file,
//! and single values that override it.

use std::path::PathBuf;

use clap::Args;
use pingrip_planner::Gripper;
use thiserror::Error;

use pingrip_deployment::{self as cell, ActuationSection, CellError, CellFile, CellSource};

/// `--cell` and the gripper overrides.
#[derive(Debug, Clone, Default, Args)]
#[command(next_help_heading = "Cell and gripper")]
pub struct GripperArgs {
    /// Cell file (TOML, see deploy/cell.toml). Default: the file named by
    /// $PINGRIP_CELL, else the cell built into the binary.
    #[arg(long, value_name = "FILE")]
    pub cell: Option<PathBuf>,
    /// K: pins per side of the K×K pin array (overrides gripper.grid).
    #[arg(long, value_name = "K")]
    pub grid: Option<u32>,
    /// Distance between neighbouring pins in mm (overrides gripper.pitch).
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    pub pitch: Option<f64>,
    /// Radius of the spherical pin tip and shaft in mm (overrides gripper.pin-radius).
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    pub pin_radius: Option<f64>,
    /// H: number of discrete pin extensions 0..H-1 (overrides gripper.height-levels).
    #[arg(long, value_name = "H")]
    pub height_levels: Option<u32>,
    /// Extension per level in mm (overrides gripper.height-step).
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    pub height_step: Option<f64>,
}

/// The cell in force: the file's values with the flags applied, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// The gripper.
    pub gripper: Gripper,
    /// Mesh coplanarity tolerance (relative to the bounding-box diagonal).
    pub coplanar_tolerance: f64,
    /// The actuators (settle time, plate friction, errors), for the simulated gripper.
    pub actuation: ActuationSection,
    /// Where the file values came from.
    pub source: CellSource,
    /// The flags that overrode a value (`--grid 4`, ...), in the order above.
    pub overrides: Vec<String>,
}

/// Why the cell in force could not be formed.
#[derive(Debug, Error)]
pub enum GripperArgsError {
    /// Reading or parsing the cell file failed.
    #[error(transparent)]
    Cell(#[from] CellError),
    /// A flag's value is invalid (`--grid 0`).
    #[error("--{flag} {value}: {why}")]
    Flag {
        /// The flag, without dashes.
        flag: &'static str,
        /// Its value.
        value: String,
        /// What the gripper check says.
        why: String,
    },
}

impl GripperArgs {
    /// Loads the cell, applies the flags and validates the result. An invalid value is
    /// blamed on the flag when a flag set it, on the cell file otherwise.
    pub fn resolve(&self) -> Result<Cell, GripperArgsError> {
        let loaded = cell::load(cell::locate(self.cell.as_deref()))?;
        let mut g = loaded.file.gripper.clone();
        let mut overrides = Vec::new();
        let mut set =
            |flag: &'static str, value: String| overrides.push(format!("--{flag} {value}"));
        if let Some(v) = self.grid {
            g.grid = v;
            set("grid", v.to_string());
        }
        if let Some(v) = self.pitch {
            g.pitch = v;
            set("pitch", v.to_string());
        }
        if let Some(v) = self.pin_radius {
            g.pin_radius = v;
            set("pin-radius", v.to_string());
        }
        if let Some(v) = self.height_levels {
            g.height_levels = v;
            set("height-levels", v.to_string());
        }
        if let Some(v) = self.height_step {
            g.height_step = v;
            set("height-step", v.to_string());
        }
        let file = CellFile {
            gripper: g,
            ..loaded.file.clone()
        };
        if let Err(e) = file.gripper.validate()
            && let Some(flag) = self.flag_for(e.field)
        {
            return Err(GripperArgsError::Flag {
                flag,
                value: e.value,
                why: e.why.to_owned(),
            });
        }
        file.validate().map_err(|problem| CellError::Invalid {
            source_name: loaded.source.clone(),
            problem,
        })?;
        Ok(Cell {
            gripper: file.gripper,
            coplanar_tolerance: file.planner.coplanar_tolerance,
            actuation: file.actuation,
            source: loaded.source,
            overrides,
        })
    }

    /// The flag that set the cell key `field`, if one did.
    fn flag_for(&self, field: &str) -> Option<&'static str> {
        match field {
            "grid" if self.grid.is_some() => Some("grid"),
            "pitch" if self.pitch.is_some() => Some("pitch"),
            "pin-radius" if self.pin_radius.is_some() => Some("pin-radius"),
            "height-levels" if self.height_levels.is_some() => Some("height-levels"),
            "height-step" if self.height_step.is_some() => Some("height-step"),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn embedded() -> GripperArgs {
        // An explicit embedded source would need the environment; a file path keeps the
        // test independent of $PINGRIP_CELL.
        GripperArgs {
            cell: Some(PathBuf::from(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../deploy/cell.toml"
            ))),
            ..GripperArgs::default()
        }
    }

    #[test]
    fn flags_override_the_file() {
        let args = GripperArgs {
            grid: Some(4),
            height_step: Some(1.5),
            ..embedded()
        };
        let cell = args.resolve().unwrap();
        assert_eq!(cell.gripper.grid, 4);
        assert_eq!(cell.gripper.height_step, 1.5);
        assert_eq!(cell.gripper.pitch, 10.0);
        assert_eq!(cell.overrides, ["--grid 4", "--height-step 1.5"]);
    }

    #[test]
    fn bad_flag_is_blamed_on_the_flag() {
        let args = GripperArgs {
            grid: Some(0),
            ..embedded()
        };
        let msg = args.resolve().unwrap_err().to_string();
        assert!(msg.starts_with("--grid 0: "), "{msg}");
    }

    #[test]
    fn missing_cell_file_is_named() {
        let args = GripperArgs {
            cell: Some(PathBuf::from("/nonexistent/cell.toml")),
            ..GripperArgs::default()
        };
        let msg = args.resolve().unwrap_err().to_string();
        assert!(msg.contains("/nonexistent/cell.toml"), "{msg}");
    }
}
