//! Step (1) of the planner for one quadruple (section 2.2.1), independent of K and H:
//! μ, the equilibrium map, and the pin faces shrunk to the projection of the equilibrium
//! polytope ([`crate::projection`], with clarabel's LP as the fallback), after the cheap
//! bound of [`crate::equilibrium_bound`].

use crate::equilibrium::{EquilibriumLp, EquilibriumMap, PROJECTION_SLACK, positive_mu};
use crate::equilibrium_bound::may_balance;
use crate::prepared::{PreparedPart, Quadruple};
use crate::projection::exact_projection;
use pingrip_geometry::polygon::ConvexPolygon;

/// Step (1) of the planner for one quadruple, independent of K and H: μ, the
/// equilibrium map and the faces shrunk to the projection of the equilibrium polytope.
#[derive(Debug, Clone)]
pub struct QuadEquilibrium {
    /// μ, when the four normals positively span R³.
    pub mu: Option<[f64; 3]>,
    /// The centre-of-pressure and moment map (with `mu`).
    pub map: Option<EquilibriumMap>,
    /// The shrunk faces, when the equilibrium LP is feasible.
    pub shrunk: Option<[ConvexPolygon; 3]>,
}

/// Outward slack of the shrunk faces over the grown ones (grid units).
const SHRINK_SLACK: f64 = 1e-7;

impl PreparedPart {
    /// Step (1) of quadruple `q`: the μ test, the equilibrium feasibility LP (clarabel,
    /// after the cheap bound of [`may_balance`])
    /// and the projection of the equilibrium polytope on each face (exact, by
    /// [`exact_projection`]; the clarabel support-function projection where W is flat).
    /// Computed on each call: nothing is kept per quadruple.
    pub fn equilibrium(&self, q: Quadruple) -> QuadEquilibrium {
        {
            let (bottom, faces) = self.faces(q);
            let Some(mu) = positive_mu(faces) else {
                return QuadEquilibrium {
                    mu: None,
                    map: None,
                    shrunk: None,
                };
            };
            let map = EquilibriumMap::new(faces, mu);
            if !may_balance(&bottom.support, faces, &map) {
                return QuadEquilibrium {
                    mu: Some(mu),
                    map: Some(map),
                    shrunk: None,
                };
            }
            let grown = faces.map(|f| &f.polygon);
            let exact = [0, 1, 2]
                .map(|i| exact_projection(&bottom.support, grown, &map, i, PROJECTION_SLACK));
            let shrunk = if let [Some(a), Some(b), Some(c)] = &exact {
                // The polytope is empty exactly when a projection is; the widened ones
                // are supersets, so an empty one proves it and no LP is needed.
                let p = [a, b, c];
                (!p.iter().any(|p| p.pts.is_empty())).then(|| {
                    [0, 1, 2].map(|i| p[i].intersect(&faces[i].polygon.offset(SHRINK_SLACK)))
                })
            } else {
                let mut lp = EquilibriumLp::new(&bottom.support, faces, &map);
                lp.feasible().map(|_| {
                    let [a, b, c] = exact;
                    let mut exact = [a, b, c];
                    [0, 1, 2].map(|i| {
                        let p = exact[i].take().unwrap_or_else(|| lp.project(i));
                        p.intersect(&faces[i].polygon.offset(SHRINK_SLACK))
                    })
                })
            };
            QuadEquilibrium {
                mu: Some(mu),
                map: Some(map),
                shrunk,
            }
        }
    }
}
