//! What the caller chooses when loading: unit, format, tolerances, strictness.

use std::fmt;
use std::path::Path;
use std::str::FromStr;

use super::error::{MeshError, MeshErrorKind};

/// The length unit of a mesh file's coordinates.
///
/// ```
/// use pingrip_geometry::mesh::Unit;
/// let unit: Unit = "in".parse().unwrap();
/// assert_eq!(unit.to_mm(), 25.4);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Unit {
    /// Millimetre (the internal unit).
    #[default]
    Mm,
    /// Centimetre.
    Cm,
    /// Metre.
    M,
    /// Inch (25.4 mm).
    In,
}

impl Unit {
    /// How many millimetres one unit is.
    pub fn to_mm(self) -> f64 {
        match self {
            Unit::Mm => 1.0,
            Unit::Cm => 10.0,
            Unit::M => 1000.0,
            Unit::In => 25.4,
        }
    }

    /// The name accepted by [`FromStr`] (`mm`, `cm`, `m`, `in`).
    pub fn as_str(self) -> &'static str {
        match self {
            Unit::Mm => "mm",
            Unit::Cm => "cm",
            Unit::M => "m",
            Unit::In => "in",
        }
    }
}

impl fmt::Display for Unit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A unit name that is not one of `mm`, `cm`, `m`, `in`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown unit {0:?} (expected mm, cm, m or in)")]
pub struct ParseUnitError(pub String);

impl FromStr for Unit {
    type Err = ParseUnitError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "mm" => Ok(Unit::Mm),
            "cm" => Ok(Unit::Cm),
            "m" => Ok(Unit::M),
            "in" => Ok(Unit::In),
            _ => Err(ParseUnitError(s.to_owned())),
        }
    }
}

/// The file format of a mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MeshFormat {
    /// Wavefront OBJ (`v` and `f` statements).
    Obj,
    /// Object File Format (`OFF` header, counts, vertices, faces).
    Off,
    /// STL, ASCII or binary (told apart by content).
    Stl,
    /// Stanford PLY, ASCII or binary (little or big endian): `vertex` elements with `x`,
    /// `y`, `z` of any numeric type, `face` elements with a `vertex_indices` (or
    /// `vertex_index`) list of any integer type.
    Ply,
}

impl MeshFormat {
    /// The format named by the file extension (case-insensitive).
    ///
    /// ```
    /// use pingrip_geometry::mesh::MeshFormat;
    /// assert_eq!(MeshFormat::from_path("a/B.STL".as_ref()).unwrap(), MeshFormat::Stl);
    /// ```
    pub fn from_path(path: &Path) -> Result<Self, MeshError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("obj") => Ok(MeshFormat::Obj),
            Some("off") => Ok(MeshFormat::Off),
            Some("stl") => Ok(MeshFormat::Stl),
            Some("ply") => Ok(MeshFormat::Ply),
            _ => Err(MeshError::new(
                MeshErrorKind::UnsupportedFormat,
                &path.display().to_string(),
                None,
                "unsupported file extension (expected .obj, .off, .ply or .stl)",
            )),
        }
    }
}

/// How to read a mesh.
///
/// The default repairs what CAD exports commonly get slightly wrong (see [`Self::strict`]);
/// build with `..LoadOptions::default()` so that new fields keep their defaults.
///
/// ```
/// use pingrip_geometry::mesh::LoadOptions;
/// let opts = LoadOptions { weld_mm: Some(1e-3), weld_tolerance: 0.5, ..LoadOptions::default() };
/// assert_eq!(opts.weld_length(1000.0), 1e-3);
/// assert_eq!(LoadOptions::default().weld_length(1000.0), 1e-3);
/// assert_eq!(LoadOptions { strict: true, ..opts }.weld_length(1000.0), 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadOptions {
    /// Unit of the file's coordinates; everything is converted to mm.
    pub unit: Unit,
    /// Coplanarity tolerance, relative to the bounding-box diagonal: adjacent triangles
    /// merge into one planar face when they face the same way and every vertex lies within
    /// `coplanar_tolerance × diagonal` of the face's plane (which bounds the angle between
    /// their normals). The same length is the threshold for zero-area (sliver) faces,
    /// touching or crossing triangles, collinear boundary vertices and points on a hull
    /// facet. A negative or non-finite value is taken as 0.
    pub coplanar_tolerance: f64,
    /// Weld tolerance, relative to the bounding-box diagonal: vertices closer than
    /// `weld_tolerance × diagonal` are merged into one (the first in file order) before
    /// the topology is checked. Ignored when [`Self::weld_mm`] is set or under
    /// [`Self::strict`]. A negative or non-finite value is taken as 0 (merge only equal
    /// positions). Default 1e-6.
    pub weld_tolerance: f64,
    /// Weld tolerance as an absolute length in mm (after unit conversion); overrides
    /// [`Self::weld_tolerance`]. Default `None`.
    pub weld_mm: Option<f64>,
    /// Today's exact checks, no repair: only vertices at equal positions are merged, a
    /// zero-area face is refused, and triangles that touch without sharing a vertex are
    /// refused. When false (the default) vertices are welded, zero-area slivers removed
    /// where the surface stays closed, and only triangles that cross are refused.
    pub strict: bool,
}

impl LoadOptions {
    /// The weld length in mm for a part whose bounding-box diagonal is `diagonal` mm (0
    /// under [`Self::strict`]).
    pub fn weld_length(&self, diagonal: f64) -> f64 {
        let length = match self.weld_mm {
            _ if self.strict => 0.0,
            Some(mm) => mm,
            None => self.weld_tolerance * diagonal,
        };
        if length.is_finite() {
            length.max(0.0)
        } else {
            0.0
        }
    }
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions {
            unit: Unit::Mm,
            coplanar_tolerance: 1e-6,
            weld_tolerance: 1e-6,
            weld_mm: None,
            strict: false,
        }
    }
}
