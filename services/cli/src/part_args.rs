//! The part a subcommand plans for: the mesh file, its unit and how strictly it is
//! checked (`#[command(flatten)]`).

use std::path::PathBuf;

use clap::Args;
use pingrip_geometry::Part;
use pingrip_geometry::mesh::{LoadOptions, MeshError, ParseUnitError, Unit, load_part};
use thiserror::Error;

/// `PART`, `--unit`, `--strict`, `--weld-tolerance` and `--weld-mm`.
#[derive(Debug, Clone, Args)]
pub struct PartArgs {
    /// The part's mesh: a closed polyhedral surface in OBJ, OFF, PLY (ASCII or binary)
    /// or STL (ASCII or binary), told apart by the file extension.
    #[arg(value_name = "PART")]
    pub part: PathBuf,
    /// Length unit of the mesh coordinates: mm, cm, m or in. Everything is converted
    /// to mm; every length printed or written is in mm.
    #[arg(long, value_name = "U", default_value = "mm")]
    pub unit: String,
    /// Check the mesh exactly, repairing nothing: merge only vertices at equal
    /// positions, refuse zero-area faces, and refuse faces that touch without sharing a
    /// vertex. Without it, vertices closer than the weld length are welded, zero-area
    /// slivers are removed where the surface stays closed, and only faces that cross
    /// are refused; the summary lists every repair.
    #[arg(long, conflicts_with_all = ["weld_tolerance", "weld_mm"])]
    pub strict: bool,
    /// Weld length relative to the part's bounding-box diagonal: vertices closer than
    /// REL × diagonal are merged before the topology is checked (0: only equal
    /// positions).
    #[arg(long, value_name = "REL", default_value_t = LoadOptions::default().weld_tolerance,
          value_parser = non_negative)]
    pub weld_tolerance: f64,
    /// Weld length in mm (after --unit), instead of --weld-tolerance.
    #[arg(long, value_name = "MM", value_parser = non_negative)]
    pub weld_mm: Option<f64>,
}

/// A tolerance flag's value that is not a finite number of zero or more.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{0:?} is not a finite number of zero or more")]
pub struct NotNonNegative(pub String);

/// A finite number, zero or more.
fn non_negative(s: &str) -> Result<f64, NotNonNegative> {
    match s.parse::<f64>() {
        Ok(x) if x.is_finite() && x >= 0.0 => Ok(x),
        _ => Err(NotNonNegative(s.to_owned())),
    }
}

/// Why the part could not be loaded.
#[derive(Debug, Error)]
pub enum PartArgsError {
    /// `--unit` is not a known unit.
    #[error("--unit: {0}")]
    Unit(#[from] ParseUnitError),
    /// The mesh could not be read or is not a valid part (the message names the file
    /// and, where there is one, the line).
    #[error(transparent)]
    Mesh(#[from] MeshError),
}

impl PartArgs {
    /// The unit given by `--unit`.
    pub fn unit(&self) -> Result<Unit, PartArgsError> {
        Ok(self.unit.parse()?)
    }

    /// The load options: the unit, the cell's coplanarity tolerance and the weld flags.
    pub fn options(&self, coplanar_tolerance: f64) -> Result<LoadOptions, PartArgsError> {
        Ok(LoadOptions {
            unit: self.unit()?,
            coplanar_tolerance,
            weld_tolerance: self.weld_tolerance,
            weld_mm: self.weld_mm,
            strict: self.strict,
        })
    }

    /// Reads and validates (and, unless `--strict`, repairs) the part with the cell's
    /// coplanarity tolerance.
    pub fn load(&self, coplanar_tolerance: f64) -> Result<Part, PartArgsError> {
        Ok(load_part(&self.part, &self.options(coplanar_tolerance)?)?)
    }
}
