//! The 3-D convex hull of a point set, incremental: start from a tetrahedron of extreme
//! points, add each point outside the current hull by replacing the faces it sees (the
//! connected set around the one it sees best) with a cone over their horizon. Points
//! within the tolerance of the hull are left out. (The planner builds one small hull per
//! face triple, so the edge map uses a fast non-keyed hash.)

use rustc_hash::{FxHashMap, FxHashSet};

use nalgebra::Point3;

use super::plane::Plane;

/// The triangles of the convex hull of `points`, counter-clockwise seen from outside,
/// with points closer than `eps` to the hull treated as on it (and not used). Returns no
/// triangle when the points are all within `eps` of one plane.
///
/// Keep `eps` at rounding level (say 1e-12 of the points' extent): a point that is
/// left out although it lies outside by up to `eps` can make a later, thin hull triangle
/// fold inward by more than `eps`. Coplanar triangles of the result are merged by the
/// caller at its own tolerance.
///
/// ```
/// use nalgebra::Point3;
/// use pingrip_geometry::mesh::convex_hull;
/// let cube: Vec<Point3<f64>> = (0..8)
///     .map(|i| Point3::new((i & 1) as f64, ((i >> 1) & 1) as f64, (i >> 2) as f64))
///     .collect();
/// assert_eq!(convex_hull(&cube, 1e-9).len(), 12);
/// ```
pub fn convex_hull(points: &[Point3<f64>], eps: f64) -> Vec<[usize; 3]> {
    let Some(start) = initial_tetrahedron(points, eps) else {
        return Vec::new();
    };
    let inside = nalgebra::center(
        &nalgebra::center(&points[start[0]], &points[start[1]]),
        &nalgebra::center(&points[start[2]], &points[start[3]]),
    );
    let mut hull = Faces::default();
    for skip in 0..4 {
        let mut t = [0; 3];
        let mut k = 0;
        for (j, &v) in start.iter().enumerate() {
            if j != skip {
                t[k] = v;
                k += 1;
            }
        }
        let mut face = oriented(points, t);
        if face.1.distance(&inside) > 0.0 {
            face = oriented(points, [t[0], t[2], t[1]]);
        }
        hull.add(face);
    }
    for (p, point) in points.iter().enumerate() {
        if start.contains(&p) {
            continue;
        }
        let Some(visible) = hull.visible_from(point, eps) else {
            continue;
        };
        let horizon: Vec<(usize, usize)> = visible
            .iter()
            .flat_map(|&f| {
                let t = hull.faces[f].map_or([0; 3], |(t, _)| t);
                [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])]
            })
            .filter(|&(a, b)| !hull.edge.get(&(b, a)).is_some_and(|g| visible.contains(g)))
            .collect();
        for &f in &visible {
            hull.remove(f);
        }
        for (a, b) in horizon {
            hull.add(oriented(points, [a, b, p]));
        }
        hull.compact_if_sparse();
    }
    hull.faces.into_iter().flatten().map(|(t, _)| t).collect()
}

/// The hull under construction: faces by creation (removed ones `None`) and the face on
/// each directed edge.
#[derive(Debug, Default)]
struct Faces {
    faces: Vec<Option<([usize; 3], Plane)>>,
    edge: FxHashMap<(usize, usize), usize>,
    removed: usize,
}

impl Faces {
    fn add(&mut self, face: ([usize; 3], Plane)) {
        let t = face.0;
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            self.edge.insert((a, b), self.faces.len());
        }
        self.faces.push(Some(face));
    }

    /// Drops the removed faces once they are the majority (keeping the order), so that
    /// scans stay proportional to the live hull.
    fn compact_if_sparse(&mut self) {
        if 2 * self.removed <= self.faces.len() {
            return;
        }
        let live: Vec<_> = self.faces.drain(..).flatten().collect();
        self.edge.clear();
        self.removed = 0;
        for face in live {
            self.add(face);
        }
    }

    fn remove(&mut self, f: usize) {
        if let Some((t, _)) = self.faces[f].take() {
            self.removed += 1;
            for e in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                if self.edge.get(&e) == Some(&f) {
                    self.edge.remove(&e);
                }
            }
        }
    }

    /// The faces that `point` lies more than `eps` above and that are connected through
    /// edges to the one it lies farthest above, in creation order; `None` if it sees
    /// none. (Keeping to one connected set keeps the horizon one loop when rounding makes
    /// a nearly coplanar point "see" scattered faces.)
    fn visible_from(&self, point: &Point3<f64>, eps: f64) -> Option<Vec<usize>> {
        let sees = |f: usize| self.faces[f].is_some_and(|(_, plane)| plane.distance(point) > eps);
        let first = (0..self.faces.len())
            .filter_map(|f| self.faces[f].map(|(_, plane)| (f, plane.distance(point))))
            .filter(|&(_, d)| d > eps)
            .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)))?
            .0;
        let mut visible = vec![first];
        let mut seen = FxHashSet::default();
        seen.insert(first);
        let mut stack = vec![first];
        while let Some(f) = stack.pop() {
            let Some((t, _)) = self.faces[f] else {
                continue;
            };
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                if let Some(&g) = self.edge.get(&(b, a))
                    && sees(g)
                    && seen.insert(g)
                {
                    visible.push(g);
                    stack.push(g);
                }
            }
        }
        visible.sort_unstable();
        Some(visible)
    }
}

/// Triangle `t` with the plane its counter-clockwise order faces.
fn oriented(points: &[Point3<f64>], t: [usize; 3]) -> ([usize; 3], Plane) {
    let [a, b, c] = t.map(|v| points[v]);
    let n = (b - a).cross(&(c - a));
    let norm = n.norm();
    let normal = if norm > 0.0 { n / norm } else { n };
    (t, Plane::through(normal, &a))
}

/// Four points spanning a tetrahedron thicker than `eps`: the lowest point, the one
/// farthest from it, the one farthest from their line, the one farthest from their plane.
fn initial_tetrahedron(points: &[Point3<f64>], eps: f64) -> Option<[usize; 4]> {
    let argmax = |f: &dyn Fn(&Point3<f64>) -> f64| {
        (0..points.len()).map(|i| (i, f(&points[i]))).fold(
            None,
            |best: Option<(usize, f64)>, (i, d)| match best {
                Some((_, bd)) if bd >= d => best,
                _ => Some((i, d)),
            },
        )
    };
    let i0 = (0..points.len()).min_by(|&i, &j| {
        let (p, q) = (points[i], points[j]);
        p.x.total_cmp(&q.x)
            .then(p.y.total_cmp(&q.y))
            .then(p.z.total_cmp(&q.z))
    })?;
    let p0 = points[i0];
    let (i1, d1) = argmax(&|p| (p - p0).norm())?;
    if d1 <= eps {
        return None;
    }
    let dir = (points[i1] - p0) / d1;
    let (i2, d2) = argmax(&|p| (p - p0).cross(&dir).norm())?;
    if d2 <= eps {
        return None;
    }
    let normal = dir.cross(&(points[i2] - p0)).normalize();
    let (i3, d3) = argmax(&|p| normal.dot(&(p - p0)).abs())?;
    (d3 > eps).then_some([i0, i1, i2, i3])
}
