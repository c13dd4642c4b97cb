//! Association of an accepted run with route nodes.
//!
//! # The rule
//!
//! A run's observations `(a_j, y_j)`, sorted by `x_c` (`a_0 <= a_1 <= ...`), are a sampled
//! piece of the cable. Every node `k` whose prior along-position `x_c,k` lies in
//! `[a_0, a_last]` gets one observation factor with target
//!
//! ```text
//! z_k = (x_c,k, y'_obs(x_c,k)),   y'_obs(x) = y_j + (x - a_j) / (a_{j+1} - a_j) (y_{j+1} - y_j)
//! ```
//!
//! for the neighbouring pair `a_j <= x_c,k <= a_{j+1}` (the paper's `y'_obs` "that aligns with
//! the along-track cable node at `x_c,k`"). A run spanning less than one node spacing, or one
//! whose span holds no node (it lies beyond a route end), gives the node nearest its mean
//! `x_c` one factor with the mean lateral value. Coincident `a_j = a_{j+1}` at a node give the
//! mean of the two laterals.
//!
//! The target's along-component is the node's own prior `x_c,k`: the filter says where the
//! cable is across the route, not where a node is along it, so the factor does not drag nodes
//! along the route.
//!
//! # Alternatives, and why not
//!
//! * *Nearest node per observation* (the paper's Fig. 6): each observation pulls the node
//!   nearest in `x_c` towards its full 2-D position. Several observations then pile on one
//!   node while the nodes between them get nothing, and the along-component of the factor pulls
//!   nodes along the route by up to half a spacing. Interpolation spreads the run evenly.
//! * *Observations as unknowns* joined to nodes by factors (the paper's state vector holds
//!   `m_j`): with measurements of fixed uncertainty the observation nodes marginalise exactly
//!   into unary factors on the route, so they add unknowns without changing the answer, and
//!   they would break the chain structure the O(n) solver relies on.
//! * *Information split over the run's factors* (total information `m / sigma^2` for `m`
//!   observations however many nodes they cover): more honest about the correlation of
//!   interpolated values, but a long run would then pull less per node than a short one. Here
//!   each factor carries the full `1 / sigma^2`, as each node's interpolated value is itself a
//!   measurement of about that accuracy.
//!
//! Each observation has its own standard deviation (the configured one, or a larger one from
//! the navigation's covariance, [`RouteMap::add_observation_with_sigma_m`]); a factor takes
//! the larger of its pair's (the run's largest for the mean factor), so that it claims no more
//! than the worse of the measurements it is made from.
//!
//! [`RouteMap::add_observation_with_sigma_m`]: super::RouteMap::add_observation_with_sigma_m

use super::grid::Grid;
use super::storage::{NodeSlot, ObservationSlot};

/// Calls `emit(node, lateral_m, sigma_m)` for every factor of the sorted run `run`, in node
/// order, and returns how many there were. An empty run gives none.
pub(crate) fn associate(
    run: &[ObservationSlot],
    nodes: &[NodeSlot],
    grid: &Grid,
    mut emit: impl FnMut(usize, f64, f64),
) -> usize {
    let (Some(first), Some(last)) = (run.first(), run.last()) else {
        return 0;
    };
    let (a0, a1) = (first.point.along_m, last.point.along_m);
    let mut count = 0;
    if a1 - a0 >= grid.spacing_m {
        let mut k = grid.cell(nodes, a0);
        if nodes.get(k).is_some_and(|s| s.prior.along_m < a0) {
            k += 1;
        }
        let mut pairs = run.windows(2).peekable();
        while let Some(node) = nodes.get(k) {
            let x = node.prior.along_m;
            if x > a1 {
                break;
            }
            // Advance to the pair with a_j <= x <= a_{j+1}.
            while pairs
                .peek()
                .is_some_and(|p| p.last().is_some_and(|b| b.point.along_m < x))
            {
                pairs.next();
            }
            if let Some([a, b]) = pairs.peek().copied() {
                let da = b.point.along_m - a.point.along_m;
                let t = if da > 0.0 {
                    ((x - a.point.along_m) / da).clamp(0.0, 1.0)
                } else {
                    0.5
                };
                emit(
                    k,
                    a.point.normal_m + t * (b.point.normal_m - a.point.normal_m),
                    a.sigma_m.max(b.sigma_m),
                );
                count += 1;
            }
            k += 1;
        }
    }
    if count == 0 {
        let m = run.len() as f64;
        let (sum_a, sum_y) = run.iter().fold((0.0, 0.0), |(sa, sy), o| {
            (sa + o.point.along_m, sy + o.point.normal_m)
        });
        let sigma_m = run.iter().fold(0.0_f64, |s, o| s.max(o.sigma_m));
        let k = grid.nearest_node(nodes, grid.clamp(sum_a / m));
        emit(k, sum_y / m, sigma_m);
        count = 1;
    }
    count
}
