//! The two fused sweeps that make up one solver iteration.
//!
//! Each iteration touches every node exactly twice:
//!
//! 1. **Eliminate** (ends → middle, `eliminate_sweep`): at each node, evaluate its unary
//!    factors and the between factor towards the middle, form `gᵢ` and `Aᵢ` in registers
//!    (the contribution of the between factor on the outer side arrives as a carry from the
//!    previous step), and eliminate the node at once (see
//!    [`block_tridiagonal`](crate::block_tridiagonal) for the recursion). Nothing but the
//!    elimination results `Gᵢ`, `uᵢ` is stored: `A` and `g` never reach memory.
//! 2. **Back-substitute** (middle → ends, `back_sweep`): compute `Δxᵢ`, and evaluate the trial
//!    point `x + Δx` on the fly: its cost, the cost change factor by factor, and the gradient,
//!    each node's gradient being complete one step after its step is known.
//!
//! Fusing linearisation with elimination needs each node's unary factors at hand when the
//! sweep reaches it, which is why [`ChainProblem`] prefers unary factors
//! sorted by node: the sweeps then walk the unary slice with a cursor from each end.
//! Unsorted factors are supported by scattering their terms in extra passes (one before the
//! elimination, into the node's `u`/`gain` slots that the elimination reads before it
//! overwrites them; one after the back substitution, followed by a gradient assembly pass).
//! That was the first design for all inputs: it touches each node's memory four times per
//! iteration instead of two, and is about 1.5–2× slower on the benchmark chain.

use nalgebra::{Matrix2, Vector2};

use crate::block_tridiagonal::{NotPositiveDefinite, pivot};
use crate::factors::{Between, Unary};
use crate::kernel::RobustHessian;
use crate::problem::ChainProblem;
use crate::sym2::Sym2;
use crate::workspace::NodeScratch;

/// The chain split for the twisted order: lower nodes `0..m` (swept upwards towards `m`),
/// the middle node `m`, upper nodes `m+1..n` (swept downwards), with their between factors
/// (`between[0..m]` and `between[m..n−1]`) and their unary factors.
struct Halves<'w, 'p> {
    m: usize,
    lower: &'w mut [NodeScratch],
    middle: &'w mut NodeScratch,
    upper: &'w mut [NodeScratch],
    lower_between: &'p [Between],
    upper_between: &'p [Between],
    lower_unary: &'p [Unary],
    middle_unary: &'p [Unary],
    upper_unary: &'p [Unary],
}

/// `None` only if `ws` and the problem disagree in length, which the callers exclude.
fn halves<'w, 'p>(ws: &'w mut [NodeScratch], problem: &ChainProblem<'p>) -> Option<Halves<'w, 'p>> {
    let m = ws.len() / 2;
    let (lower, rest) = ws.split_at_mut(m);
    let (middle, upper) = rest.split_first_mut()?;
    let between = problem.between();
    // Unsorted factors are scattered in separate passes instead; the sweeps then see none.
    let unary = if problem.is_sorted() {
        problem.unary()
    } else {
        &[]
    };
    let lo_end = unary.partition_point(|f| f.node < m);
    let mid_end = unary.partition_point(|f| f.node <= m);
    let (lower_unary, rest) = unary.split_at_checked(lo_end)?;
    let (middle_unary, upper_unary) = rest.split_at_checked(mid_end.checked_sub(lo_end)?)?;
    Some(Halves {
        m,
        lower,
        middle,
        upper,
        lower_between: between.get(..m)?,
        upper_between: between.get(m..)?,
        lower_unary,
        middle_unary,
        upper_unary,
    })
}

/// The factors of `node` at the front of a sorted slice; advances the slice past them.
#[inline(always)]
fn take_front<'p>(slice: &mut &'p [Unary], node: usize) -> &'p [Unary] {
    let k = slice.iter().take_while(|f| f.node == node).count();
    let (mine, rest) = slice.split_at_checked(k).unwrap_or((&[], slice));
    *slice = rest;
    mine
}

/// The factors of `node` at the back of a sorted slice; shortens the slice before them.
#[inline(always)]
fn take_back<'p>(slice: &mut &'p [Unary], node: usize) -> &'p [Unary] {
    let k = slice.iter().rev().take_while(|f| f.node == node).count();
    let (rest, mine) = slice
        .split_at_checked(slice.len().saturating_sub(k))
        .unwrap_or((slice, &[]));
    *slice = rest;
    mine
}

