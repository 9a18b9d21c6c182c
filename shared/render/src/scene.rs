//! What a grasp picture shows, in millimetres: the top view in the plate's (X, Y) frame
//! with pin (q, r) at (q·pitch, r·pitch), the side view in (X, height above the bottom
//! plate).

use nalgebra::{Point3, Vector3};
use pingrip_geometry::Part;
use pingrip_geometry::polygon::ConvexPolygon;
use pingrip_planner::{Grasp, Gripper, PreparedPart};

/// One pin as drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PinView {
    /// Grid column and row (prototype normalised).
    pub q: i32,
    /// Grid row.
    pub r: i32,
    /// Absolute extension in steps (most clearance, as executed).
    pub h: i32,
    /// Tip centre on the plate (mm).
    pub at: [f64; 2],
    /// Height of the tip centre above the bottom plate (mm); the extra extension of the
    /// executed heights raises the top plate, not the tips.
    pub tip: f64,
    /// The contact point on the part, on the plate (mm) and its height (mm).
    pub contact: [f64; 3],
}

/// Everything a grasp picture draws.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspScene {
    /// K.
    pub grid: u32,
    /// Pin pitch (mm).
    pub pitch: f64,
    /// Pin radius (mm).
    pub pin_radius: f64,
    /// The three pins.
    pub pins: [PinView; 3],
    /// The part's outline seen from above at its pose (convex hull, counter-clockwise, mm).
    pub outline: Vec<[f64; 2]>,
    /// The part's silhouette in the side view: (X, height) hull (mm).
    pub silhouette: Vec<[f64; 2]>,
    /// The bottom's support polygon at the pose (mm).
    pub support: Vec<[f64; 2]>,
    /// The centre of pressure at the pose (mm).
    pub cop: [f64; 2],
    /// Jaw separation as executed (mm).
    pub jaw: f64,
    /// Orientation θ0 (radians) and position (mm) of the part.
    pub pose: [f64; 3],
}

impl GraspScene {
    /// The scene moved by (sq, sr) grid cells: a node of the manipulation graph.
    pub fn shifted(mut self, sq: u16, sr: u16) -> Self {
        let (dq, dr) = (i32::from(sq), i32::from(sr));
        let d = [f64::from(dq) * self.pitch, f64::from(dr) * self.pitch];
        let mv = |p: &mut [f64; 2]| {
            p[0] += d[0];
            p[1] += d[1];
        };
        for p in &mut self.pins {
            p.q += dq;
            p.r += dr;
            mv(&mut p.at);
            p.contact[0] += d[0];
            p.contact[1] += d[1];
        }
        self.outline.iter_mut().for_each(mv);
        self.support.iter_mut().for_each(mv);
        self.silhouette.iter_mut().for_each(|p| p[0] += d[0]);
        mv(&mut self.cop);
        self.pose[0] += d[0];
        self.pose[1] += d[1];
        self
    }

    /// The scene of `grasp` (one of `prep`'s, prepared from `part` for `gripper`).
    pub fn new(part: &Part, prep: &PreparedPart, gripper: &Gripper, grasp: &Grasp) -> Self {
        let bottom = &prep.bottoms[grasp.bottom as usize];
        let pitch = gripper.pitch;
        let (s, c) = grasp.theta.sin_cos();
        // Object frame (grid units) to the plate (mm): X = Rot(θ)·(u, v) + (x, y).
        let place = |u: f64, v: f64| {
            [
                (c * u - s * v + grasp.x) * pitch,
                (s * u + c * v + grasp.y) * pitch,
            ]
        };
        let lift = grasp.feasibility.height_offset;
        let pins = grasp.pins.map(|p| {
            let contact = bottom
                .frame
                .to_object(&Point3::from(Vector3::from(p.contact)));
            let at = [f64::from(p.q) * pitch, f64::from(p.r) * pitch];
            let xy = place(contact.x, contact.y);
            PinView {
                q: p.q,
                r: p.r,
                h: p.h + lift,
                at,
                tip: p.centre[2] * pitch,
                contact: [xy[0], xy[1], contact.z * pitch],
            }
        });
        let lifted = f64::from(lift) * gripper.step();
        let verts: Vec<Vector3<f64>> = part
            .vertices
            .iter()
            .map(|v| bottom.frame.to_object(v))
            .collect();
        let top: Vec<[f64; 2]> = verts.iter().map(|p| place(p.x, p.y)).collect();
        let side: Vec<[f64; 2]> = verts
            .iter()
            .map(|p| [place(p.x, p.y)[0], p.z * pitch])
            .collect();
        let support = bottom
            .support
            .pts
            .iter()
            .map(|p| place(p[0], p[1]))
            .collect();
        GraspScene {
            grid: gripper.grid,
            pitch,
            pin_radius: gripper.pin_radius,
            pins,
            outline: ConvexPolygon::hull_of(&top).pts,
            silhouette: ConvexPolygon::hull_of(&side).pts,
            support,
            cop: place(grasp.cop[0], grasp.cop[1]),
            jaw: (grasp.delta + lifted) * pitch,
            pose: [grasp.x * pitch, grasp.y * pitch, grasp.theta],
        }
    }
}
