//! Helpers shared by the geometry tests: writers for OFF and STL, the checks every
//! loaded part must pass, and a geometric signature of a part that does not depend on
//! vertex numbering. The parts themselves come from `pingrip_test_fixtures`.

use std::path::PathBuf;

use nalgebra::{Point3, Vector3};
use pingrip_geometry::mesh::LoadOptions;
use pingrip_geometry::{Part, SupportKind};

/// The folder of the malformed test meshes.
pub fn data_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data")
}

/// A point rounded to 1e-4 mm, for comparing geometry read from f32 and f64 files.
fn key(p: &Point3<f64>) -> [i64; 3] {
    [p.x, p.y, p.z].map(|c| (c * 1e4).round() as i64)
}

/// Faces as sorted lists of rounded corner positions, sorted.
pub fn face_signature(part: &Part) -> Vec<Vec<[i64; 3]>> {
    let mut faces: Vec<Vec<[i64; 3]>> = part
        .faces
        .iter()
        .map(|f| {
            let mut corners: Vec<_> = f.vertices.iter().map(|&v| key(&part.vertices[v])).collect();
            corners.sort();
            corners
        })
        .collect();
    faces.sort();
    faces
}

/// Hull facets as (kind, sorted rounded corners), sorted.
pub fn hull_signature(part: &Part) -> Vec<(&'static str, Vec<[i64; 3]>)> {
    let mut facets: Vec<_> = part
        .hull
        .iter()
        .map(|h| {
            let mut corners: Vec<_> = h.vertices.iter().map(|&v| key(&part.vertices[v])).collect();
            corners.sort();
            (h.kind.as_str(), corners)
        })
        .collect();
    facets.sort();
    facets
}

/// The part as OFF text (0-based indices, one polygon per convex face).
pub fn to_off(part: &Part) -> String {
    let mut s = format!(
        "OFF\n# written by the test\n{} {} 0\n",
        part.vertices.len(),
        part.faces.len()
    );
    for p in &part.vertices {
        s += &format!("{} {} {}\n", p.x, p.y, p.z);
    }
    for f in &part.faces {
        let idx: Vec<String> = f.vertices.iter().map(|v| v.to_string()).collect();
        s += &format!("{} {}\n", f.vertices.len(), idx.join(" "));
    }
    s
}

/// The part's triangles as ASCII STL text.
pub fn to_ascii_stl(part: &Part) -> String {
    let mut s = String::from("solid test\n");
    for t in &part.triangles {
        let [a, b, c] = t.map(|v| part.vertices[v]);
        let n = (b - a).cross(&(c - a)).normalize();
        s += &format!("  facet normal {} {} {}\n    outer loop\n", n.x, n.y, n.z);
        for p in [a, b, c] {
            s += &format!("      vertex {} {} {}\n", p.x, p.y, p.z);
        }
        s += "    endloop\n  endfacet\n";
    }
    s + "endsolid test\n"
}

/// Area of a planar polygon given by corners in order.
pub fn polygon_area(corners: &[Point3<f64>]) -> f64 {
    let mut sum = Vector3::zeros();
    for k in 0..corners.len() {
        sum += corners[k]
            .coords
            .cross(&corners[(k + 1) % corners.len()].coords);
    }
    sum.norm() / 2.0
}

/// Checks what every loaded part must satisfy: hull facets support all vertices, faces
/// are convex and counter-clockwise around their outward normal.
pub fn check_invariants(part: &Part) {
    // Facet planes are fitted to vertices that lie within the default tolerance of them.
    let (lo, hi) = part
        .vertices
        .iter()
        .fold((part.vertices[0], part.vertices[0]), |(lo, hi), p| {
            (lo.inf(p), hi.sup(p))
        });
    let slack = 2.0 * LoadOptions::default().coplanar_tolerance * (hi - lo).norm();
    for h in &part.hull {
        let on = part.vertices[h.vertices[0]];
        for p in &part.vertices {
            assert!(
                h.normal.dot(&(p - on)) <= slack,
                "{}: a vertex lies outside hull facet {:?}",
                part.name,
                h.vertices
            );
        }
    }
    for f in part
        .faces
        .iter()
        .map(|f| (&f.vertices, f.normal))
        .chain(part.hull.iter().map(|h| (&h.vertices, h.normal)))
    {
        let (lp, n) = f;
        assert!(lp.len() >= 3);
        for k in 0..lp.len() {
            let [a, b, c] =
                [lp[k], lp[(k + 1) % lp.len()], lp[(k + 2) % lp.len()]].map(|v| part.vertices[v]);
            assert!(
                (b - a).cross(&(c - b)).dot(&n) > 0.0,
                "{}: polygon {lp:?} is not strictly convex counter-clockwise",
                part.name
            );
        }
        assert!((n.norm() - 1.0).abs() < 1e-12);
    }
    assert_eq!(part.report.convex_faces, part.faces.len());
    // The convex faces tile the surface: their areas add up to the triangles'.
    let corners = |lp: &[usize]| lp.iter().map(|&v| part.vertices[v]).collect::<Vec<_>>();
    let faces: f64 = part
        .faces
        .iter()
        .map(|f| polygon_area(&corners(&f.vertices)))
        .sum();
    let triangles: f64 = part
        .triangles
        .iter()
        .map(|t| polygon_area(&corners(t)))
        .sum();
    assert!(
        (faces - triangles).abs() <= 1e-9 * triangles,
        "{}: faces cover {faces}, triangles {triangles}",
        part.name
    );
}

/// How many hull facets are of each kind: (face, edge-vertex, three-vertex).
pub fn kind_counts(part: &Part) -> (usize, usize, usize) {
    let count = |k| part.hull.iter().filter(|h| h.kind == k).count();
    (
        count(SupportKind::Face),
        count(SupportKind::EdgeVertex),
        count(SupportKind::ThreeVertex),
    )
}

/// The corners of every triangle of `part`.
pub fn corners(part: &Part) -> Vec<[Point3<f64>; 3]> {
    part.triangles
        .iter()
        .map(|t| t.map(|v| part.vertices[v]))
        .collect()
}

/// A small deterministic generator of numbers in [-1, 1) (no dependency on a crate).
#[derive(Debug, Clone)]
pub struct Noise(pub u64);

impl Noise {
    /// The next number in [-1, 1).
    pub fn next(&mut self) -> f64 {
        // SplitMix64.
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// Faces as sorted lists of indices into `reference.vertices` (each corner matched to the
/// reference vertex within `tol` mm), sorted: equal for two loads of one geometry whose
/// vertices moved by less than `tol`.
pub fn face_signature_near(part: &Part, reference: &Part, tol: f64) -> Vec<Vec<usize>> {
    let mut faces: Vec<Vec<usize>> = part
        .faces
        .iter()
        .map(|f| {
            let mut ids: Vec<usize> = f
                .vertices
                .iter()
                .map(|&v| {
                    let p = part.vertices[v];
                    reference
                        .vertices
                        .iter()
                        .position(|q| (p - q).norm() <= tol)
                        .unwrap_or(usize::MAX)
                })
                .collect();
            ids.sort();
            ids
        })
        .collect();
    faces.sort();
    faces
}

/// The bounding-box diagonal of the part's vertices.
pub fn diagonal(part: &Part) -> f64 {
    let (lo, hi) = part
        .vertices
        .iter()
        .fold((part.vertices[0], part.vertices[0]), |(lo, hi), p| {
            (lo.inf(p), hi.sup(p))
        });
    (hi - lo).norm()
}