/// `max(m, |v.x|, |v.y|)`, propagating NaN (so that a NaN never passes a convergence test):
/// `f64::max` would silently drop it.
#[inline(always)]
fn max_abs(m: &mut f64, v: &Vector2<f64>) {
    for c in [v.x.abs(), v.y.abs()] {
        // Once `m` is NaN, `c > m` is false and NaN sticks.
        if c > *m || c.is_nan() {
            *m = c;
        }
    }
}

/// Sums over a node's unary factors.
#[derive(Clone, Copy)]
struct UnaryTerms {
    g: Vector2<f64>,
    a: Sym2,
    rho: f64,
    delta: f64,
}

/// Gradient, Hessian (if `HESSIAN`), `Σ ρ` and (if `DELTA`) `Σ (ρ(s') − ρ(s))` of the unary
/// factors of one node at `p`; `x_old`, `dx` are the point and step the change refers to.
#[inline(always)]
fn unary_terms<const HESSIAN: bool, const DELTA: bool>(
    factors: &[Unary],
    p: &Vector2<f64>,
    x_old: &Vector2<f64>,
    dx: &Vector2<f64>,
    newton: bool,
) -> UnaryTerms {
    let mut t = UnaryTerms {
        g: Vector2::zeros(),
        a: Sym2::ZERO,
        rho: 0.0,
        delta: 0.0,
    };
    for f in factors {
        let e = p - f.target;
        let w = Sym2::from_matrix(&f.information);
        let we = w.mul_vec(&e);
        let s = e.dot(&we);
        let (rho, weight, beta) = if newton {
            f.kernel.rho_weight_curvature(s)
        } else {
            let (rho, weight) = f.kernel.rho_and_weight(s);
            (rho, weight, 0.0)
        };
        t.rho += rho;
        t.g += we * weight;
        if HESSIAN {
            t.a = t.a.add(w.scale(weight));
            if beta != 0.0 {
                t.a = t.a.add(Sym2 {
                    a: beta * we.x * we.x,
                    b: beta * we.x * we.y,
                    c: beta * we.y * we.y,
                });
            }
        }
        if DELTA {
            let e_old = x_old - f.target;
            let ds = dx.dot(&w.mul_vec(&(2.0 * e_old + dx)));
            t.delta += f.kernel.rho_difference(w.quad(&e_old), ds, s);
        }
    }
    t
}

/// Settings of one elimination sweep.
#[derive(Clone, Copy)]
pub(crate) struct Elimination {
    /// Levenberg-Marquardt damping `λ`.
    pub lambda: f64,
    /// Linearise at `x + dx` (an accepted step not yet folded into `x`) instead of `x`.
    pub pending: bool,
    /// Hessian of robust factors.
    pub hessian: RobustHessian,
    /// The unary terms at the linearisation point were parked in the nodes' `u`/`gain` slots
    /// by the previous [`back_sweep`] (which evaluated them at its trial point, with the same
    /// Hessian type): read them instead of evaluating the factors a second time.
    pub reuse: bool,
}

/// What an elimination sweep found at the linearisation point.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Linearised {
    pub cost: f64,
    pub max_gradient: f64,
    /// `Err` if a pivot was not positive definite (then `G`, `u` are incomplete, but `cost`
    /// and `max_gradient` are still right: the sweep goes on evaluating).
    pub factorised: Result<(), NotPositiveDefinite>,
}

/// Carry of an elimination sweep from one node to the next towards the middle.
#[derive(Clone, Copy)]
struct ECarry {
    /// The outer between factor's gradient contribution `Ω r` to this node.
    wr: Vector2<f64>,
    /// The outer between factor's information `Ω`.
    omega: Sym2,
    /// `Ω G` of the outer node (`Ω D⁻¹ Ω`).
    coupling: Sym2,
    /// `u` of the outer node.
    u: Vector2<f64>,
}

const E_START: ECarry = ECarry {
    wr: Vector2::new(0.0, 0.0),
    omega: Sym2::ZERO,
    coupling: Sym2::ZERO,
    u: Vector2::new(0.0, 0.0),
};

#[inline(always)]
fn position(node: &NodeScratch, pending: bool) -> Vector2<f64> {
    if pending { node.x + node.dx } else { node.x }
}

