//! Along-route distance from any point to the nearest accepted observation, in O(1) per query
//! after an O(n + m) rebuild.
//!
//! The envelope `sigma(d)` and the shape factors' allowances both need `d`, the along-route
//! distance to the nearest accepted observation. Observations are placed in the node
//! interval they fall in (clamped onto the route: an observation just beyond an end counts as
//! at the end); each interval keeps the smallest and largest along-position in it. Two sweeps
//! (forward for the nearest observation at or before each node, backward for the nearest at or
//! after it) then give every node's nearest observation exactly: a 1-D distance transform.
//!
//! For a point `p` in interval `[x_i, x_{i+1}]` the nearest observation is either outside the
//! interval, and then it is the nearest of node `i` (if left of `p`) or of node `i + 1` (if
//! right) — an observation closer to the node on `p`'s side would be closer to `p` as well —
//! or inside it, and then its smallest or largest member is exact unless `p` lies between
//! two observations of the same interval. There the distance to the interval's end members
//! is used, which overestimates `d` by less than half a node spacing: a slightly wider,
//! safe, envelope.

use super::grid::Grid;
use super::storage::{NodeSlot, ObservationSlot};

/// Rebuild the per-node bookkeeping from `observations`.
pub(crate) fn rebuild(nodes: &mut [NodeSlot], observations: &[ObservationSlot], grid: &Grid) {
    for s in nodes.iter_mut() {
        s.cell_lo_m = f64::INFINITY;
        s.cell_hi_m = f64::NEG_INFINITY;
        s.nearest_m = f64::NAN;
    }
    for o in observations {
        let a = grid.clamp(o.point.along_m);
        let c = grid.cell(nodes, a);
        if let Some(s) = nodes.get_mut(c) {
            s.cell_lo_m = s.cell_lo_m.min(a);
            s.cell_hi_m = s.cell_hi_m.max(a);
        }
    }
    if observations.is_empty() {
        return;
    }
    // Forward: the nearest observation strictly before node i lies in interval i-1 or
    // earlier; stash it in `nearest_m` (NaN while there is none).
    let mut left = f64::NAN;
    for s in nodes.iter_mut() {
        s.nearest_m = left;
        if s.cell_hi_m.is_finite() {
            left = s.cell_hi_m;
        }
    }
    // Backward: the nearest observation at or after node i is in interval i or later.
    let mut right = f64::NAN;
    for s in nodes.iter_mut().rev() {
        if s.cell_lo_m.is_finite() {
            right = s.cell_lo_m;
        }
        let x = s.prior.along_m;
        let before = s.nearest_m;
        s.nearest_m = match (before.is_nan(), right.is_nan()) {
            (true, _) => right,
            (false, true) => before,
            (false, false) => {
                if right - x <= x - before {
                    right
                } else {
                    before
                }
            }
        };
    }
}

/// `d` at node `i`, or `None` without observations.
pub(crate) fn node_distance_m(slot: &NodeSlot) -> Option<f64> {
    let d = libm::fabs(slot.prior.along_m - slot.nearest_m);
    (!d.is_nan()).then_some(d)
}

/// `d` for the segment between nodes `i` and `i + 1`: 0 if an observation lies in it, else the
/// nearer end's distance.
pub(crate) fn segment_distance_m(a: &NodeSlot, b: &NodeSlot) -> Option<f64> {
    if a.cell_lo_m.is_finite() {
        return Some(0.0);
    }
    match (node_distance_m(a), node_distance_m(b)) {
        (Some(x), Some(y)) => Some(x.min(y)),
        (x, y) => x.or(y),
    }
}

/// `d` at any `along_m`, or `None` without observations (or for NaN).
pub(crate) fn distance_m(nodes: &[NodeSlot], grid: &Grid, along_m: f64) -> Option<f64> {
    if along_m.is_nan() {
        return None;
    }
    let p = grid.clamp(along_m);
    let outside = libm::fabs(along_m - p);
    let best = distance_in_cell_m(nodes, grid.cell(nodes, p), p)?;
    Some(best + outside)
}

/// `d` at `along_m` on the route (`first <= along_m <= last`) in the interval `cell` that
/// [`Grid::cell`] gives for it, or `None` without observations: what [`distance_m`] answers
/// there (its `outside` is 0), for a caller that has the interval already.
pub(crate) fn distance_in_cell_m(nodes: &[NodeSlot], cell: usize, along_m: f64) -> Option<f64> {
    let p = along_m;
    let a = nodes.get(cell)?;
    let mut best = f64::INFINITY;
    for s in [Some(a), nodes.get(cell + 1)].into_iter().flatten() {
        let d = libm::fabs(p - s.nearest_m);
        if d < best {
            best = d;
        }
    }
    if a.cell_lo_m.is_finite() {
        let inside = if p < a.cell_lo_m {
            a.cell_lo_m - p
        } else if p > a.cell_hi_m {
            p - a.cell_hi_m
        } else {
            min_m(p - a.cell_lo_m, a.cell_hi_m - p)
        };
        best = min_m(best, inside);
    }
    best.is_finite().then_some(best)
}

/// `a.min(b)` for `b` not NaN (`b` if `a` is NaN, as `f64::min`), by one comparison:
/// `f64::min` is a library call (`fmin`) on a target without a double-precision FPU.
fn min_m(a: f64, b: f64) -> f64 {
    if a < b { a } else { b }
}

/// Adds `observations` to the bookkeeping that [`rebuild`] made, in time proportional to the
/// nodes whose nearest observation changes, and never farther than `reach_m` from an added
/// observation.
///
/// From an added observation at `a` the sweep goes outwards node by node and stops at the
/// first node whose nearest observation is at least as near: `d` is 1-Lipschitz along the
/// route, so no node beyond it can change either. Nodes more than `reach_m` away are left as
/// they were: their stored `d` can only be too large, and both the true and the stored one
/// exceed `reach_m`. With `reach_m` at least the envelope's table length plus two spacings,
/// `sigma(d)` is `sigma_max` and the shape allowance a whole spacing for either, so every
/// query answers exactly as after a [`rebuild`] (the map's full solve rebuilds anyway).
/// Adding an observation twice changes nothing.
pub(crate) fn insert(
    nodes: &mut [NodeSlot],
    observations: &[ObservationSlot],
    grid: &Grid,
    reach_m: f64,
) {
    for o in observations {
        let a = grid.clamp(o.point.along_m);
        let c = grid.cell(nodes, a);
        let (before, after) = nodes.split_at_mut((c + 1).min(nodes.len()));
        if let Some(s) = before.last_mut() {
            s.cell_lo_m = s.cell_lo_m.min(a);
            s.cell_hi_m = s.cell_hi_m.max(a);
        }
        let closer = |s: &mut NodeSlot| {
            let d = libm::fabs(s.prior.along_m - a);
            let old = node_distance_m(s).unwrap_or(f64::INFINITY);
            if d > reach_m || d >= old {
                return false;
            }
            s.nearest_m = a;
            true
        };
        for s in before.iter_mut().rev() {
            if !closer(s) {
                break;
            }
        }
        for s in after.iter_mut() {
            if !closer(s) {
                break;
            }
        }
    }
}
