//! The contact segments E_i(δ, θ) ⊂ L_i(δ, θ) of section 3.1.2, as chains in the (η, δ)
//! plane.
//!
//! The point of L_i with parameter η is the object-frame point
//! (u, v) = (d_i δ − e_i)(cos α_i, sin α_i) − η(−sin α_i, cos α_i), independent of θ. The
//! map (η, δ) ↦ (u, v) is affine with inverse η = u sin α_i − v cos α_i,
//! δ = a_i u + b_i v + c_i + h_i and Jacobian determinant |(a_i, b_i)| > 0, so the face
//! polygon maps to a convex polygon P_i of the (η, δ) plane with the same orientation, and
//! E_i(δ, θ) is the set of η with (η, δ) ∈ P_i: an interval [η'(δ), η''(δ)]. Splitting the
//! boundary of P_i at its lowest and highest vertices gives the lower chain η' (convex in
//! δ) and the upper chain η'' (concave), each a list of affine pieces η = f δ + g.

use serde::{Deserialize, Serialize};

use super::input::PinFace;
use super::line::PinLine;

/// Which chain of a face: the segment is [η'(δ), η''(δ)].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ChainSide {
    /// η'(δ), the smaller endpoint.
    Lower,
    /// η''(δ), the larger endpoint.
    Upper,
}

/// One affine piece η = f·δ + g of a chain, on [δ_a, δ_b] with δ_a < δ_b.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChainPiece {
    /// Lower end of the δ interval.
    pub delta_a: f64,
    /// Upper end of the δ interval.
    pub delta_b: f64,
    /// η at δ_a (the polygon vertex, exact).
    pub eta_a: f64,
    /// η at δ_b (the polygon vertex, exact).
    pub eta_b: f64,
    /// Slope dη/dδ.
    pub f: f64,
    /// Intercept: η = f·δ + g.
    pub g: f64,
}

impl ChainPiece {
    fn new(lo: [f64; 2], hi: [f64; 2]) -> ChainPiece {
        let f = (hi[0] - lo[0]) / (hi[1] - lo[1]);
        ChainPiece {
            delta_a: lo[1],
            delta_b: hi[1],
            eta_a: lo[0],
            eta_b: hi[0],
            f,
            g: lo[0] - f * lo[1],
        }
    }

    /// η on this piece at δ, interpolated from the end vertices (exact at the ends).
    pub fn eta(&self, delta: f64) -> f64 {
        let t = (delta - self.delta_a) / (self.delta_b - self.delta_a);
        self.eta_a + t * (self.eta_b - self.eta_a)
    }

    /// Whether δ lies in the closed interval [δ_a, δ_b].
    pub fn covers(&self, delta: f64) -> bool {
        self.delta_a <= delta && delta <= self.delta_b
    }
}

/// The pieces of one chain, inline up to two (a triangle's chains have one or two):
/// a region allocates nothing for its chains.
pub type Chain = smallvec::SmallVec<[ChainPiece; 2]>;

/// The two chains of one face: E_i(δ, θ) = {η : η'(δ) ≤ η ≤ η''(δ)} for
/// δ ∈ [`delta_min`](Self::delta_min), [`delta_max`](Self::delta_max), empty outside.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FaceChains {
    /// Pieces of η'(δ), increasing δ.
    pub lower: Chain,
    /// Pieces of η''(δ), increasing δ.
    pub upper: Chain,
    /// The lowest δ at which the pin touches the face.
    pub delta_min: f64,
    /// The highest δ at which the pin touches the face.
    pub delta_max: f64,
}

impl FaceChains {
    /// The chains of `face` for the pin with constants `line`. A horizontal face or a
    /// polygon with fewer than three vertices gives empty chains (δ range empty).
    pub fn new(face: &PinFace, line: &PinLine) -> FaceChains {
        let n = face.polygon.len();
        if line.horizontal || n < 3 {
            return FaceChains {
                lower: Chain::new(),
                upper: Chain::new(),
                delta_min: f64::INFINITY,
                delta_max: f64::NEG_INFINITY,
            };
        }
        let pts: smallvec::SmallVec<[[f64; 2]; 8]> =
            face.polygon.iter().map(|&p| line.eta_delta(p)).collect();
        let (mut kmin, mut kmax) = (0, 0);
        for (k, p) in pts.iter().enumerate() {
            if p[1] < pts[kmin][1] {
                kmin = k;
            }
            if p[1] > pts[kmax][1] {
                kmax = k;
            }
        }
        let walk = |step: usize| {
            let mut pieces = Chain::new();
            let mut k = kmin;
            while k != kmax {
                let next = (k + step) % n;
                if pts[next][1] > pts[k][1] {
                    pieces.push(ChainPiece::new(pts[k], pts[next]));
                }
                k = next;
            }
            pieces
        };
        let forward = walk(1);
        let backward = walk(n - 1);
        // The map keeps the orientation, so for a counter-clockwise P_i the forward walk
        // from the lowest vertex runs along the right (larger η) side.
        let area2: f64 = (0..n)
            .map(|k| {
                let a = pts[k];
                let b = pts[(k + 1) % n];
                a[0] * b[1] - a[1] * b[0]
            })
            .sum();
        let (lower, upper) = if area2 >= 0.0 {
            (backward, forward)
        } else {
            (forward, backward)
        };
        FaceChains {
            lower,
            upper,
            delta_min: pts[kmin][1],
            delta_max: pts[kmax][1],
        }
    }

    /// The pieces of one chain.
    pub fn chain(&self, side: ChainSide) -> &[ChainPiece] {
        match side {
            ChainSide::Lower => &self.lower,
            ChainSide::Upper => &self.upper,
        }
    }

    /// [η'(δ), η''(δ)], or `None` when the pin cannot touch the face at δ.
    pub fn eta_range(&self, delta: f64) -> Option<[f64; 2]> {
        let at = |pieces: &[ChainPiece]| {
            pieces
                .iter()
                .find(|p| p.covers(delta))
                .map(|p| p.eta(delta))
        };
        Some([at(&self.lower)?, at(&self.upper)?])
    }
}
