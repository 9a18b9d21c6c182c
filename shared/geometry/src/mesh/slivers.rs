//! Zero-area slivers, removed where the surface stays closed: a triangle whose height is
//! at most the length tolerance is dropped outright when the surface is closed without it,
//! else its third vertex `r` is looked at against its longest edge `p q`:
//!
//! - a needle (`r` within the tolerance of `p` or `q` along the edge): the short edge is
//!   collapsed, `r` merged into that end, and the triangles that become degenerate go;
//! - a cap (`r` between them, on the edge): the edge is flipped, which splits the
//!   neighbour across `p q` at `r` and drops the sliver.
//!
//! Each step is undone unless every edge it touches is then used exactly once in each
//! direction (or not at all), the triangles at every vertex it touches form one fan, and
//! no triangle it changes turns over; a sliver that no step removes is left for
//! [`repair_slivers`] to refuse with the message of strict loading.

use std::collections::HashMap;

use nalgebra::{Point3, Vector3};

use super::error::MeshError;
use super::plane::area_vector;
use super::raw::Origin;
use super::topology::edge;
use super::tri_mesh::TriMesh;
use super::triangulate::triangle_height;

/// How many slivers each kind of step removed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct SliverRepairs {
    /// By collapsing the short edge of a needle.
    pub collapsed: usize,
    /// By flipping the long edge of a cap.
    pub flipped: usize,
    /// Dropped outright.
    pub removed: usize,
}

/// Removes the slivers `slivers` (triangle indices of `mesh`) where it can. Fails with the
/// zero-area error of the first sliver, in file order, that is left.
pub(crate) fn repair_slivers(
    mesh: &mut TriMesh,
    slivers: &[usize],
) -> Result<SliverRepairs, MeshError> {
    let mut surgery = Surgery::new(mesh);
    let mut repairs = SliverRepairs::default();
    let mut queue: std::collections::VecDeque<usize> = slivers.iter().copied().collect();
    // Flips can make new slivers; the budget bounds a sequence that would cycle.
    let mut budget = 8 * slivers.len() + 16;
    while let Some(t) = queue.pop_front() {
        if !surgery.alive[t] || !surgery.is_sliver(t) || budget == 0 {
            continue;
        }
        budget -= 1;
        if let Some((kind, new)) = surgery.repair(t) {
            match kind {
                Step::Collapse => repairs.collapsed += 1,
                Step::Flip => repairs.flipped += 1,
                Step::Remove => repairs.removed += 1,
            }
            queue.extend(new.into_iter().filter(|&u| surgery.is_sliver(u)));
        } else {
            // Another repair may make this one possible: try again once the rest is done.
            queue.push_back(t);
        }
    }
    let left = (0..surgery.tris.len())
        .filter(|&t| surgery.alive[t] && surgery.is_sliver(t))
        .min_by_key(|&t| (surgery.origins[t].face, t));
    if let Some(t) = left {
        return Err(mesh.zero_area_error(surgery.tris[t], surgery.origins[t]));
    }
    let (triangles, origins) = surgery.live();
    mesh.triangles = triangles;
    mesh.origins = origins;
    Ok(repairs)
}

/// The kind of step that removed a sliver.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Step {
    Collapse,
    Flip,
    Remove,
}

/// A triangle to add, with the face it belongs to and the normal it must keep facing.
type NewTriangle = ([usize; 3], Origin, Vector3<f64>);

/// The triangles under repair, with the live triangles on each directed edge and at
/// each vertex.
#[derive(Debug)]
struct Surgery<'a> {
    vertices: &'a [Point3<f64>],
    tol: f64,
    tris: Vec<[usize; 3]>,
    origins: Vec<Origin>,
    alive: Vec<bool>,
    uses: HashMap<(usize, usize), Vec<usize>>,
    at_vertex: Vec<Vec<usize>>,
}

impl<'a> Surgery<'a> {
    fn new(mesh: &'a TriMesh) -> Self {
        let mut surgery = Surgery {
            vertices: &mesh.vertices,
            tol: mesh.tol.length,
            tris: Vec::new(),
            origins: Vec::new(),
            alive: Vec::new(),
            uses: HashMap::with_capacity(3 * mesh.triangles.len()),
            at_vertex: vec![Vec::new(); mesh.vertices.len()],
        };
        for (&t, &origin) in mesh.triangles.iter().zip(&mesh.origins) {
            surgery.add(t, origin);
        }
        surgery
    }

    /// The live triangles in order, with their origins.
    fn live(&self) -> (Vec<[usize; 3]>, Vec<Origin>) {
        (0..self.tris.len())
            .filter(|&t| self.alive[t])
            .map(|t| (self.tris[t], self.origins[t]))
            .unzip()
    }

    fn is_sliver(&self, t: usize) -> bool {
        triangle_height(self.vertices, self.tris[t]) <= self.tol
    }

    fn unit_normal(&self, t: [usize; 3]) -> Vector3<f64> {
        area_vector(self.vertices, t).normalize()
    }

    fn add(&mut self, t: [usize; 3], origin: Origin) -> usize {
        let id = self.tris.len();
        self.tris.push(t);
        self.origins.push(origin);
        self.alive.push(false);
        self.revive(id);
        id
    }

    fn revive(&mut self, id: usize) {
        let t = self.tris[id];
        self.alive[id] = true;
        for k in 0..3 {
            self.uses.entry(edge(t, k)).or_default().push(id);
            self.at_vertex[t[k]].push(id);
        }
    }

