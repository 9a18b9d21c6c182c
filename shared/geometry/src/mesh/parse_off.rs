//! Object File Format: `OFF`, then `vertices faces edges`, then one vertex and one face
//! per line (`k i1 .. ik`, 0-based, colours after the indices ignored). `#` comments.

use super::error::MeshError;
use super::raw::{Origin, RawMesh};
use super::text::{parse_count, parse_error, parse_point, strip_comment};

/// Reads OFF text.
pub(crate) fn parse_off(file: &str, text: &str) -> Result<RawMesh, MeshError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            (
                i + 1,
                strip_comment(l).split_whitespace().collect::<Vec<_>>(),
            )
        })
        .filter(|(_, fields)| !fields.is_empty());
    let mut last_line = 1;
    let mut next = |what: &str| {
        let item = lines.next();
        if let Some((line, _)) = &item {
            last_line = *line;
        }
        item.ok_or_else(|| {
            parse_error(
                file,
                last_line,
                format!("file ends where {what} was expected"),
            )
        })
    };

    let (line, header) = next("the OFF header")?;
    if header[0] != "OFF" {
        return Err(parse_error(
            file,
            line,
            format!("expected the header OFF, found {:?}", header[0]),
        ));
    }
    // The counts may follow the header on the same line.
    let (line, counts) = if header.len() > 1 {
        (line, header[1..].to_vec())
    } else {
        next("the counts line")?
    };
    if !(2..=3).contains(&counts.len()) {
        return Err(parse_error(
            file,
            line,
            format!("counts line has {} fields, expected 3", counts.len()),
        ));
    }
    let n_vertices = parse_count(file, line, counts[0])?;
    let n_faces = parse_count(file, line, counts[1])?;

    let mut mesh = RawMesh::new(Some(0));
    for v in 0..n_vertices {
        let (line, fields) = next(&format!("vertex {v} of {n_vertices}"))?;
        let p = parse_point(file, line, &format!("vertex {v}"), &fields)?;
        mesh.push_vertex(file, Some(line), &format!("vertex {v}"), p)?;
    }
    for f in 0..n_faces {
        let face = f + 1;
        let (line, fields) = next(&format!("face {face} of {n_faces}"))?;
        let k = parse_count(file, line, fields[0])?;
        if k < 3 {
            return Err(parse_error(
                file,
                line,
                format!("face {face} has {k} vertices, expected at least 3"),
            ));
        }
        if fields.len() < k + 1 {
            return Err(parse_error(
                file,
                line,
                format!(
                    "face {face} has {} indices, its count says {k}",
                    fields.len() - 1
                ),
            ));
        }
        let polygon = fields[1..=k]
            .iter()
            .map(|t| {
                let i = parse_count(file, line, t)?;
                if i < n_vertices {
                    Ok(i)
                } else {
                    Err(parse_error(
                        file,
                        line,
                        format!(
                            "face {face}: vertex index {i} out of range ({n_vertices} vertices)"
                        ),
                    ))
                }
            })
            .collect::<Result<Vec<_>, _>>()?;
        mesh.polygons.push(polygon);
        mesh.origins.push(Origin {
            line: Some(line),
            face,
        });
    }
    Ok(mesh)
}
