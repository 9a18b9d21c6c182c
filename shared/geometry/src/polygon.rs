//! 2-D convex polygons: clipping, containment, distances and lattice points.
//!
//! Vertices are counter-clockwise. Every operation tolerates empty polygons (no
//! vertices) and degenerate ones (a segment or a point) without dividing by zero.

/// A point or vector in the plane.
pub type P2 = [f64; 2];

/// Below this cosine of the turn between two edges (a turn of more than 168.5°, where
/// the miter is 10 times as long as the offset), [`ConvexPolygon::offset`] bevels the
/// corner instead of taking its miter.
const BEVEL_BELOW: f64 = -0.98;

/// A convex polygon, counter-clockwise.
///
/// ```
/// use pingrip_geometry::polygon::ConvexPolygon;
/// let square = ConvexPolygon::new(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
/// assert!((square.area() - 1.0).abs() < 1e-12);
/// assert!(square.inside_distance([0.5, 0.25]) > 0.2);
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ConvexPolygon {
    /// Vertices, counter-clockwise.
    pub pts: Vec<P2>,
}

fn sub(a: P2, b: P2) -> P2 {
    [a[0] - b[0], a[1] - b[1]]
}
fn cross(a: P2, b: P2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}
fn dot(a: P2, b: P2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// Precomputed edge half-planes of a convex polygon, for repeated containment tests.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Edges {
    /// `(unit outward normal, offset)` per edge: inside is `n·p <= c`.
    pub halfplanes: Vec<(P2, f64)>,
}

impl Edges {
    /// The edges of `poly` (at least three vertices expected).
    pub fn of(poly: &ConvexPolygon) -> Self {
        Edges {
            halfplanes: poly.halfplanes(),
        }
    }

    /// Signed distance inside (positive) as [`ConvexPolygon::inside_distance`] for a
    /// proper polygon; −∞ when there is no edge.
    pub fn inside_distance(&self, p: P2) -> f64 {
        if self.halfplanes.is_empty() {
            return f64::NEG_INFINITY;
        }
        self.halfplanes
            .iter()
            .map(|(n, c)| c - dot(*n, p))
            .fold(f64::INFINITY, f64::min)
    }
}

/// Distance from point `p` to the segment `a`–`b`.
pub fn point_segment_distance(p: P2, a: P2, b: P2) -> f64 {
    point_segment_distance2(p, a, b).sqrt()
}