/// Running totals of a sweep.
#[derive(Clone, Copy)]
struct Totals {
    sum: f64,
    delta: f64,
    max_gradient: f64,
    failed: bool,
    /// Unary terms were scattered into the nodes' `u` / `gain` slots beforehand.
    scattered: bool,
}

/// The unary terms that [`scatter_for_elimination`] parked in a node's `u` (gradient) and
/// `gain` (Hessian, upper triangle) slots, which the elimination step overwrites only after
/// reading them.
#[inline(always)]
fn scattered_terms(node: &NodeScratch) -> UnaryTerms {
    UnaryTerms {
        g: node.u,
        a: Sym2 {
            a: node.gain.m11,
            b: node.gain.m12,
            c: node.gain.m22,
        },
        rho: 0.0,
        delta: 0.0,
    }
}

/// Park a node's unary terms for the next elimination sweep (the inverse of
/// [`scattered_terms`]); `u` and `gain` have been consumed by then.
#[inline(always)]
fn park_terms(node: &mut NodeScratch, t: &UnaryTerms) {
    node.u = t.g;
    node.gain = Matrix2::new(t.a.a, t.a.b, 0.0, t.a.c);
}

/// For unsorted unary factors: accumulate each node's unary gradient and Hessian into its `u`
/// and `gain` slots (see [`scattered_terms`]). Returns `Σ ρ`.
fn scatter_for_elimination(
    problem: &ChainProblem<'_>,
    ws: &mut [NodeScratch],
    cfg: &Elimination,
) -> f64 {
    for node in ws.iter_mut() {
        node.u = Vector2::zeros();
        node.gain = Matrix2::zeros();
    }
    let newton = cfg.hessian == RobustHessian::Newton;
    let mut sum = 0.0;
    for f in problem.unary() {
        // Validated at construction: every index is in range.
        if let Some(node) = ws.get_mut(f.node) {
            let p = position(node, cfg.pending);
            let t = unary_terms::<true, false>(
                core::slice::from_ref(f),
                &p,
                &p,
                &Vector2::zeros(),
                newton,
            );
            sum += t.rho;
            node.u += t.g;
            node.gain.m11 += t.a.a;
            node.gain.m12 += t.a.b;
            node.gain.m22 += t.a.c;
        }
    }
    sum
}

/// For unsorted unary factors, after [`back_sweep`] left each node's own between contribution
/// `Ω r` in `u` and zeroed `gain`: scatter the unary terms at the trial point (gradient into
/// `gain`'s first column), then assemble each node's gradient and return
/// `(Σ ρ, Σ Δρ, max |g|)`.
fn scatter_after_back_sweep<const DELTA: bool>(
    problem: &ChainProblem<'_>,
    ws: &mut [NodeScratch],
    newton: bool,
) -> (f64, f64, f64) {
    let mut sum = 0.0;
    let mut delta = 0.0;
    for f in problem.unary() {
        if let Some(node) = ws.get_mut(f.node) {
            let p = node.x + node.dx;
            let t = unary_terms::<false, DELTA>(
                core::slice::from_ref(f),
                &p,
                &node.x,
                &node.dx,
                newton,
            );
            sum += t.rho;
            delta += t.delta;
            node.gain.m11 += t.g.x;
            node.gain.m21 += t.g.y;
        }
    }
    // gᵢ = unaryᵢ − Ω rᵢ (own factor, towards the middle) + the factors of the outer
    // neighbours pointing at i: node i−1 if it is on the lower side, i+1 if on the upper.
    let m = ws.len() / 2;
    let mut max_gradient = 0.0;
    for (i, node) in ws.iter().enumerate() {
        let mut g = Vector2::new(node.gain.m11, node.gain.m21) - node.u;
        if i <= m
            && let Some(prev) = i.checked_sub(1).and_then(|j| ws.get(j))
        {
            g += prev.u;
        }
        if i >= m
            && let Some(next) = ws.get(i + 1)
        {
            g += next.u;
        }
        max_abs(&mut max_gradient, &g);
    }
    (sum, delta, max_gradient)
}

