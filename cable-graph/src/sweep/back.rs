//! Sweep 2 of an iteration: back substitution outwards from the middle, at the trial point.
//!
//! ```text
//! Δx_m = u_m,   Δxᵢ = uᵢ + Gᵢ Δx_{i±1}   (outwards, both sides)
//! ```
//!
//! Each node is moved to its trial point `pᵢ = xᵢ + Δxᵢ` in place, its old estimate kept in
//! its `dx` slot ([`save_estimate`](super::save_estimate)), and evaluated there: its unary
//! factors, and the between factor `(δ, Ω)` to its inner neighbour, with residual `r` at the
//! trial point and `Δr` the change of that residual by the step. The factor's cost change is
//!
//! ```text
//! rᵀΩr − r_oldᵀΩr_old = Δrᵀ Ω (r_old + r) = Δrᵀ (2 Ω r − Ω Δr)
//! ```
//!
//! without cancellation. A node's gradient is complete one step after its own: the factor to
//! its outer neighbour is the last one it is in.

use nalgebra::Vector2;

use super::block::Block;
use super::unsorted::scatter_after_back_sweep;
use super::{Trial, halves, node_unary, save_estimate};
use crate::algebra::{AbsMax, V2};
use crate::factors::{Between, Unary};
use crate::kernel::{LogSum, RobustHessian};
use crate::problem::ChainProblem;
use crate::workspace::NodeScratch;

/// Running totals of a back substitution.
#[derive(Clone, Copy)]
struct BTotals {
    /// `Σ eᵀWe` (twice the cost; without `ROBUST` only), in lanes.
    sum: V2,
    /// Twice the cost change (with `ROBUST` only), in lanes, but for the Cauchy kernels' part.
    delta: V2,
    /// The Cauchy kernels' part of twice the cost change.
    log: LogSum,
    gradient: AbsMax,
    step: AbsMax,
}

/// Carry of a back substitution from one node to the next outwards.
#[derive(Clone, Copy)]
struct BCarry {
    /// The inner node's step and trial position.
    dx: V2,
    p: V2,
    /// The inner node's trial gradient, missing only the factor to this node.
    g: V2,
}

/// The state of one side of a back substitution.
struct BSide<'p> {
    /// Its remaining sorted unary factors, innermost node's at the back (lower side) or front.
    unary: &'p [Unary],
    /// Index of the innermost remaining node.
    index: usize,
    inner: BCarry,
    /// No node of this side done yet: the next one's factor completes the middle's gradient.
    first: bool,
}

/// Per-sweep constants of a back substitution.
#[derive(Clone, Copy)]
struct BSettings {
    newton: bool,
    /// Unsorted unary factors, scattered after the sweep (see [`Block::UNSORTED`]).
    scattered: bool,
}

/// The slots of a node after the back substitution of a scattered problem: the node's own
/// between contribution `Ω r` (towards the middle) in `u`, `gain`'s first column zeroed for
/// the unary gradient, the step in `gain`'s second column (the old estimate is in `dx`).
#[inline(always)]
fn scattered_slots(node: &mut NodeScratch, wr: V2, dx: V2) {
    node.u = wr.to_vector();
    node.gain.m11 = 0.0;
    node.gain.m21 = 0.0;
    node.gain.m12 = dx.x;
    node.gain.m22 = dx.y;
}

