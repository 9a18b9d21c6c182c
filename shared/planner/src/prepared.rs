//! A part prepared for one gripper: every bottom support with its frame, support polygon
//! and the grown pin faces, in grid units.

use crate::clearance::PartTriangles;
use crate::frame::BottomFrame;
use crate::gripper::Gripper;
use nalgebra::Vector3;
use pingrip_geometry::polygon::{ConvexPolygon, Edges};
use pingrip_geometry::{Part, SupportKind};

/// Smallest w-component of an outward face normal for the face to take a pin. A face
/// closer to vertical than this is vertical: on a CAD export a wall perpendicular to a
/// bottom comes out tilted by float32 noise (1e-8), and its projection on the support
/// plane is then a sliver too thin for the in-face test (a contact 0.7 mm off the face
/// passed it). A pin pressing such a face pushes sideways only and holds nothing.
pub const PIN_FACE_MIN_NW: f64 = 1e-6;

/// A face that can take a pin, in the object frame of one bottom, grown by the pin radius.
#[derive(Debug, Clone)]
pub struct PinFace {
    /// Index into `Part::faces`.
    pub face: usize,
    /// Gradient of the grown plane `w = a·u + b·v + c`.
    pub a: f64,
    /// See `a`.
    pub b: f64,
    /// Height of the grown plane at the origin.
    pub c: f64,
    /// `sqrt(1 + a² + b²)`.
    pub l: f64,
    /// Inward unit normal `(a, b, −1)/l`.
    pub n: Vector3<f64>,
    /// The grown face projected on the (u, v) plane, counter-clockwise.
    pub polygon: ConvexPolygon,
    /// Its edges, for the strict in-face test.
    pub edges: Edges,
}

impl PinFace {
    /// Height of the grown plane at `(u, v)`.
    pub fn w_at(&self, u: f64, v: f64) -> f64 {
        self.a * u + self.b * v + self.c
    }
}

/// One bottom support (a convex-hull facet) with what the planner needs about it.
#[derive(Debug, Clone)]
pub struct Bottom {
    /// Index into `Part::hull`.
    pub hull_facet: usize,
    /// Face, edge-and-vertex or three-vertex contact.
    pub kind: SupportKind,
    /// Outward unit normal in the mesh frame.
    pub normal: Vector3<f64>,
    /// Mesh ↔ object frame.
    pub frame: BottomFrame,
    /// The support polygon (the facet) in the (u, v) plane, counter-clockwise.
    pub support: ConvexPolygon,
    /// Its edges, for the centre-of-pressure test.
    pub support_edges: Edges,
    /// Faces that can take a pin, in increasing face index.
    pub pin_faces: Vec<PinFace>,
    /// Highest vertex above the support plane (grid units).
    pub top: f64,
}

/// One face quadruple: a bottom and three of its pin faces (indices into
/// `Bottom::pin_faces`, increasing).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Quadruple {
    /// Bottom index.
    pub bottom: u32,
    /// Pin-face indices within the bottom.
    pub faces: [u32; 3],
}

/// A part prepared for a gripper (its radius and pitch): independent of K and H. Its
/// size grows with bottoms × faces, never with face triples.
#[derive(Debug, Clone)]
pub struct PreparedPart {
    /// Every bottom support, in hull-facet order.
    pub bottoms: Vec<Bottom>,
    /// Pin radius in grid units.
    pub rho: f64,
    /// True when every face lies on the convex hull (pin shafts then never hit the part).
    pub convex: bool,
    /// The part's triangles in the mesh frame (for the physical checks).
    pub triangles: PartTriangles,
}