/// One elimination step at `node` (position `p`) towards its inner neighbour at `p_inner`,
/// joined by `f` with residual `r = p_inner − p − sign·δ` (`sign` = +1 on the lower side,
/// where the inner neighbour is `i+1`, and −1 on the upper side, where it is `i−1`).
#[inline(always)]
#[allow(clippy::too_many_arguments)] // an inlined step of one loop, not an API
fn e_step<const MARGINALS: bool>(
    node: &mut NodeScratch,
    p_inner: &Vector2<f64>,
    f: &Between,
    sign: f64,
    unary: &[Unary],
    carry: &ECarry,
    cfg: &Elimination,
    totals: &mut Totals,
) -> ECarry {
    let p = position(node, cfg.pending);
    let newton = cfg.hessian == RobustHessian::Newton;
    let t = if totals.scattered || cfg.reuse {
        scattered_terms(node)
    } else {
        unary_terms::<true, false>(unary, &p, &p, &Vector2::zeros(), newton)
    };
    let omega = Sym2::from_matrix(&f.information);
    let r = p_inner - p - f.delta * sign;
    let wr = omega.mul_vec(&r);
    totals.sum += r.dot(&wr) + t.rho;
    // ∂/∂p of the inner factor is −Ω r; the outer factor's +Ω r arrives in the carry.
    let g = t.g + carry.wr - wr;
    max_abs(&mut totals.max_gradient, &g);
    let a = t.a.add(carry.omega).add(omega);
    let mut next = ECarry {
        wr,
        omega,
        coupling: Sym2::ZERO,
        u: Vector2::zeros(),
    };
    if totals.failed {
        return next;
    }
    let Some((adj, rdet)) = pivot(a, cfg.lambda, carry.coupling) else {
        totals.failed = true;
        return next;
    };
    // Independent of the division: these overlap with it.
    let gain_unscaled = adj.mul_mat(&omega.to_matrix());
    let coupling_unscaled = omega.mul_mat_sym(&gain_unscaled);
    node.gain = gain_unscaled * rdet;
    next.coupling = coupling_unscaled.scale(rdet);
    if MARGINALS {
        store_inverse(node, adj.scale(rdet));
    } else {
        let y = carry.omega.mul_vec(&carry.u) - g;
        let u = adj.mul_vec(&y) * rdet;
        node.u = u;
        next.u = u;
    }
    next
}

/// The marginal computation needs `Dᵢ⁻¹` per node but no step: it is parked in the `dx` and
/// `u` slots, which that computation does not otherwise use.
#[inline(always)]
fn store_inverse(node: &mut NodeScratch, d_inv: Sym2) {
    node.dx = Vector2::new(d_inv.a, d_inv.b);
    node.u = Vector2::new(d_inv.c, 0.0);
}

/// The inverse parked by [`store_inverse`].
#[inline(always)]
pub(crate) fn stored_inverse(node: &NodeScratch) -> Sym2 {
    Sym2 {
        a: node.dx.x,
        b: node.dx.y,
        c: node.u.x,
    }
}

