//! PLY, ASCII and binary (little and big endian), read with the `ply-rs-bw` crate: the
//! `vertex` element's `x`, `y`, `z` (any numeric type) and the `face` element's
//! `vertex_indices` or `vertex_index` list (any integer type); other elements and
//! properties are ignored. Vertices are numbered from 0, as the file's faces refer to
//! them. In an ASCII file every element is one line, so errors name the line; in a binary
//! one they name the element.

use ply_rs_bw::parser::{ParseError, Parser, Reader};
use ply_rs_bw::ply::{DefaultElement, ElementDef, Encoding, Header, Property};

use super::error::{MeshError, MeshErrorKind};
use super::raw::{Origin, RawMesh};

/// Reads a PLY file.
pub(crate) fn parse_ply(file: &str, bytes: &[u8]) -> Result<RawMesh, MeshError> {
    let parser = Parser::<DefaultElement>::new();
    let mut reader = Reader::new(bytes);
    let header = parser
        .read_header(&mut reader)
        .map_err(|e| crate_error(file, &e, true))?;
    let ascii = matches!(header.encoding, Encoding::Ascii);
    // The line of the first payload element (the one after `end_header`).
    let first_line = reader.line();
    let mut payload = parser
        .read_payload(&mut reader, &header)
        .map_err(|e| crate_error(file, &e, ascii))?;
    let lines = Lines {
        file,
        header: &header,
        first_line,
        ascii,
    };

    let vertex_def = header.elements.get("vertex").ok_or_else(|| {
        MeshError::new(
            MeshErrorKind::Parse,
            file,
            None,
            "the header declares no \"vertex\" element",
        )
    })?;
    for axis in ["x", "y", "z"] {
        if !vertex_def.properties.contains_key(axis) {
            return Err(lines.error("vertex", None, format!("no property {axis:?}")));
        }
    }
    let mut mesh = RawMesh::new(Some(0));
    for (k, vertex) in payload
        .shift_remove("vertex")
        .unwrap_or_default()
        .iter()
        .enumerate()
    {
        let mut p = [0.0; 3];
        for (c, axis) in p.iter_mut().zip(["x", "y", "z"]) {
            *c = vertex.get(axis).and_then(scalar).ok_or_else(|| {
                lines.error(
                    "vertex",
                    Some(k),
                    format!("property {axis:?} is not a number"),
                )
            })?;
        }
        mesh.push_vertex(file, lines.line("vertex", k), &format!("vertex {k}"), p)?;
    }

    let Some(face_def) = header.elements.get("face") else {
        return Ok(mesh);
    };
    let list = ["vertex_indices", "vertex_index"]
        .into_iter()
        .find(|name| face_def.properties.contains_key(*name))
        .ok_or_else(|| lines.error("face", None, "no property \"vertex_indices\""))?;
    let count = mesh.vertices.len();
    for (k, face) in payload
        .shift_remove("face")
        .unwrap_or_default()
        .iter()
        .enumerate()
    {
        let indices = face.get(list).and_then(integer_list).ok_or_else(|| {
            lines.error("face", Some(k), format!("{list} is not a list of integers"))
        })?;
        if indices.len() < 3 {
            return Err(lines.error(
                "face",
                Some(k),
                format!("{} vertices, expected at least 3", indices.len()),
            ));
        }
        let mut polygon = Vec::with_capacity(indices.len());
        for v in indices {
            match usize::try_from(v) {
                Ok(v) if v < count => polygon.push(v),
                _ => {
                    return Err(lines.error(
                        "face",
                        Some(k),
                        format!("vertex index {v} out of range ({count} vertices)"),
                    ));
                }
            }
        }
        mesh.polygons.push(polygon);
        mesh.origins.push(Origin {
            line: lines.line("face", k),
            face: k + 1,
        });
    }
    Ok(mesh)
}

/// Where the elements of a file are, for messages.
#[derive(Debug)]
struct Lines<'a> {
    file: &'a str,
    header: &'a Header,
    first_line: usize,
    ascii: bool,
}

impl Lines<'_> {
    /// The line of element `k` of `element` (ASCII only: one element a line, in the
    /// order of the header).
    fn line(&self, element: &str, k: usize) -> Option<usize> {
        if !self.ascii {
            return None;
        }
        let before: usize = self
            .header
            .elements
            .values()
            .take_while(|def: &&ElementDef| def.name != element)
            .map(|def| def.count)
            .sum();
        Some(self.first_line + before + k)
    }

    /// A parse error about element `k` of `element` (or the element as a whole).
    fn error(&self, element: &str, k: Option<usize>, what: impl AsRef<str>) -> MeshError {
        let (line, message) = match k {
            Some(k) => (
                self.line(element, k),
                format!(
                    "{element} {}: {}",
                    k + usize::from(element == "face"),
                    what.as_ref()
                ),
            ),
            None => (None, format!("the {element} element has {}", what.as_ref())),
        };
        MeshError::new(MeshErrorKind::Parse, self.file, line, message)
    }
}

/// An error of the PLY crate as a parse error; its line is kept when `with_line`.
fn crate_error(file: &str, e: &ParseError, with_line: bool) -> MeshError {
    let text = e.to_string();
    let text = match e.line() {
        Some(line) => text
            .strip_prefix(&format!("Line {line}: "))
            .unwrap_or(&text)
            .to_owned(),
        None => text,
    };
    // The crate adds the offending line on indented lines of its own.
    let text = text.replace("\n\t", "; ").replace('\n', " ");
    let line = if with_line { e.line() } else { None };
    MeshError::new(MeshErrorKind::Parse, file, line, format!("bad PLY: {text}"))
}

/// A scalar property as a real number.
fn scalar(p: &Property) -> Option<f64> {
    Some(match *p {
        Property::Char(v) => v.into(),
        Property::UChar(v) => v.into(),
        Property::Short(v) => v.into(),
        Property::UShort(v) => v.into(),
        Property::Int(v) => v.into(),
        Property::UInt(v) => v.into(),
        Property::Float(v) => v.into(),
        Property::Double(v) => v,
        _ => return None,
    })
}

/// A list property of integers.
fn integer_list(p: &Property) -> Option<Vec<i64>> {
    fn all<T: Copy + Into<i64>>(v: &[T]) -> Vec<i64> {
        v.iter().map(|&x| x.into()).collect()
    }
    Some(match p {
        Property::ListChar(v) => all(v),
        Property::ListUChar(v) => all(v),
        Property::ListShort(v) => all(v),
        Property::ListUShort(v) => all(v),
        Property::ListInt(v) => all(v),
        Property::ListUInt(v) => all(v),
        _ => return None,
    })
}
