//! Nodes of the manipulation graph: every grasp shifted over the K×K plate, grouped in
//! layers (one per bottom and prototype: a layer shares one orientation θ).

use crate::grasp::Grasp;
use crate::ics::{self, Ics, IcsInput};
use crate::prepared::PreparedPart;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// A layer key: bottom and prototype.
type LayerKey = (u32, [(i32, i32, u32); 3]);

/// One node: a grasp placed on the plate by a shift of its prototype.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Node {
    /// Index of the grasp (into the graph's grasp list).
    pub grasp: u32,
    /// Shift of the prototype along q.
    pub sq: u16,
    /// Shift of the prototype along r.
    pub sr: u16,
}

/// A layer: the grasps of one bottom and prototype.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Layer {
    /// Bottom index.
    pub bottom: u32,
    /// Grasps of the layer (indices into the graph's grasp list), increasing.
    pub grasps: Vec<u32>,
}

/// The nodes of the graph and their layout.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NodeSet {
    /// Every node: grasp by grasp, and for one grasp `sr` major then `sq`.
    pub nodes: Vec<Node>,
    /// `first[g]..first[g+1]` are the nodes of grasp g.
    pub first: Vec<u32>,
    /// Layers in order of their first grasp.
    pub layers: Vec<Layer>,
    /// K, the plate the shifts were laid out on.
    pub k: u32,
}

impl NodeSet {
    /// Number of nodes [`NodeSet::new`] lays out, without laying them out.
    pub fn count(grasps: &[Grasp], k: u32) -> u64 {
        grasps
            .iter()
            .map(|g| {
                let (w, h) = g.extent();
                let (w, h) = (u64::from(w as u32), u64::from(h as u32));
                let k = u64::from(k);
                if w >= k || h >= k {
                    0
                } else {
                    (k - w) * (k - h)
                }
            })
            .sum()
    }

    /// Lays out every shift of every grasp on a K×K plate.
    pub fn new(grasps: &[Grasp], k: u32) -> Self {
        let mut nodes = Vec::new();
        let mut first = Vec::with_capacity(grasps.len() + 1);
        for (gi, g) in grasps.iter().enumerate() {
            first.push(nodes.len() as u32);
            let (w, h) = g.extent();
            let (w, h) = (w as u32, h as u32);
            if w >= k || h >= k {
                continue;
            }
            for sr in 0..k - h {
                for sq in 0..k - w {
                    nodes.push(Node {
                        grasp: gi as u32,
                        sq: sq as u16,
                        sr: sr as u16,
                    });
                }
            }
        }
        first.push(nodes.len() as u32);
        let mut keyed: Vec<(LayerKey, u32)> = grasps
            .iter()
            .enumerate()
            .map(|(i, g)| ((g.bottom, g.prototype()), i as u32))
            .collect();
        keyed.sort();
        let mut layers: Vec<Layer> = Vec::new();
        let mut last = None;
        for (key, gi) in keyed {
            if last != Some(key) {
                layers.push(Layer {
                    bottom: key.0,
                    grasps: Vec::new(),
                });
                last = Some(key);
            }
            if let Some(l) = layers.last_mut() {
                l.grasps.push(gi);
            }
        }
        layers.sort_by_key(|l| l.grasps[0]);
        NodeSet {
            nodes,
            first,
            layers,
            k,
        }
    }

    /// The node of grasp `g` at shift (sq, sr), without bounds checks beyond the
    /// layout: `first[g] + sr·(K − W) + sq`.
    pub fn at(&self, g: u32, w: u32, sq: u32, sr: u32) -> u32 {
        self.first[g as usize] + sr * (self.k - w) + sq
    }

    /// The nodes of grasp `g`.
    pub fn of_grasp(&self, g: u32) -> std::ops::Range<u32> {
        self.first[g as usize]..self.first[g as usize + 1]
    }

    /// The node of grasp `g` at shift (sq, sr), if it fits the plate.
    pub fn find(&self, g: u32, sq: u16, sr: u16) -> Option<u32> {
        self.of_grasp(g).find(|&n| {
            let node = self.nodes[n as usize];
            node.sq == sq && node.sr == sr
        })
    }
}

/// The pose of a node in the gripper frame (grid units): (x, y, θ).
pub fn node_pose(grasps: &[Grasp], node: &Node) -> [f64; 3] {
    let g = &grasps[node.grasp as usize];
    [g.x + node.sq as f64, g.y + node.sr as f64, g.theta]
}

/// The ICS input of a grasp (its pins at the prototype placement).
pub fn ics_input(prep: &PreparedPart, grasp: &Grasp, step: f64) -> IcsInput {
    let empty = || ics::PinFace {
        a: 0.0,
        b: 0.0,
        c: 0.0,
        polygon: Vec::new(),
    };
    let mut input = IcsInput {
        pins: [[0.0; 2]; 3],
        heights: [0.0; 3],
        faces: [empty(), empty(), empty()],
        mu: [0.0; 3],
        theta0: 0.0,
        x0: 0.0,
        y0: 0.0,
        delta0: 0.0,
    };
    fill_ics_input(prep, grasp, step, &mut input);
    input
}

/// [`ics_input`] written over `input`, reusing its polygon buffers.
pub fn fill_ics_input(prep: &PreparedPart, grasp: &Grasp, step: f64, input: &mut IcsInput) {
    let bottom = &prep.bottoms[grasp.bottom as usize];
    let cells = grasp.pins;
    for (face, p) in input.faces.iter_mut().zip(&cells) {
        let f = bottom
            .pin_faces
            .iter()
            .find(|f| f.face as u32 == p.face)
            .expect("a grasp's faces are pin faces of its bottom");
        (face.a, face.b, face.c) = (f.a, f.b, f.c);
        face.polygon.clear();
        face.polygon.extend_from_slice(&f.polygon.pts);
    }
    input.pins = cells.map(|p| [p.q as f64, p.r as f64]);
    input.heights = cells.map(|p| p.h as f64 * step);
    input.mu = grasp.mu;
    input.theta0 = grasp.theta;
    input.x0 = grasp.x;
    input.y0 = grasp.y;
    input.delta0 = grasp.delta;
}

/// The maximal ICS of every grasp, in parallel (each worker reuses one input buffer).
pub fn regions(prep: &PreparedPart, grasps: &[Grasp], step: f64) -> Vec<Ics> {
    grasps
        .par_iter()
        .map_init(
            || None::<IcsInput>,
            |buf, g| {
                let input = buf.get_or_insert_with(|| ics_input(prep, g, step));
                fill_ics_input(prep, g, step, input);
                ics::compute(input)
            },
        )
        .collect()
}
