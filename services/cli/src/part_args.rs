//! The part a subcommand plans for: the mesh file and its unit (`#[command(flatten)]`).

use std::path::PathBuf;

use clap::Args;
use pingrip_geometry::Part;
use pingrip_geometry::mesh::{LoadOptions, MeshError, ParseUnitError, Unit, load_part};
use thiserror::Error;

/// `PART` and `--unit`.
#[derive(Debug, Clone, Args)]
pub struct PartArgs {
    /// The part's mesh: a closed polyhedral surface in OBJ, OFF or STL (ASCII or
    /// binary), told apart by the file extension.
    #[arg(value_name = "PART")]
    pub part: PathBuf,
    /// Length unit of the mesh coordinates: mm, cm, m or in. Everything is converted
    /// to mm; every length printed or written is in mm.
    #[arg(long, value_name = "U", default_value = "mm")]
    pub unit: String,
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

    /// Reads and validates the part with the cell's coplanarity tolerance.
    pub fn load(&self, coplanar_tolerance: f64) -> Result<Part, PartArgsError> {
        let opts = LoadOptions {
            unit: self.unit()?,
            coplanar_tolerance,
        };
        Ok(load_part(&self.part, &opts)?)
    }
}