/// Sweep 1: linearise at `x` (or `x + dx` if `pending`) and eliminate towards the middle, which
/// is solved last (its step stored in `u`, its `G` zero). With `MARGINALS`, no right-hand side
/// is formed and each `Dᵢ⁻¹` is parked for [`stored_inverse`].
pub(crate) fn eliminate_sweep<const MARGINALS: bool>(
    problem: &ChainProblem<'_>,
    ws: &mut [NodeScratch],
    cfg: &Elimination,
) -> Linearised {
    let scattered = !problem.is_sorted();
    let pre_sum = if scattered {
        scatter_for_elimination(problem, ws, cfg)
    } else {
        0.0
    };
    let mut totals = Totals {
        sum: pre_sum,
        delta: 0.0,
        max_gradient: 0.0,
        failed: false,
        scattered,
    };
    let Some(h) = halves(ws, problem) else {
        return Linearised {
            cost: f64::NAN,
            max_gradient: f64::NAN,
            factorised: Err(NotPositiveDefinite),
        };
    };
    let n = problem.len();
    let p_mid = position(h.middle, cfg.pending);

    let mut lo_nodes = h.lower.iter_mut();
    let mut lo_between = h.lower_between.iter();
    let mut lo_unary = h.lower_unary;
    let mut lo_index = 0;
    let mut lo_cur = lo_nodes.next();
    let mut lo = E_START;

    let mut hi_nodes = h.upper.iter_mut().rev();
    let mut hi_between = h.upper_between.iter().rev();
    let mut hi_unary = h.upper_unary;
    let mut hi_index = n.saturating_sub(1);
    let mut hi_cur = hi_nodes.next();
    let mut hi = E_START;

    // The two sides are independent recurrences: stepping them alternately in one loop lets
    // the processor overlap their latencies.
    loop {
        let mut progressed = false;
        if let (Some(node), Some(f)) = (lo_cur.take(), lo_between.next()) {
            let next = lo_nodes.next();
            let p_inner = next.as_ref().map_or(p_mid, |q| position(q, cfg.pending));
            let mine = take_front(&mut lo_unary, lo_index);
            lo = e_step::<MARGINALS>(node, &p_inner, f, 1.0, mine, &lo, cfg, &mut totals);
            lo_index += 1;
            lo_cur = next;
            progressed = true;
        }
        if let (Some(node), Some(f)) = (hi_cur.take(), hi_between.next()) {
            let next = hi_nodes.next();
            let p_inner = next.as_ref().map_or(p_mid, |q| position(q, cfg.pending));
            let mine = take_back(&mut hi_unary, hi_index);
            hi = e_step::<MARGINALS>(node, &p_inner, f, -1.0, mine, &hi, cfg, &mut totals);
            hi_index = hi_index.saturating_sub(1);
            hi_cur = next;
            progressed = true;
        }
        if !progressed {
            break;
        }
    }

    // The middle node meets both sides:
    // D_m = A_m + λ diag(A_m) − Ω_{m−1} G_{m−1} − Ω_m G_{m+1}.
    let mid = h.middle;
    let newton = cfg.hessian == RobustHessian::Newton;
    let t = if scattered || cfg.reuse {
        scattered_terms(mid)
    } else {
        unary_terms::<true, false>(h.middle_unary, &p_mid, &p_mid, &Vector2::zeros(), newton)
    };
    totals.sum += t.rho;
    let g = t.g + lo.wr + hi.wr;
    max_abs(&mut totals.max_gradient, &g);
    let a = t.a.add(lo.omega).add(hi.omega);
    if !totals.failed {
        match pivot(a, cfg.lambda, lo.coupling.add(hi.coupling)) {
            Some((adj, rdet)) => {
                mid.gain = Matrix2::zeros();
                if MARGINALS {
                    store_inverse(mid, adj.scale(rdet));
                } else {
                    let y = lo.omega.mul_vec(&lo.u) + hi.omega.mul_vec(&hi.u) - g;
                    mid.u = adj.mul_vec(&y) * rdet;
                }
            }
            None => totals.failed = true,
        }
    }
    let _ = h.m;
    Linearised {
        cost: 0.5 * totals.sum,
        max_gradient: totals.max_gradient,
        factorised: if totals.failed {
            Err(NotPositiveDefinite)
        } else {
            Ok(())
        },
    }
}

/// What a back-substitution sweep found at the trial point.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Trial {
    pub cost: f64,
    /// `F(x + Δx) − F(x)` summed factor by factor (only with `DELTA`, else 0).
    pub delta: f64,
    pub max_gradient: f64,
    /// Largest step component, metres (NaN if any is NaN).
    pub max_step: f64,
}

/// Carry of a back-substitution sweep from one node to the next outwards.
#[derive(Clone, Copy)]
struct BCarry {
    /// The inner node's step, accepted position and trial position.
    dx: Vector2<f64>,
    x: Vector2<f64>,
    p: Vector2<f64>,
    /// The inner node's trial gradient, missing only the factor to this node.
    g: Vector2<f64>,
}

/// One back-substitution step at `node`, whose inner neighbour is described by `inner`.
/// Returns the new carry and the gradient contribution `Ω r'` of the factor between the two to
/// the inner node.
#[inline(always)]
#[allow(clippy::too_many_arguments)] // an inlined step of one loop, not an API
fn b_step<const DELTA: bool>(
    node: &mut NodeScratch,
    inner: &BCarry,
    f: &Between,
    sign: f64,
    unary: &[Unary],
    commit: bool,
    newton: bool,
    totals: &mut Totals,
    max_step: &mut f64,
) -> (BCarry, Vector2<f64>) {
    if commit {
        node.x += node.dx;
    }
    let dx = node.u + node.gain * inner.dx;
    node.dx = dx;
    max_abs(max_step, &dx);
    let x = node.x;
    let p = x + dx;
    let t = unary_terms::<true, DELTA>(unary, &p, &x, &dx, newton);
    let omega = Sym2::from_matrix(&f.information);
    let d = f.delta * sign;
    let r = inner.p - p - d;
    let wr = omega.mul_vec(&r);
    totals.sum += r.dot(&wr) + t.rho;
    if totals.scattered {
        node.u = wr;
        node.gain = Matrix2::zeros();
    } else {
        park_terms(node, &t);
    }
    if DELTA {
        let r_old = inner.x - x - d;
        let dr = inner.dx - dx;
        totals.delta += dr.dot(&omega.mul_vec(&(2.0 * r_old + dr))) + t.delta;
    }
    (
        BCarry {
            dx,
            x,
            p,
            g: t.g - wr,
        },
        wr,
    )
}

