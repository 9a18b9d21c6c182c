//! STL, ASCII and binary. A file whose size is 84 + 50 × (its record count) is binary
//! unless it starts with `solid` and parses as ASCII; every facet is a polygon of its own
//! vertices (shared positions are merged later).

use super::error::MeshError;
use super::error::MeshErrorKind;
use super::raw::{Origin, RawMesh};
use super::text::{parse_error, parse_point, strip_comment};

/// Reads an STL file, telling ASCII from binary by content.
pub(crate) fn parse_stl(file: &str, bytes: &[u8]) -> Result<RawMesh, MeshError> {
    let binary_size = binary_record_count(bytes).map(|n| 84 + 50 * n as u64);
    let is_binary_size = binary_size == Some(bytes.len() as u64);
    let starts_solid = bytes
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .is_some_and(|start| bytes[start..].starts_with(b"solid"));
    if starts_solid {
        let ascii = parse_stl_ascii(file, &String::from_utf8_lossy(bytes));
        match ascii {
            Ok(mesh) if !mesh.polygons.is_empty() || !is_binary_size => Ok(mesh),
            Err(e) if !is_binary_size => Err(e),
            // A binary header may start with "solid" too.
            _ => parse_stl_binary(file, bytes),
        }
    } else if is_binary_size {
        parse_stl_binary(file, bytes)
    } else {
        let expected = match binary_size {
            Some(n) => format!("84 + 50 × {} = {n}", (n - 84) / 50),
            None => "at least 84".to_owned(),
        };
        Err(MeshError::new(
            MeshErrorKind::Parse,
            file,
            None,
            format!(
                "not an ASCII STL (does not start with \"solid\") and not a binary STL \
                 (size {} bytes, expected {expected})",
                bytes.len()
            ),
        ))
    }
}

/// The record count in a binary STL header, if the file is long enough to have one.
fn binary_record_count(bytes: &[u8]) -> Option<u32> {
    let count = bytes.get(80..84)?;
    Some(u32::from_le_bytes([count[0], count[1], count[2], count[3]]))
}

/// Binary STL: 80-byte header, u32 count, 50-byte records (normal, 3 vertices, attribute).
fn parse_stl_binary(file: &str, bytes: &[u8]) -> Result<RawMesh, MeshError> {
    let mut mesh = RawMesh::new(None);
    for (f, record) in bytes[84..].chunks_exact(50).enumerate() {
        let face = f + 1;
        let real = |k: usize| {
            let b = &record[12 + 4 * k..16 + 4 * k];
            f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        };
        let first = mesh.vertices.len();
        for corner in 0..3 {
            let p = [real(3 * corner), real(3 * corner + 1), real(3 * corner + 2)];
            mesh.push_vertex(file, None, &format!("facet {face}"), p)?;
        }
        mesh.polygons.push(vec![first, first + 1, first + 2]);
        mesh.origins.push(Origin { line: None, face });
    }
    Ok(mesh)
}

/// ASCII STL: `solid`, facets of `facet normal`, `outer loop`, `vertex` lines, `endloop`,
/// `endfacet`, then `endsolid` (keywords in any case). Several solids in one file are read
/// as one mesh.
fn parse_stl_ascii(file: &str, text: &str) -> Result<RawMesh, MeshError> {
    let mut mesh = RawMesh::new(None);
    // The facet being read: its line and the indices of its vertices so far.
    let mut facet: Option<(usize, Vec<usize>)> = None;
    let mut last_line = 0;
    for (i, raw_line) in text.lines().enumerate() {
        let line = i + 1;
        let fields: Vec<&str> = strip_comment(raw_line).split_whitespace().collect();
        let Some((&keyword, args)) = fields.split_first() else {
            continue;
        };
        last_line = line;
        match (keyword.to_ascii_lowercase().as_str(), facet.as_mut()) {
            ("solid" | "endsolid", None) => {}
            ("facet", None) => facet = Some((line, Vec::new())),
            ("outer" | "endloop", Some(_)) => {}
            ("vertex", Some((_, corners))) => {
                let face = mesh.polygons.len() + 1;
                let p = parse_point(file, line, "vertex", args)?;
                corners.push(mesh.vertices.len());
                mesh.push_vertex(file, Some(line), &format!("vertex of facet {face}"), p)?;
            }
            ("endfacet", Some(_)) => {
                let Some((facet_line, corners)) = facet.take() else {
                    continue;
                };
                let face = mesh.polygons.len() + 1;
                if corners.len() < 3 {
                    return Err(parse_error(
                        file,
                        facet_line,
                        format!("facet {face} has {} vertices, expected 3", corners.len()),
                    ));
                }
                mesh.polygons.push(corners);
                mesh.origins.push(Origin {
                    line: Some(facet_line),
                    face,
                });
            }
            (_, _) => {
                return Err(parse_error(file, line, format!("unexpected {keyword:?}")));
            }
        }
    }
    if let Some((facet_line, _)) = facet {
        return Err(parse_error(
            file,
            facet_line.max(last_line),
            "file ends inside a facet",
        ));
    }
    Ok(mesh)
}
