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
    /// Step (1) of quadruple `q`: the μ test, the cheap bound of [`may_balance`], and the
    /// projection of the equilibrium polytope on each face (exact, by
    /// [`exact_projection`]; clarabel's feasibility LP and support-function projection
    /// where no summand of W is a polygon). Computed on each call: nothing is kept per
    /// quadruple.
    pub fn equilibrium(&self, q: Quadruple) -> QuadEquilibrium {
        let (bottom, faces) = self.faces(q);
        let Some(mu) = positive_mu(faces) else {
            return QuadEquilibrium {
                mu: None,
                map: None,
                shrunk: None,
            };
        };
        let map = EquilibriumMap::new(faces, mu);
        let shrunk = if may_balance(&bottom.support, faces, &map) {
            let grown = faces.map(|f| &f.polygon);
            let mut exact = [0, 1, 2]
                .map(|i| exact_projection(&bottom.support, grown, &map, i, PROJECTION_SLACK));
            // The polytope is empty exactly when a projection is; the widened ones are
            // supersets, so an empty one proves it and no LP is needed. The LP is made
            // only when some exact projection is missing.
            let mut lp = exact
                .iter()
                .any(Option::is_none)
                .then(|| EquilibriumLp::new(&bottom.support, faces, &map));
            let feasible = match lp.as_mut() {
                None => exact.iter().flatten().all(|p| !p.pts.is_empty()),
                Some(lp) => lp.feasible().is_some(),
            };
            feasible.then(|| {
                [0, 1, 2].map(|i| {
                    let p = match (exact[i].take(), lp.as_mut()) {
                        (Some(p), _) => p,
                        (None, Some(lp)) => lp.project(i),
                        (None, None) => unreachable!("the LP is made when a projection is missing"),
                    };
                    p.intersect(&faces[i].polygon.offset(SHRINK_SLACK))
                })
            })
        } else {
            None
        };
        QuadEquilibrium {
            mu: Some(mu),
            map: Some(map),
            shrunk,
        }
    }
}