/// Sweep 2: back substitution outwards from the middle, folding a pending accepted step into
/// `x` first (`commit`), and evaluating the trial point `x + Δx`.
pub(crate) fn back_sweep<const DELTA: bool>(
    problem: &ChainProblem<'_>,
    ws: &mut [NodeScratch],
    commit: bool,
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
    let newton = hessian == RobustHessian::Newton;
    let scattered = !problem.is_sorted();
    let mut totals = Totals {
        sum: 0.0,
        delta: 0.0,
        max_gradient: 0.0,
        failed: false,
        scattered,
    };
    let mut max_step: f64 = 0.0;

    let mid = h.middle;
    if commit {
        mid.x += mid.dx;
    }
    mid.dx = mid.u;
    if scattered {
        // The middle has no factor of its own towards a middle.
        mid.u = Vector2::zeros();
        mid.gain = Matrix2::zeros();
    }
    max_abs(&mut max_step, &mid.dx);
    let p_mid = mid.x + mid.dx;
    let t = unary_terms::<true, DELTA>(h.middle_unary, &p_mid, &mid.x, &mid.dx, newton);
    if !scattered {
        park_terms(mid, &t);
    }
    totals.sum += t.rho;
    totals.delta += t.delta;
    let start = BCarry {
        dx: mid.dx,
        x: mid.x,
        p: p_mid,
        g: Vector2::zeros(),
    };
    let mut g_mid = t.g;

    let mut lo_nodes = h.lower.iter_mut().rev();
    let mut lo_between = h.lower_between.iter().rev();
    let mut lo_unary = h.lower_unary;
    let mut lo_index = h.m.saturating_sub(1);
    let mut lo = start;
    let mut lo_first = true;

    let mut hi_nodes = h.upper.iter_mut();
    let mut hi_between = h.upper_between.iter();
    let mut hi_unary = h.upper_unary;
    let mut hi_index = h.m + 1;
    let mut hi = start;
    let mut hi_first = true;

    loop {
        let mut progressed = false;
        if let (Some(node), Some(f)) = (lo_nodes.next(), lo_between.next()) {
            let mine = take_back(&mut lo_unary, lo_index);
            let (next, wr) = b_step::<DELTA>(
                node,
                &lo,
                f,
                1.0,
                mine,
                commit,
                newton,
                &mut totals,
                &mut max_step,
            );
            if lo_first {
                g_mid += wr;
                lo_first = false;
            } else {
                max_abs(&mut totals.max_gradient, &(lo.g + wr));
            }
            lo = next;
            lo_index = lo_index.saturating_sub(1);
            progressed = true;
        }
        if let (Some(node), Some(f)) = (hi_nodes.next(), hi_between.next()) {
            let mine = take_front(&mut hi_unary, hi_index);
            let (next, wr) = b_step::<DELTA>(
                node,
                &hi,
                f,
                -1.0,
                mine,
                commit,
                newton,
                &mut totals,
                &mut max_step,
            );
            if hi_first {
                g_mid += wr;
                hi_first = false;
            } else {
                max_abs(&mut totals.max_gradient, &(hi.g + wr));
            }
            hi = next;
            hi_index += 1;
            progressed = true;
        }
        if !progressed {
            break;
        }
    }
    // The outermost nodes have no factor beyond them: their gradients are complete.
    if !lo_first {
        max_abs(&mut totals.max_gradient, &lo.g);
    }
    if !hi_first {
        max_abs(&mut totals.max_gradient, &hi.g);
    }
    max_abs(&mut totals.max_gradient, &g_mid);
    if scattered {
        let (sum, delta, max_gradient) = scatter_after_back_sweep::<DELTA>(problem, ws, newton);
        totals.sum += sum;
        totals.delta += delta;
        totals.max_gradient = max_gradient;
    }
    Trial {
        cost: 0.5 * totals.sum,
        delta: 0.5 * totals.delta,
        max_gradient: totals.max_gradient,
        max_step,
    }
}
