//! Wavefront OBJ: `v` and `f` statements; everything else that OBJ files commonly hold
//! (normals, texture coordinates, groups, materials) is ignored.

use super::error::MeshError;
use super::raw::{Origin, RawMesh};
use super::text::{parse_error, parse_point, strip_comment};

/// Statements read and ignored.
const IGNORED: &[&str] = &[
    "vn",
    "vt",
    "vp",
    "g",
    "o",
    "s",
    "usemtl",
    "mtllib",
    "l",
    "p",
    "cstype",
    "deg",
    "bmat",
    "step",
    "curv",
    "curv2",
    "surf",
    "parm",
    "trim",
    "hole",
    "scrv",
    "sp",
    "end",
    "con",
    "mg",
    "bevel",
    "c_interp",
    "d_interp",
    "lod",
    "shadow_obj",
    "trace_obj",
    "ctech",
    "stech",
];

/// Reads OBJ text. Vertex indices are 1-based, negative ones count back from the last
/// vertex defined so far; `v/vt/vn`, `v//vn` and `v/vt` references are accepted.
pub(crate) fn parse_obj(file: &str, text: &str) -> Result<RawMesh, MeshError> {
    let mut mesh = RawMesh::new(Some(1));
    for (i, raw_line) in text.lines().enumerate() {
        let line = i + 1;
        let fields: Vec<&str> = strip_comment(raw_line).split_whitespace().collect();
        let Some((&keyword, args)) = fields.split_first() else {
            continue;
        };
        match keyword {
            "v" => {
                if !(3..=7).contains(&args.len()) {
                    return Err(parse_error(
                        file,
                        line,
                        format!("vertex has {} fields, expected 3 (or 4 with w)", args.len()),
                    ));
                }
                let p = parse_point(file, line, "vertex", args)?;
                let what = format!("vertex {}", mesh.vertices.len() + 1);
                mesh.push_vertex(file, Some(line), &what, p)?;
            }
            "f" => {
                let face = mesh.polygons.len() + 1;
                if args.len() < 3 {
                    return Err(parse_error(
                        file,
                        line,
                        format!(
                            "face {face} has {} vertices, expected at least 3",
                            args.len()
                        ),
                    ));
                }
                let polygon = args
                    .iter()
                    .map(|r| vertex_ref(file, line, face, r, mesh.vertices.len()))
                    .collect::<Result<Vec<_>, _>>()?;
                mesh.polygons.push(polygon);
                mesh.origins.push(Origin {
                    line: Some(line),
                    face,
                });
            }
            k if IGNORED.contains(&k) => {}
            k => {
                return Err(parse_error(file, line, format!("unknown statement {k:?}")));
            }
        }
    }
    Ok(mesh)
}

/// The 0-based vertex of a face reference `v`, `v/vt`, `v/vt/vn` or `v//vn`.
fn vertex_ref(
    file: &str,
    line: usize,
    face: usize,
    reference: &str,
    defined: usize,
) -> Result<usize, MeshError> {
    let v = reference.split('/').next().unwrap_or("");
    let index: i64 = v.parse().map_err(|_| {
        parse_error(
            file,
            line,
            format!("face {face}: bad vertex reference {reference:?}"),
        )
    })?;
    let resolved = if index > 0 {
        usize::try_from(index - 1).ok()
    } else {
        usize::try_from(defined as i64 + index).ok()
    };
    match resolved {
        Some(i) if index != 0 && i < defined => Ok(i),
        _ => Err(parse_error(
            file,
            line,
            format!(
                "face {face}: vertex index {index} out of range ({defined} vertices defined so far)"
            ),
        )),
    }
}