/// Back-substitute the innermost remaining node of one side (at `estimate`, joined to its
/// inner neighbour by `f`), move it to the trial point and evaluate it there. The gradient of
/// its inner neighbour is complete afterwards: it goes into `totals`, or into `g_mid` for the
/// middle node.
#[inline(always)]
fn b_step<B: Block, const LOWER: bool, const ROBUST: bool>(
    side: &mut BSide<'_>,
    node: &mut NodeScratch,
    f: &Between,
    estimate: &mut Vector2<f64>,
    cfg: &BSettings,
    totals: &mut BTotals,
    g_mid: &mut V2,
) {
    let inner = side.inner;
    // Δxᵢ = uᵢ + Gᵢ Δx_{i±1}
    let dx = B::back_step(node, inner.dx);
    totals.step.push(dx);
    let x = V2::from_vector(estimate);
    let p = x.add(dx);
    // Move to the trial point in place; the old estimate goes into the `dx` slot.
    *estimate = p.to_vector();
    save_estimate(node, x);
    let t = node_unary::<B, ROBUST, ROBUST, ROBUST>(
        &mut side.unary,
        &mut totals.log,
        !LOWER,
        side.index,
        p,
        x,
        dx,
        cfg.newton,
    );
    side.index = if LOWER {
        side.index.wrapping_sub(1)
    } else {
        side.index.wrapping_add(1)
    };
    let omega = B::information(&f.information);
    let delta = V2::from_vector(&f.delta);
    let r = if LOWER {
        inner.p.sub(p).sub(delta)
    } else {
        inner.p.sub(p).add(delta)
    };
    let wr = B::mul(omega, r);
    if !ROBUST {
        totals.sum = totals.sum.add(r.mul(wr)).add(t.rho);
    } else {
        // Change of the factor (module docs).
        let dr = inner.dx.sub(dx);
        let d_between = dr.mul(wr.add(wr).sub(B::mul(omega, dr)));
        totals.delta = totals.delta.add(d_between).add(t.delta);
    }
    if B::UNSORTED && cfg.scattered {
        scattered_slots(node, wr, dx);
    } else if ROBUST {
        B::park(node, &t);
    }
    if side.first {
        *g_mid = g_mid.add(wr);
        side.first = false;
    } else {
        totals.gradient.push(inner.g.add(wr));
    }
    side.inner = BCarry {
        dx,
        p,
        g: t.g.sub(wr),
    };
}

