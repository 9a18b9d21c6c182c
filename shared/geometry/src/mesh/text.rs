//! Small helpers shared by the text parsers: numbers with line numbers, comments.

use super::error::{MeshError, MeshErrorKind};

/// A parse error at `line` of `file`.
pub(crate) fn parse_error(file: &str, line: usize, message: impl Into<String>) -> MeshError {
    MeshError::new(MeshErrorKind::Parse, file, Some(line), message)
}

/// The text of a line without a `#` comment.
pub(crate) fn strip_comment(line: &str) -> &str {
    line.split('#').next().unwrap_or("")
}

/// A real number field.
pub(crate) fn parse_real(file: &str, line: usize, token: &str) -> Result<f64, MeshError> {
    token
        .parse::<f64>()
        .map_err(|_| parse_error(file, line, format!("bad number {token:?}")))
}

/// Three real numbers, the fields `fields[0..3]`; `what` names the statement.
pub(crate) fn parse_point(
    file: &str,
    line: usize,
    what: &str,
    fields: &[&str],
) -> Result<[f64; 3], MeshError> {
    if fields.len() < 3 {
        return Err(parse_error(
            file,
            line,
            format!("{what} has {} coordinates, expected 3", fields.len()),
        ));
    }
    Ok([
        parse_real(file, line, fields[0])?,
        parse_real(file, line, fields[1])?,
        parse_real(file, line, fields[2])?,
    ])
}

/// A non-negative integer field (count or index).
pub(crate) fn parse_count(file: &str, line: usize, token: &str) -> Result<usize, MeshError> {
    token
        .parse::<usize>()
        .map_err(|_| parse_error(file, line, format!("bad non-negative integer {token:?}")))
}
