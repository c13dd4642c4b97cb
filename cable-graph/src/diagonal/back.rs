//! Sweep 2 of the decoupled path: back substitution outwards, at the trial point.

use super::{gain_of, node_unary, park, total};
use crate::factors::{Between, Unary};
use crate::kernel::RobustHessian;
use crate::lanes::{AbsMax, VecL};
use crate::problem::ChainProblem;
use crate::sweep::{Trial, halves};
use crate::workspace::NodeScratch;
use nalgebra::Vector2;

/// Running totals of a back substitution.
#[derive(Clone, Copy)]
struct BTotals {
    /// `Σ eᵀWe` (twice the cost), in lanes (see [`Terms`]).
    sum: VecL<f64>,
    /// Twice the cost change (with `ROBUST` only), in lanes.
    delta: VecL<f64>,
    gradient: AbsMax<f64>,
    step: AbsMax<f64>,
}

/// Carry of a back substitution from one node to the next outwards.
#[derive(Clone, Copy)]
struct BCarry {
    /// The inner node's step and trial position.
    dx: VecL<f64>,
    p: VecL<f64>,
    /// The inner node's trial gradient, missing only the factor to this node.
    g: VecL<f64>,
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

/// Back-substitute the innermost remaining node of one side (at `x`, joined to its inner
/// neighbour by `f`) and evaluate it at the trial point. The gradient of its inner neighbour
/// is complete afterwards: it goes into `totals`, or into `g_mid` for the middle node.
#[inline(always)]
fn b_step<const LOWER: bool, const ROBUST: bool>(
    side: &mut BSide<'_>,
    node: &mut NodeScratch,
    f: &Between,
    estimate: &mut Vector2<f64>,
    newton: bool,
    totals: &mut BTotals,
    g_mid: &mut VecL<f64>,
) {
    let inner = side.inner;
    // Δxᵢ = uᵢ + Gᵢ Δx_{i±1}
    let dx = VecL::from_vector(&node.u).add(gain_of(node).mul(inner.dx));
    node.dx = dx.to_vector();
    totals.step.push(dx);
    let x = VecL::from_vector(estimate);
    let p = x.add(dx);
    // Move to the trial point in place; `Gᵢ`, just used, makes room for the old estimate.
    *estimate = p.to_vector();
    save_estimate(node, x);
    let t =
        node_unary::<ROBUST, ROBUST, ROBUST>(&mut side.unary, !LOWER, side.index, p, x, dx, newton);
    side.index = if LOWER {
        side.index.wrapping_sub(1)
    } else {
        side.index.wrapping_add(1)
    };
    let omega = VecL::diagonal(&f.information);
    let delta = VecL::from_vector(&f.delta);
    let r = if LOWER {
        inner.p.sub(p).sub(delta)
    } else {
        inner.p.sub(p).add(delta)
    };
    let wr = omega.mul(r);
    if !ROBUST {
        totals.sum = totals.sum.add(r.mul(wr)).add(t.rho);
    } else {
        park(node, &t);
        // Change of the factor, with r = r_old + Δr at the trial point:
        // rᵀΩr − r_oldᵀΩr_old = Δrᵀ Ω (r_old + r) = Δrᵀ (2 Ω r − Ω Δr).
        let dr = inner.dx.sub(dx);
        let d_between = dr.mul(wr.add(wr).sub(omega.mul(dr)));
        totals.delta = totals.delta.add(d_between).add(t.delta);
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

/// Keep a node's estimate before the step in `gain`'s first column (see [`restore`]).
#[inline(always)]
fn save_estimate(node: &mut NodeScratch, x: VecL<f64>) {
    node.gain.m11 = x.x;
    node.gain.m21 = x.y;
}

/// Undo a [`back_sweep`]'s move to the trial point: `x ← x_old`, bit for bit (the solver calls
/// it for a step it does not accept; the next elimination overwrites the saved copies).
pub(crate) fn restore(x: &mut [Vector2<f64>], ws: &[NodeScratch]) {
    for (x, s) in x.iter_mut().zip(ws) {
        *x = Vector2::new(s.gain.m11, s.gain.m21);
    }
}

/// Sweep 2 on the decoupled path: back substitution outwards from the middle, evaluating the
/// trial point `x + Δx` (the counterpart of the general `back_sweep`, same requirements as
/// [`eliminate_sweep`]). Unlike that one it moves `x` to the trial point in place, keeping the
/// old estimate for [`restore`], so that no separate pass folds an accepted step in. With
/// `ROBUST` the unary terms at the trial point (with the `hessian` given) are parked for the
/// next elimination, and the cost change is summed.
pub(crate) fn back_sweep<const ROBUST: bool>(
    problem: &ChainProblem<'_>,
    x: &mut [Vector2<f64>],
    ws: &mut [NodeScratch],
    hessian: RobustHessian,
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
    let newton = hessian == RobustHessian::Newton;
    let mut totals = BTotals {
        sum: VecL::zero(),
        delta: VecL::zero(),
        gradient: AbsMax::zero(),
        step: AbsMax::zero(),
    };

    let mid = h.middle;
    mid.dx = mid.u;
    let dx_mid = VecL::from_vector(&mid.dx);
    totals.step.push(dx_mid);
    let x_old_mid = VecL::from_vector(x_mid);
    let p_mid = x_old_mid.add(dx_mid);
    *x_mid = p_mid.to_vector();
    save_estimate(mid, x_old_mid);
    let x_mid = x_old_mid;
    let mut cursor = h.middle_unary;
    let t =
        node_unary::<ROBUST, ROBUST, ROBUST>(&mut cursor, true, h.m, p_mid, x_mid, dx_mid, newton);
    if ROBUST {
        park(mid, &t);
    }
    totals.sum = totals.sum.add(t.rho);
    totals.delta = totals.delta.add(t.delta);
    // With ROBUST, `t.rho` and the sum stay 0: the cost is F(x) + ΔF (below).
    let start = BCarry {
        dx: dx_mid,
        p: p_mid,
        g: VecL::zero(),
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
    // One side after the other: unlike the elimination, the back substitution has no long
    // serial latency (one multiply-add per node), and one side's state fits the registers.
    let lo_steps = h
        .lower
        .iter_mut()
        .rev()
        .zip(h.lower_between.iter().rev())
        .zip(x_lower.iter_mut().rev());
    for ((node, f), x) in lo_steps {
        b_step::<true, ROBUST>(&mut lo, node, f, x, newton, &mut totals, &mut g_mid);
    }
    for ((node, f), x) in h
        .upper
        .iter_mut()
        .zip(h.upper_between)
        .zip(x_upper.iter_mut())
    {
        b_step::<false, ROBUST>(&mut hi, node, f, x, newton, &mut totals, &mut g_mid);
    }
    // The outermost nodes have no factor beyond them: their gradients are complete.
    if !lo.first {
        totals.gradient.push(lo.inner.g);
    }
    if !hi.first {
        totals.gradient.push(hi.inner.g);
    }
    totals.gradient.push(g_mid);
    Trial {
        cost: if ROBUST {
            f64::NAN
        } else {
            0.5 * total(totals.sum)
        },
        delta: 0.5 * total(totals.delta),
        max_gradient: totals.gradient.get(),
        max_step: totals.step.get(),
    }
}