/// Sweep 2: back substitution outwards from the middle, moving `x` to the trial point
/// `x + Δx` in place (keeping the old estimate for [`restore`](super::restore)) and
/// evaluating it there. `cost` is `F(x)`, from which the trial cost of a robust problem is
/// taken (module docs of [`sweep`](crate::sweep)). With `ROBUST` the unary terms at the trial
/// point (with the `hessian` given) are parked for the next elimination, and the cost change
/// is summed. Same requirements as [`eliminate_sweep`](super::eliminate_sweep).
pub(crate) fn back_sweep<B: Block, const ROBUST: bool>(
    problem: &ChainProblem<'_>,
    x: &mut [Vector2<f64>],
    ws: &mut [NodeScratch],
    hessian: RobustHessian,
    cost: f64,
) -> Trial {
    let nan = Trial {
        cost: f64::NAN,
        delta: f64::NAN,
        max_gradient: f64::NAN,
        max_step: f64::NAN,
    };
    let Some(h) = halves(ws, problem) else {
        return nan;
    };
    let Some((x_lower, x_rest)) = x.split_at_mut_checked(h.m) else {
        return nan;
    };
    let Some((x_mid, x_upper)) = x_rest.split_first_mut() else {
        return nan;
    };
    let scattered = B::UNSORTED && !problem.is_sorted();
    let cfg = BSettings {
        newton: hessian == RobustHessian::Newton,
        scattered,
    };
    let mut totals = BTotals {
        sum: V2::ZERO,
        delta: V2::ZERO,
        log: LogSum::ZERO,
        gradient: AbsMax::ZERO,
        step: AbsMax::ZERO,
    };

    let mid = h.middle;
    let dx_mid = V2::from_vector(&mid.u);
    totals.step.push(dx_mid);
    let x_old_mid = V2::from_vector(x_mid);
    let p_mid = x_old_mid.add(dx_mid);
    *x_mid = p_mid.to_vector();
    save_estimate(mid, x_old_mid);
    let mut cursor = h.middle_unary;
    let t = node_unary::<B, ROBUST, ROBUST, ROBUST>(
        &mut cursor,
        &mut totals.log,
        true,
        h.m,
        p_mid,
        x_old_mid,
        dx_mid,
        cfg.newton,
    );
    if B::UNSORTED && scattered {
        // The middle has no factor of its own towards a middle.
        scattered_slots(mid, V2::ZERO, dx_mid);
    } else if ROBUST {
        B::park(mid, &t);
    }
    totals.sum = totals.sum.add(t.rho);
    totals.delta = totals.delta.add(t.delta);
    let start = BCarry {
        dx: dx_mid,
        p: p_mid,
        g: V2::ZERO,
    };
    let mut g_mid = t.g;

    let mut lo = BSide {
        unary: h.lower_unary,
        index: h.m.wrapping_sub(1),
        inner: start,
        first: true,
    };
    let mut hi = BSide {
        unary: h.upper_unary,
        index: h.m + 1,
        inner: start,
        first: true,
    };
    let mut lo_steps = h
        .lower
        .iter_mut()
        .rev()
        .zip(h.lower_between.iter().rev())
        .zip(x_lower.iter_mut().rev());
    let hi_steps = h
        .upper
        .iter_mut()
        .zip(h.upper_between)
        .zip(x_upper.iter_mut());
    // One node of each side per turn: the processor overlaps the two sides' latencies.
    let (t, g) = (&mut totals, &mut g_mid);
    for ((hi_node, hi_f), hi_x) in hi_steps {
        let Some(((lo_node, lo_f), lo_x)) = lo_steps.next() else {
            break;
        };
        b_step::<B, true, ROBUST>(&mut lo, lo_node, lo_f, lo_x, &cfg, t, g);
        b_step::<B, false, ROBUST>(&mut hi, hi_node, hi_f, hi_x, &cfg, t, g);
    }
    for ((node, f), x) in lo_steps {
        b_step::<B, true, ROBUST>(&mut lo, node, f, x, &cfg, t, g);
    }
    // The outermost nodes have no factor beyond them: their gradients are complete.
    if !lo.first {
        totals.gradient.push(lo.inner.g);
    }
    if !hi.first {
        totals.gradient.push(hi.inner.g);
    }
    totals.gradient.push(g_mid);
    let mut max_gradient = totals.gradient.get();
    if scattered {
        let (sum, delta, g) =
            scatter_after_back_sweep::<B, ROBUST>(problem, x, ws, cfg.newton, &mut totals.log);
        totals.sum = totals.sum.add(sum);
        totals.delta = totals.delta.add(delta);
        max_gradient = g;
    }
    let log = totals.log.get();
    let delta = 0.5 * (totals.delta.total() + log);
    Trial {
        cost: if ROBUST {
            cost + delta
        } else {
            0.5 * (totals.sum.total() + log)
        },
        delta,
        max_gradient,
        max_step: totals.step.get(),
    }
}

/// The largest component of the step that the elimination left in `ws` gives (the back
/// substitution `Δx_m = u_m`, `Δxᵢ = uᵢ + Gᵢ Δx_{i±1}` of the module docs), without taking the
/// step or evaluating anything: a pass of one multiply-add per node and lane, for the solver's
/// test of whether the step is worth the evaluating sweep. NaN if any component is NaN or
/// infinite, or if `ws` is empty.
pub(crate) fn predicted_step<B: Block>(ws: &[NodeScratch]) -> f64 {
    let m = ws.len() / 2;
    let (Some(lower), Some((mid, upper))) =
        (ws.get(..m), ws.get(m..).and_then(|r| r.split_first()))
    else {
        return f64::NAN;
    };
    let dx_mid = V2::from_vector(&mid.u);
    let mut step = AbsMax::ZERO;
    step.push(dx_mid);
    let mut dx = dx_mid;
    for node in lower.iter().rev() {
        dx = B::back_step(node, dx);
        step.push(dx);
    }
    dx = dx_mid;
    for node in upper {
        dx = B::back_step(node, dx);
        step.push(dx);
    }
    step.get()
}