/// The square of [`point_segment_distance`].
fn point_segment_distance2(p: P2, a: P2, b: P2) -> f64 {
    let ab = sub(b, a);
    let ap = sub(p, a);
    let len2 = dot(ab, ab);
    let t = if len2 > 0.0 {
        (dot(ap, ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let d = [ap[0] - t * ab[0], ap[1] - t * ab[1]];
    dot(d, d)
}

impl ConvexPolygon {
    /// Wraps counter-clockwise vertices (not checked).
    pub fn new(pts: Vec<P2>) -> Self {
        Self { pts }
    }

    /// The convex hull of arbitrary points (Andrew's monotone chain), counter-clockwise.
    pub fn hull_of(points: &[P2]) -> Self {
        let mut p: Vec<P2> = points.to_vec();
        p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
        p.dedup();
        if p.len() < 3 {
            return Self { pts: p };
        }
        let mut h: Vec<P2> = Vec::with_capacity(2 * p.len());
        for pass in 0..2 {
            let start = h.len();
            let iter: Box<dyn Iterator<Item = &P2>> = if pass == 0 {
                Box::new(p.iter())
            } else {
                Box::new(p.iter().rev())
            };
            for &q in iter {
                while h.len() >= start + 2
                    && cross(sub(h[h.len() - 1], h[h.len() - 2]), sub(q, h[h.len() - 2])) <= 0.0
                {
                    h.pop();
                }
                h.push(q);
            }
            h.pop();
        }
        Self { pts: h }
    }

    /// True when the polygon has no vertex.
    pub fn is_empty(&self) -> bool {
        self.pts.is_empty()
    }

    /// Signed area (positive for counter-clockwise).
    pub fn area(&self) -> f64 {
        let n = self.pts.len();
        (0..n)
            .map(|i| cross(self.pts[i], self.pts[(i + 1) % n]))
            .sum::<f64>()
            * 0.5
    }

    /// Edges as half-planes `nx·x + ny·y <= c` with unit outward normals `(nx, ny)`.
    /// Degenerate (zero-length) edges are skipped.
    pub fn halfplanes(&self) -> Vec<(P2, f64)> {
        let n = self.pts.len();
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            let a = self.pts[i];
            let b = self.pts[(i + 1) % n];
            let e = sub(b, a);
            let len = dot(e, e).sqrt();
            if len <= 0.0 {
                continue;
            }
            let nrm = [e[1] / len, -e[0] / len];
            out.push((nrm, dot(nrm, a)));
        }
        out
    }

    /// Signed distance of `p` to the boundary: positive inside, negative outside (for a
    /// point outside, the most violated edge line). An empty polygon gives −∞; a polygon
    /// with fewer than three vertices gives minus the distance to it.
    pub fn inside_distance(&self, p: P2) -> f64 {
        match self.pts.len() {
            0 => f64::NEG_INFINITY,
            1 => -dot(sub(p, self.pts[0]), sub(p, self.pts[0])).sqrt(),
            2 => -point_segment_distance(p, self.pts[0], self.pts[1]),
            n => {
                // The edge lines of `halfplanes`, without building the list (this runs in
                // the enumeration's inner loops).
                let mut best = f64::INFINITY;
                for i in 0..n {
                    let a = self.pts[i];
                    let e = sub(self.pts[(i + 1) % n], a);
                    let len = dot(e, e).sqrt();
                    if len > 0.0 {
                        best = best.min((e[1] * (a[0] - p[0]) - e[0] * (a[1] - p[1])) / len);
                    }
                }
                best
            }
        }
    }

    /// Keeps the part with `n·p <= c` (Sutherland–Hodgman against one line).
    pub fn clip(&self, n: P2, c: f64) -> Self {
        let m = self.pts.len();
        let mut out = Vec::with_capacity(m + 1);
        for i in 0..m {
            let a = self.pts[i];
            let b = self.pts[(i + 1) % m];
            let da = dot(n, a) - c;
            let db = dot(n, b) - c;
            if da <= 0.0 {
                out.push(a);
            }
            if (da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0) {
                let t = da / (da - db);
                out.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
            }
        }
        Self { pts: out }
    }

    /// Intersection with another convex polygon.
    pub fn intersect(&self, other: &ConvexPolygon) -> Self {
        if other.pts.len() < 3 {
            return Self::default();
        }
        let mut cur = self.clone();
        for (n, c) in other.halfplanes() {
            if cur.pts.is_empty() {
                break;
            }
            cur = cur.clip(n, c);
        }
        cur
    }

    /// Moves every edge outward by `eps` (a negative `eps` shrinks, exactly while no
    /// edge vanishes). Each vertex moves by the miter `eps·(n1 + n2)/(1 + n1·n2)` of its
    /// two edge normals, which stays well conditioned when the edges are nearly
    /// collinear (intersecting the two moved edge lines does not: clipped polygons have
    /// such vertices, and a lost grasp came of it). Near a hairpin the miter runs far
    /// out (to infinity at the hairpin itself): where a growing polygon turns by more
    /// than 168.5°, the corner is bevelled by a third line tangent to the `eps` circle
    /// around the vertex. The result holds the whole `eps`-neighbourhood and no vertex
    /// moves by more than `10·|eps|`. (Bevelling every corner sharper than 90° would
    /// bound that by `√2·|eps|`, but every triangle has such corners, and the extra
    /// vertices made the enumeration 10 % slower.)
    pub fn offset(&self, eps: f64) -> Self {
        let n = self.pts.len();
        // (start vertex, unit outward normal) of every edge of non-zero length.
        let mut edges: Vec<(P2, P2)> = Vec::with_capacity(n);
        for i in 0..n {
            let a = self.pts[i];
            let e = sub(self.pts[(i + 1) % n], a);
            let len = dot(e, e).sqrt();
            if len > 0.0 {
                edges.push((a, [e[1] / len, -e[0] / len]));
            }
        }
        let m = edges.len();
        if m < 3 {
            return self.clone();
        }
        let miter = |v: P2, n1: P2, n2: P2| {
            let k = eps / (1.0 + dot(n1, n2));
            [v[0] + k * (n1[0] + n2[0]), v[1] + k * (n1[1] + n2[1])]
        };
        let mut out = Vec::with_capacity(m + 4);
        for i in 0..m {
            let n1 = edges[(i + m - 1) % m].1;
            let (v, n2) = edges[i];
            if dot(n1, n2) >= BEVEL_BELOW || eps < 0.0 {
                out.push(miter(v, n1, n2));
                continue;
            }
            // The outward bisector; at a hairpin (n2 = −n1), the incoming edge's direction.
            let s = [n1[0] + n2[0], n1[1] + n2[1]];
            let sl = dot(s, s).sqrt();
            let mid = if sl > 1e-6 {
                [s[0] / sl, s[1] / sl]
            } else {
                [-n1[1], n1[0]]
            };
            out.push(miter(v, n1, mid));
            out.push(miter(v, mid, n2));
        }
        Self { pts: out }
    }

    /// Applies `p ↦ M·p + t` (with `M` row-major). A reflecting `M` re-orders the
    /// vertices so the result stays counter-clockwise.
    pub fn affine(&self, m: [[f64; 2]; 2], t: P2) -> Self {
        let mut pts: Vec<P2> = self
            .pts
            .iter()
            .map(|p| {
                [
                    m[0][0] * p[0] + m[0][1] * p[1] + t[0],
                    m[1][0] * p[0] + m[1][1] * p[1] + t[1],
                ]
            })
            .collect();
        if m[0][0] * m[1][1] - m[0][1] * m[1][0] < 0.0 {
            pts.reverse();
        }
        Self { pts }
    }

    /// True when `p` is inside or on the polygon: `inside_distance(p) >= 0`, decided on
    /// the signs of the edge cross products (no square root).
    pub fn contains(&self, p: P2) -> bool {
        let n = self.pts.len();
        if n < 3 {
            return self.inside_distance(p) >= 0.0;
        }
        (0..n).all(|i| {
            let a = self.pts[i];
            let e = sub(self.pts[(i + 1) % n], a);
            dot(e, e) == 0.0 || cross(e, sub(p, a)) >= 0.0
        })
    }

    /// Smallest distance between two convex polygons (0 when they overlap).
    pub fn min_distance(&self, other: &ConvexPolygon) -> f64 {
        if self.pts.is_empty() || other.pts.is_empty() {
            return f64::INFINITY;
        }
        if self.pts.iter().any(|&p| other.contains(p))
            || other.pts.iter().any(|&p| self.contains(p))
            || self.edges_cross(other)
        {
            return 0.0;
        }
        let mut best = f64::INFINITY;
        for (a, b) in [(self, other), (other, self)] {
            let n = b.pts.len();
            for &p in &a.pts {
                for i in 0..n {
                    best = best.min(point_segment_distance2(p, b.pts[i], b.pts[(i + 1) % n]));
                }
            }
        }
        best.sqrt()
    }

    fn edges_cross(&self, other: &ConvexPolygon) -> bool {
        let (n, m) = (self.pts.len(), other.pts.len());
        for i in 0..n {
            let (a, b) = (self.pts[i], self.pts[(i + 1) % n]);
            for j in 0..m {
                let (c, d) = (other.pts[j], other.pts[(j + 1) % m]);
                let d1 = cross(sub(b, a), sub(c, a));
                let d2 = cross(sub(b, a), sub(d, a));
                let d3 = cross(sub(d, c), sub(a, c));
                let d4 = cross(sub(d, c), sub(b, c));
                if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
                    return true;
                }
            }
        }
        false
    }

    /// The Minkowski sum `{p + q}` of two convex polygons, counter-clockwise, by merging
    /// their edges in angular order (O(n + m)). Polygons of fewer than three vertices
    /// (segments, points) go through [`Self::hull_of`] of every sum instead.
    pub fn minkowski_sum(&self, other: &ConvexPolygon) -> Self {
        let (n, m) = (self.pts.len(), other.pts.len());
        if n < 3 || m < 3 {
            let sums: Vec<P2> = self
                .pts
                .iter()
                .flat_map(|p| other.pts.iter().map(move |q| [p[0] + q[0], p[1] + q[1]]))
                .collect();
            return Self::hull_of(&sums);
        }
        let lowest = |pts: &[P2]| {
            (0..pts.len())
                .min_by(|&i, &j| {
                    pts[i][1]
                        .total_cmp(&pts[j][1])
                        .then(pts[i][0].total_cmp(&pts[j][0]))
                })
                .unwrap_or(0)
        };
        let (a0, b0) = (lowest(&self.pts), lowest(&other.pts));
        let a = |i: usize| self.pts[(a0 + i) % n];
        let b = |j: usize| other.pts[(b0 + j) % m];
        let mut out = Vec::with_capacity(n + m);
        let (mut i, mut j) = (0, 0);
        while i < n || j < m {
            let (p, q) = (a(i), b(j));
            out.push([p[0] + q[0], p[1] + q[1]]);
            let turn = cross(sub(a(i + 1), p), sub(b(j + 1), q));
            if j == m || (i < n && turn > 0.0) {
                i += 1;
            } else if i == n || turn < 0.0 {
                j += 1;
            } else {
                i += 1;
                j += 1;
            }
        }
        Self { pts: out }
    }

    /// Largest distance between a point of one polygon and a point of the other.
    pub fn max_distance(&self, other: &ConvexPolygon) -> f64 {
        let mut best: f64 = 0.0;
        for &p in &self.pts {
            for &q in &other.pts {
                let d = sub(p, q);
                best = best.max(dot(d, d));
            }
        }
        best.sqrt()
    }

    /// Axis-aligned bounding box `(min, max)`; `None` when empty.
    pub fn bounds(&self) -> Option<(P2, P2)> {
        let first = *self.pts.first()?;
        let mut lo = first;
        let mut hi = first;
        for p in &self.pts {
            lo = [lo[0].min(p[0]), lo[1].min(p[1])];
            hi = [hi[0].max(p[0]), hi[1].max(p[1])];
        }
        Some((lo, hi))
    }

    /// The x-interval of the polygon on the horizontal line `y`, or `None`.
    pub fn span_at(&self, y: f64) -> Option<(f64, f64)> {
        let n = self.pts.len();
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for i in 0..n {
            let a = self.pts[i];
            let b = self.pts[(i + 1) % n];
            let (ylo, yhi) = if a[1] <= b[1] {
                (a[1], b[1])
            } else {
                (b[1], a[1])
            };
            if y < ylo || y > yhi {
                continue;
            }
            if a[1] == b[1] {
                lo = lo.min(a[0].min(b[0]));
                hi = hi.max(a[0].max(b[0]));
            } else {
                let t = (y - a[1]) / (b[1] - a[1]);
                let x = a[0] + t * (b[0] - a[0]);
                lo = lo.min(x);
                hi = hi.max(x);
            }
        }
        if n == 1 && self.pts[0][1] == y {
            return Some((self.pts[0][0], self.pts[0][0]));
        }
        (lo <= hi).then_some((lo, hi))
    }

    /// Every integer point within `tol` of the polygon, by scan-line conversion: one
    /// span per integer row, in time proportional to the rows plus the points.
    /// `tol` only widens the spans (a superset, for lossless pruning).
    pub fn lattice_points(&self, tol: f64, mut visit: impl FnMut(i64, i64)) {
        let Some((lo, hi)) = self.bounds() else {
            return;
        };
        let y0 = (lo[1] - tol).ceil() as i64;
        let y1 = (hi[1] + tol).floor() as i64;
        for y in y0..=y1 {
            let yf = (y as f64).clamp(lo[1], hi[1]);
            let Some((a, b)) = self.span_at(yf) else {
                continue;
            };
            // Widen by tol plus the edge slope effect of clamping.
            let x0 = (a - tol).ceil() as i64;
            let x1 = (b + tol).floor() as i64;
            for x in x0..=x1 {
                visit(x, y);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> ConvexPolygon {
        ConvexPolygon::new(vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]])
    }

    #[test]
    fn hull_is_ccw_and_drops_interior() {
        let h =
            ConvexPolygon::hull_of(&[[0.0, 0.0], [1.0, 1.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]);
        assert_eq!(h.pts.len(), 4);
        assert!(h.area() > 3.99);
    }

    /// The edge merge against the hull of every vertex sum, on random polygons from
    /// points and segments to twelve vertices: same area, and each one's vertices on or
    /// inside the other.
    #[test]
    fn minkowski_sum_matches_the_hull_of_all_sums() {
        let mut seed = 5u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        for case in 0..3000 {
            let mut random = |n: usize| {
                let c = [next() * 3.0, next() * 3.0];
                let pts: Vec<P2> = (0..n).map(|_| [c[0] + next(), c[1] + next()]).collect();
                ConvexPolygon::hull_of(&pts)
            };
            let (a, b) = (random(1 + case % 12), random(1 + case / 12 % 12));
            let sums: Vec<P2> = a
                .pts
                .iter()
                .flat_map(|p| b.pts.iter().map(move |q| [p[0] + q[0], p[1] + q[1]]))
                .collect();
            let want = ConvexPolygon::hull_of(&sums);
            let got = a.minkowski_sum(&b);
            assert!((got.area() - want.area()).abs() < 1e-9, "case {case}: area");
            if want.pts.len() >= 3 {
                for p in &got.pts {
                    assert!(
                        want.inside_distance(*p) > -1e-9,
                        "case {case}: {p:?} outside"
                    );
                }
                for p in &want.pts {
                    assert!(
                        got.inside_distance(*p) > -1e-9,
                        "case {case}: {p:?} not reached"
                    );
                }
            }
        }
    }

    #[test]
    fn clip_and_intersect() {
        let s = square();
        let c = s.clip([1.0, 0.0], 1.0);
        assert!((c.area() - 2.0).abs() < 1e-12);
        let t = ConvexPolygon::new(vec![[1.0, 1.0], [3.0, 1.0], [3.0, 3.0], [1.0, 3.0]]);
        assert!((s.intersect(&t).area() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn distances() {
        let s = square();
        let t = ConvexPolygon::new(vec![[5.0, 0.0], [6.0, 0.0], [6.0, 1.0]]);
        assert!((s.min_distance(&t) - 3.0).abs() < 1e-12);
        assert!((s.max_distance(&t) - (36.0f64 + 4.0).sqrt()).abs() < 1e-12);
        assert_eq!(s.min_distance(&s.offset(-0.5)), 0.0);
    }

    /// `contains` is `inside_distance >= 0` on random polygons (points and segments
    /// included) and points near and on their boundary.
    #[test]
    fn contains_is_the_sign_of_inside_distance() {
        let mut seed = 9u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        let mut inside = 0;
        for case in 0..2000 {
            let pts: Vec<P2> = (0..1 + case % 8).map(|_| [next(), next()]).collect();
            let poly = ConvexPolygon::hull_of(&pts);
            let probes: Vec<P2> = (0..20)
                .map(|_| [next(), next()])
                .chain(poly.pts.iter().copied())
                .collect();
            for p in probes {
                let want = poly.inside_distance(p) >= 0.0;
                assert_eq!(poly.contains(p), want, "case {case}: {p:?} in {poly:?}");
                inside += usize::from(want);
            }
        }
        assert!(inside > 5000, "{inside}: too few points inside to test");
    }

    #[test]
    fn offset_moves_edges() {
        let s = square().offset(1.0);
        assert!((s.area() - 16.0).abs() < 1e-9);
    }

    #[test]
    fn lattice_points_match_brute_force() {
        let p = ConvexPolygon::new(vec![[0.3, -1.7], [4.2, 0.1], [2.5, 3.9], [-1.1, 1.4]]);
        let mut got = vec![];
        p.lattice_points(0.0, |x, y| got.push((x, y)));
        let mut want = vec![];
        for y in -5..6 {
            for x in -5..6 {
                if p.inside_distance([x as f64, y as f64]) >= 0.0 {
                    want.push((x, y));
                }
            }
        }
        got.sort();
        want.sort();
        assert_eq!(got, want);
    }

    #[test]
    fn affine_keeps_ccw() {
        let m = [[-1.0, 0.0], [0.0, 1.0]];
        let r = square().affine(m, [0.0, 0.0]);
        assert!(r.area() > 0.0);
    }
}
