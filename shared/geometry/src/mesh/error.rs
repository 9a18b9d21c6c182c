//! The error of mesh input: which file, which line, what is wrong.

/// The failure mode of a [`MeshError`], for code that must react to it (and for tests).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MeshErrorKind {
    /// The file could not be read.
    Io,
    /// The file name has no extension this crate reads (`.obj`, `.off`, `.ply`, `.stl`).
    UnsupportedFormat,
    /// Malformed input: a bad number, a wrong field count, an unknown statement, a vertex
    /// index out of range, a truncated file.
    Parse,
    /// A coordinate is NaN or infinite.
    NonFinite,
    /// The mesh has no triangles.
    Empty,
    /// A face names one vertex twice, or has zero area (under strict loading, or where no
    /// repair removes it without breaking the surface).
    DegenerateFace,
    /// An edge is used by only one triangle: the surface is not closed (a hole or slit
    /// wider than the weld length).
    OpenSurface,
    /// An edge is used by more than two triangles, or the triangles around a vertex form
    /// more than one fan.
    NonManifold,
    /// Two triangles traverse a shared edge in the same direction.
    InconsistentOrientation,
    /// Two triangles that share no vertex cross (an edge of one passes through the
    /// other's interior), or, under strict loading, touch.
    SelfTouching,
}

/// Why a mesh could not be turned into a [`crate::Part`].
///
/// Displays as `file:line: what is wrong`, or `file: what is wrong` where no line applies
/// (binary STL, whole-mesh properties).
///
/// ```
/// use pingrip_geometry::mesh::{parse_part, LoadOptions, MeshErrorKind, MeshFormat};
/// let err = parse_part("bad.obj", b"v 0 0 0\nv 1 x 0\n", MeshFormat::Obj, &LoadOptions::default())
///     .unwrap_err();
/// assert_eq!(err.kind(), MeshErrorKind::Parse);
/// assert!(err.to_string().starts_with("bad.obj:2: "));
/// ```
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", location(.file, .line))]
pub struct MeshError {
    file: String,
    line: Option<usize>,
    kind: MeshErrorKind,
    message: String,
    #[source]
    source: Option<std::io::Error>,
}

/// A length in mm for messages: `0` or three significant decimals in scientific form.
pub(crate) fn mm(length: f64) -> String {
    if length == 0.0 {
        "0 mm".to_owned()
    } else {
        format!("{length:.3e} mm")
    }
}

fn location(file: &str, line: &Option<usize>) -> String {
    match line {
        Some(line) => format!("{file}:{line}"),
        None => file.to_owned(),
    }
}

impl MeshError {
    /// A new error about `file` (at `line` if there is one).
    pub(crate) fn new(
        kind: MeshErrorKind,
        file: &str,
        line: Option<usize>,
        message: impl Into<String>,
    ) -> Self {
        MeshError {
            file: file.to_owned(),
            line,
            kind,
            message: message.into(),
            source: None,
        }
    }

    /// A read failure of `file`.
    pub(crate) fn io(file: &str, source: std::io::Error) -> Self {
        MeshError {
            file: file.to_owned(),
            line: None,
            kind: MeshErrorKind::Io,
            message: format!("cannot read the file: {source}"),
            source: Some(source),
        }
    }

    /// The failure mode.
    pub fn kind(&self) -> MeshErrorKind {
        self.kind
    }

    /// The file (or part) name the error is about.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The 1-based line of the file, where there is one.
    pub fn line(&self) -> Option<usize> {
        self.line
    }

    /// What is wrong, without the location.
    pub fn message(&self) -> &str {
        &self.message
    }
}