    fn kill(&mut self, id: usize) {
        let t = self.tris[id];
        self.alive[id] = false;
        for k in 0..3 {
            if let Some(users) = self.uses.get_mut(&edge(t, k)) {
                users.retain(|&u| u != id);
            }
            self.at_vertex[t[k]].retain(|&u| u != id);
        }
    }

    fn users(&self, a: usize, b: usize) -> &[usize] {
        self.uses.get(&(a, b)).map_or(&[], Vec::as_slice)
    }

    /// Whether the edge `a b` is unused or used once in each direction.
    fn edge_ok(&self, a: usize, b: usize) -> bool {
        matches!(
            (self.users(a, b).len(), self.users(b, a).len()),
            (0, 0) | (1, 1)
        )
    }

    /// Whether the live triangles at `v` form one fan, connected across the edges at `v`
    /// (asked once every touched edge is balanced, so each has one neighbour there).
    fn one_fan(&self, v: usize) -> bool {
        let around = &self.at_vertex[v];
        let Some(&first) = around.first() else {
            return true;
        };
        let mut reached = vec![first];
        let mut stack = vec![first];
        while let Some(t) = stack.pop() {
            let tri = self.tris[t];
            for k in 0..3 {
                let (a, b) = edge(tri, k);
                if a != v && b != v {
                    continue;
                }
                for &u in self.users(b, a) {
                    if !reached.contains(&u) {
                        reached.push(u);
                        stack.push(u);
                    }
                }
            }
        }
        reached.len() == around.len()
    }

    /// Removes `remove` and adds `add`, or changes nothing and returns `None` if that
    /// leaves a touched edge unbalanced, the triangles at a touched vertex in more than
    /// one fan, or a non-sliver new triangle turned over.
    fn change(&mut self, remove: &[usize], add: &[NewTriangle]) -> Option<Vec<usize>> {
        for &t in remove {
            self.kill(t);
        }
        let added: Vec<usize> = add.iter().map(|&(t, o, _)| self.add(t, o)).collect();
        let touched = remove.iter().chain(&added).flat_map(|&t| {
            let tri = self.tris[t];
            (0..3).map(move |k| edge(tri, k))
        });
        let balanced = touched
            .collect::<Vec<_>>()
            .iter()
            .all(|&(a, b)| self.edge_ok(a, b));
        let corners: Vec<usize> = remove
            .iter()
            .chain(&added)
            .flat_map(|&t| self.tris[t])
            .collect();
        let balanced = balanced && corners.iter().all(|&v| self.one_fan(v));
        let upright = add.iter().all(|&(t, _, normal)| {
            triangle_height(self.vertices, t) <= self.tol || self.unit_normal(t).dot(&normal) > 0.0
        });
        if balanced && upright {
            return Some(added);
        }
        for &t in &added {
            self.kill(t);
        }
        for &t in remove {
            self.revive(t);
        }
        None
    }

    /// One step removing sliver `t`, if one keeps the surface sound.
    fn repair(&mut self, t: usize) -> Option<(Step, Vec<usize>)> {
        if let Some(new) = self.change(&[t], &[]) {
            return Some((Step::Remove, new));
        }
        let tri = self.tris[t];
        let k = (0..3)
            .max_by(|&i, &j| {
                let len = |k| {
                    let (a, b) = edge(tri, k);
                    (self.vertices[b] - self.vertices[a]).norm()
                };
                len(i).total_cmp(&len(j))
            })
            .unwrap_or(0);
        let (p, q, r) = (tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]);
        let along = self.vertices[q] - self.vertices[p];
        let length = along.norm();
        let s = (self.vertices[r] - self.vertices[p]).dot(&along) / length;
        if s <= self.tol {
            self.collapse(r, p).map(|new| (Step::Collapse, new))
        } else if length - s <= self.tol {
            self.collapse(r, q).map(|new| (Step::Collapse, new))
        } else {
            self.flip(t, p, q, r).map(|new| (Step::Flip, new))
        }
    }

    /// Merges vertex `r` into `into`: the triangles with both go, the others at `r` use
    /// `into` instead.
    fn collapse(&mut self, r: usize, into: usize) -> Option<Vec<usize>> {
        let around = self.at_vertex[r].clone();
        let add: Vec<NewTriangle> = around
            .iter()
            .filter(|&&u| !self.tris[u].contains(&into))
            .map(|&u| {
                let old = self.tris[u];
                let new = old.map(|v| if v == r { into } else { v });
                (new, self.origins[u], self.unit_normal(old))
            })
            .collect();
        self.change(&around, &add)
    }

    /// Flips the edge `p → q` of sliver `t = (p, q, r)`: the neighbour `(q, p, s)` and the
    /// sliver become `(p, s, r)` and `(s, q, r)`.
    fn flip(&mut self, t: usize, p: usize, q: usize, r: usize) -> Option<Vec<usize>> {
        let (&[n], [_]) = (self.users(q, p), self.users(p, q)) else {
            return None;
        };
        let other = self.tris[n];
        let s = other.into_iter().find(|&v| v != p && v != q)?;
        if s == r {
            return None;
        }
        let (origin, normal) = (self.origins[n], self.unit_normal(other));
        self.change(
            &[t, n],
            &[([p, s, r], origin, normal), ([s, q, r], origin, normal)],
        )
    }
}
