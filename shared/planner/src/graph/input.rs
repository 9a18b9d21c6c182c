//! What the graph build reads of a grasp: its bottom, its pins' cells and faces, μ and
//! its pose. The build is generic over it, so a caller whose grasps are held in another
//! form (graph-build: wire records still in shared memory) builds from them in place,
//! without converting each into a [`Grasp`] first.

use crate::grasp::Grasp;

/// A pin as the build sees it: grid cell (q, r), extension h in steps (all prototype
/// normalised) and the part face it touches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PinCell {
    /// Grid column.
    pub q: i32,
    /// Grid row.
    pub r: i32,
    /// Extension in steps.
    pub h: i32,
    /// Part face.
    pub face: u32,
}

/// The fields of a grasp the graph build reads (see [`Grasp`] for their meaning). An
/// implementation must return exactly what the grasp's [`Grasp`] form holds: the build
/// then gives the same graph, bit for bit.
pub trait GraphGrasp: Sync {
    /// Index of the bottom support.
    fn bottom(&self) -> u32;
    /// The three pins, in increasing face index.
    fn cells(&self) -> [PinCell; 3];
    /// μ of the face triple.
    fn mu(&self) -> [f64; 3];
    /// Orientation θ0 (radians).
    fn theta(&self) -> f64;
    /// Position x (grid units).
    fn x(&self) -> f64;
    /// Position y (grid units).
    fn y(&self) -> f64;
    /// Jaw separation δ0 (grid units).
    fn delta(&self) -> f64;

    /// Width and height of the prototype's bounding box in grid steps.
    fn extent(&self) -> (i32, i32) {
        let c = self.cells();
        let w = c.iter().map(|p| p.q).max().unwrap_or(0);
        let h = c.iter().map(|p| p.r).max().unwrap_or(0);
        (w, h)
    }

    /// The prototype: the normalised pin positions with their faces.
    fn prototype(&self) -> [(i32, i32, u32); 3] {
        self.cells().map(|p| (p.q, p.r, p.face))
    }
}

impl GraphGrasp for Grasp {
    fn bottom(&self) -> u32 {
        self.bottom
    }
    fn cells(&self) -> [PinCell; 3] {
        self.pins.map(|p| PinCell {
            q: p.q,
            r: p.r,
            h: p.h,
            face: p.face,
        })
    }
    fn mu(&self) -> [f64; 3] {
        self.mu
    }
    fn theta(&self) -> f64 {
        self.theta
    }
    fn x(&self) -> f64 {
        self.x
    }
    fn y(&self) -> f64 {
        self.y
    }
    fn delta(&self) -> f64 {
        self.delta
    }
}

impl<G: GraphGrasp> GraphGrasp for &G {
    fn bottom(&self) -> u32 {
        (**self).bottom()
    }
    fn cells(&self) -> [PinCell; 3] {
        (**self).cells()
    }
    fn mu(&self) -> [f64; 3] {
        (**self).mu()
    }
    fn theta(&self) -> f64 {
        (**self).theta()
    }
    fn x(&self) -> f64 {
        (**self).x()
    }
    fn y(&self) -> f64 {
        (**self).y()
    }
    fn delta(&self) -> f64 {
        (**self).delta()
    }
}