impl PreparedPart {
    /// Prepares `part` for pins of `gripper` (pitch and pin radius are used).
    ///
    /// ```
    /// use pingrip_planner::{Gripper, PreparedPart};
    /// use pingrip_geometry::mesh::{LoadOptions, load_part};
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../deploy/parts/tetrahedron.obj");
    /// let part = load_part(path.as_ref(), &LoadOptions::default()).unwrap();
    /// let gripper = Gripper { grid: 4, ..Gripper::default() };
    /// let prep = PreparedPart::new(&part, &gripper);
    /// // A tetrahedron rests on each of its four faces.
    /// assert_eq!(prep.bottoms.len(), 4);
    /// ```
    pub fn new(part: &Part, gripper: &Gripper) -> Self {
        let rho = gripper.rho();
        let bottoms = part
            .hull
            .iter()
            .enumerate()
            .map(|(i, facet)| prepare_bottom(part, i, rho, gripper.pitch, facet))
            .collect();
        PreparedPart {
            bottoms,
            rho,
            convex: part_is_convex(part),
            triangles: PartTriangles::new(part),
        }
    }

    /// The bottom and pin faces of quadruple `q`.
    pub fn faces(&self, q: Quadruple) -> (&Bottom, [&PinFace; 3]) {
        let bottom = &self.bottoms[q.bottom as usize];
        (bottom, q.faces.map(|f| &bottom.pin_faces[f as usize]))
    }

    /// Bytes the prepared part holds, roughly (for the enumeration's memory budget).
    pub fn approx_bytes(&self) -> u64 {
        let poly = |p: &ConvexPolygon| p.pts.len() * 16 + 24;
        self.bottoms
            .iter()
            .map(|b| {
                let faces: usize = b
                    .pin_faces
                    .iter()
                    .map(|f| std::mem::size_of::<PinFace>() + 2 * poly(&f.polygon))
                    .sum();
                faces + std::mem::size_of::<Bottom>()
            })
            .sum::<usize>() as u64
            + self.triangles.approx_bytes() as u64
    }
}

fn part_is_convex(part: &Part) -> bool {
    part.faces.iter().all(|f| {
        let p0 = part.vertices[f.vertices[0]];
        part.vertices
            .iter()
            .all(|v| (v - p0).dot(&f.normal) <= 1e-9 * (1.0 + (v - p0).norm()))
    })
}

fn prepare_bottom(
    part: &Part,
    index: usize,
    rho: f64,
    pitch: f64,
    facet: &pingrip_geometry::HullFacet,
) -> Bottom {
    let frame = BottomFrame::new(facet.normal, part.vertices[facet.vertices[0]], pitch);
    let uv: Vec<[f64; 2]> = facet
        .vertices
        .iter()
        .map(|&v| {
            let p = frame.to_object(&part.vertices[v]);
            [p.x, p.y]
        })
        .collect();
    let support = ConvexPolygon::hull_of(&uv);
    let mut pin_faces = Vec::new();
    for (fi, face) in part.faces.iter().enumerate() {
        let nout = frame.dir_to_object(&face.normal);
        if nout.z <= PIN_FACE_MIN_NW {
            continue;
        }
        let a = -nout.x / nout.z;
        let b = -nout.y / nout.z;
        let l = (1.0 + a * a + b * b).sqrt();
        let p0 = frame.to_object(&part.vertices[face.vertices[0]]);
        let c = p0.z - a * p0.x - b * p0.y + rho * l;
        let shift = [rho * nout.x, rho * nout.y];
        let pts: Vec<[f64; 2]> = face
            .vertices
            .iter()
            .map(|&v| {
                let p = frame.to_object(&part.vertices[v]);
                [p.x + shift[0], p.y + shift[1]]
            })
            .collect();
        let polygon = ConvexPolygon::hull_of(&pts);
        pin_faces.push(PinFace {
            face: fi,
            a,
            b,
            c,
            l,
            n: Vector3::new(a, b, -1.0) / l,
            edges: Edges::of(&polygon),
            polygon,
        });
    }
    let top = part
        .vertices
        .iter()
        .map(|v| frame.to_object(v).z)
        .fold(0.0, f64::max);
    Bottom {
        hull_facet: index,
        kind: facet.kind,
        normal: facet.normal,
        frame,
        support_edges: Edges::of(&support),
        support,
        pin_faces,
        top,
    }
}
