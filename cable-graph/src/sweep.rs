//! The two fused sweeps that make up one solver iteration.
//!
//! Each iteration touches every node exactly twice:
//!
//! 1. **Eliminate** (ends → middle, `eliminate_sweep`, in the private `eliminate` module with
//!    its step equations): at each node, evaluate its unary
//!    factors and the between factor towards the middle, form `gᵢ` and `Aᵢ` in registers
//!    (the contribution of the between factor on the outer side arrives as a carry from the
//!    previous step), and eliminate the node at once (see
//!    [`block_tridiagonal`](crate::block_tridiagonal) for the recursion). Nothing but the
//!    elimination results `Gᵢ`, `uᵢ` is stored: `A` and `g` never reach memory.
//! 2. **Back-substitute** (middle → ends, `back_sweep`): compute `Δxᵢ`, and evaluate the trial
//!    point `x + Δx` on the fly: its cost, the cost change factor by factor, and the gradient,
//!    each node's gradient being complete one step after its step is known.
//!
//! The estimate `x` is the caller's node slice itself; the workspace holds only `Δx`, `G`
//! and `u` per node. Both sweeps only read `x` (so the first sweep can double as the check
//! that the caller's nodes are finite, see [`Solver::solve`](crate::Solver::solve)); an
//! accepted step is folded into `x` by `fold_step`, a streaming pass, just before the next
//! elimination or at the end of the solve.
//!
//! Fusing linearisation with elimination needs each node's unary factors at hand when the
//! sweep reaches it, which is why [`ChainProblem`] prefers unary factors
//! sorted by node: the sweeps then walk the unary slice with a cursor from each end.
//! Unsorted factors are supported by scattering their terms in extra passes (one before the
//! elimination, into the node's `u`/`gain` slots that the elimination reads before it
//! overwrites them; one after the back substitution, followed by a gradient assembly pass).
//! That was the first design for all inputs: it touches each node's memory four times per
//! iteration instead of two, and is about 1.5–2× slower on the benchmark chain.
//!
//! When every information matrix is diagonal and the unary factors are sorted, the solver
//! runs the scalar counterparts of both sweeps instead (the private `diagonal` module: the
//! same order and results, `x` and `y` as two SIMD lanes; see
//! [`ChainProblem::is_diagonal`]). Its back substitution moves `x` to the trial point in place
//! (keeping the old estimate for a rejected step), so that path has no `fold_step` pass.
//!
//! Both sweeps are generic over `ROBUST`: without robust kernels (`!problem.is_robust()`)
//! every unary factor is quadratic, so the kernel dispatch, the factor-by-factor cost change
//! and the parking of unary terms for the next sweep are compiled out.

use nalgebra::{Matrix2, Vector2};

pub(crate) use crate::eliminate::{Elimination, eliminate_sweep, stored_inverse};
use crate::factors::{Between, Unary};
use crate::kernel::RobustHessian;
use crate::lanes::AbsMax;
use crate::problem::ChainProblem;
use crate::sym2::Sym2;
use crate::workspace::NodeScratch;

/// Remove the front (`front`) or back element of a slice cursor and return it.
#[inline(always)]
fn pop<'a, T>(s: &mut &'a [T], front: bool) -> Option<&'a T> {
    let (item, rest) = if front {
        s.split_first()?
    } else {
        s.split_last()?
    };
    *s = rest;
    Some(item)
}

/// The front (`front`) or back element of a slice.
#[inline(always)]
fn peek<T>(s: &[T], front: bool) -> Option<&T> {
    if front { s.first() } else { s.last() }
}

/// The chain split for the twisted order: lower nodes `0..m` (swept upwards towards `m`),
/// the middle node `m`, upper nodes `m+1..n` (swept downwards), with their between factors
/// (`between[0..m]` and `between[m..n−1]`) and their unary factors.
pub(crate) struct Halves<'w, 'p> {
    pub m: usize,
    pub lower: &'w mut [NodeScratch],
    pub middle: &'w mut NodeScratch,
    pub upper: &'w mut [NodeScratch],
    pub lower_between: &'p [Between],
    pub upper_between: &'p [Between],
    pub lower_unary: &'p [Unary],
    pub middle_unary: &'p [Unary],
    pub upper_unary: &'p [Unary],
}

/// `None` only if `ws` and the problem disagree in length, which the callers exclude.
pub(crate) fn halves<'w, 'p>(
    ws: &'w mut [NodeScratch],
    problem: &ChainProblem<'p>,
) -> Option<Halves<'w, 'p>> {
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

/// Sums over a node's unary factors.
#[derive(Clone, Copy)]
pub(crate) struct UnaryTerms {
    pub g: Vector2<f64>,
    pub a: Sym2,
    pub rho: f64,
    pub delta: f64,
}

impl UnaryTerms {
    const ZERO: UnaryTerms = UnaryTerms {
        g: Vector2::new(0.0, 0.0),
        a: Sym2::ZERO,
        rho: 0.0,
        delta: 0.0,
    };
}

/// Add one unary factor at `p` to `t`: gradient `ρ' W e`, Hessian `K` (if `HESSIAN`, module
/// [`problem`](crate::problem)), `ρ(s)` and (if `DELTA`) `ρ(s') − ρ(s)` for the step `dx`
/// from `x_old`. Without `ROBUST` the kernel is known to be quadratic: `ρ(s) = s`, `ρ' = 1`.
#[inline(always)]
fn add_unary<const ROBUST: bool, const HESSIAN: bool, const DELTA: bool>(
    t: &mut UnaryTerms,
    f: &Unary,
    p: &Vector2<f64>,
    x_old: &Vector2<f64>,
    dx: &Vector2<f64>,
    newton: bool,
) {
    let e = p - f.target;
    let w = Sym2::from_matrix(&f.information);
    let we = w.mul_vec(&e);
    let s = e.dot(&we);
    if !ROBUST {
        t.rho += s;
        t.g += we;
        if HESSIAN {
            t.a = t.a.add(w);
        }
        return;
    }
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

/// The unary terms of `node`, whose factors are next at the front (`front`) or back of the
/// sorted cursor; advances the cursor past them.
#[inline(always)]
#[allow(clippy::too_many_arguments)] // an inlined part of one loop, not an API
pub(crate) fn node_unary<const ROBUST: bool, const HESSIAN: bool, const DELTA: bool>(
    cursor: &mut &[Unary],
    front: bool,
    node: usize,
    p: &Vector2<f64>,
    x_old: &Vector2<f64>,
    dx: &Vector2<f64>,
    newton: bool,
) -> UnaryTerms {
    let mut t = UnaryTerms::ZERO;
    while let Some(f) = peek(cursor, front)
        && f.node == node
    {
        add_unary::<ROBUST, HESSIAN, DELTA>(&mut t, f, p, x_old, dx, newton);
        let _ = pop(cursor, front);
    }
    t
}

/// Running totals of a sweep.
#[derive(Clone, Copy)]
struct Totals {
    /// `Σ eᵀWe` (twice the cost).
    sum: f64,
    /// Twice the cost change (back substitution with `ROBUST` only).
    delta: f64,
    gradient: AbsMax<f64>,
}

/// Before the first node.
fn totals_start() -> Totals {
    Totals {
        sum: 0.0,
        delta: 0.0,
        gradient: AbsMax::zero(),
    }
}

/// The unary terms that [`scatter_for_elimination`] or [`park_terms`] left in a node's `u`
/// (gradient) and `gain` (Hessian, upper triangle) slots, which the elimination step
/// overwrites only after reading them.
#[inline(always)]
pub(crate) fn parked_terms(node: &NodeScratch) -> UnaryTerms {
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
/// [`parked_terms`]); `u` and `gain` have been consumed by then.
#[inline(always)]
fn park_terms(node: &mut NodeScratch, t: &UnaryTerms) {
    node.u = t.g;
    node.gain = Matrix2::new(t.a.a, t.a.b, 0.0, t.a.c);
}

/// For unsorted unary factors: accumulate each node's unary gradient and Hessian into its `u`
/// and `gain` slots (see [`parked_terms`]). Returns `Σ ρ`.
pub(crate) fn scatter_for_elimination<const ROBUST: bool>(
    problem: &ChainProblem<'_>,
    x: &[Vector2<f64>],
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
        if let (Some(node), Some(xk)) = (ws.get_mut(f.node), x.get(f.node)) {
            let p = *xk;
            let mut t = UnaryTerms::ZERO;
            add_unary::<ROBUST, true, false>(&mut t, f, &p, &p, &Vector2::zeros(), newton);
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
fn scatter_after_back_sweep<const ROBUST: bool>(
    problem: &ChainProblem<'_>,
    x: &[Vector2<f64>],
    ws: &mut [NodeScratch],
    newton: bool,
) -> (f64, f64, f64) {
    let mut t = UnaryTerms::ZERO;
    for f in problem.unary() {
        if let (Some(node), Some(xk)) = (ws.get_mut(f.node), x.get(f.node)) {
            let p = xk + node.dx;
            let g_before = t.g;
            add_unary::<ROBUST, false, ROBUST>(&mut t, f, &p, xk, &node.dx, newton);
            let g = t.g - g_before;
            node.gain.m11 += g.x;
            node.gain.m21 += g.y;
        }
    }
    // gᵢ = unaryᵢ − Ω rᵢ (own factor, towards the middle) + the factors of the outer
    // neighbours pointing at i: node i−1 if it is on the lower side, i+1 if on the upper.
    let m = ws.len() / 2;
    let mut max_gradient = AbsMax::zero();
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
        max_gradient.push_vector(&g);
    }
    (t.rho, t.delta, max_gradient.get())
}

/// What a back-substitution sweep found at the trial point.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Trial {
    /// `F(x + Δx)`; NaN from the decoupled robust back substitution, whose caller takes
    /// `F(x) + delta` instead.
    pub cost: f64,
    /// `F(x + Δx) − F(x)` summed factor by factor (only with `ROBUST`, else 0).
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
    scattered: bool,
}

/// Back-substitute the innermost remaining node of one side (at `x`, joined to its inner
/// neighbour by `f`) and evaluate it at the trial point. The gradient of its inner neighbour
/// is complete afterwards: it goes into `totals`, or into `g_mid` for the middle node.
#[inline(always)]
#[allow(clippy::too_many_arguments)] // an inlined step of one loop, not an API
fn b_step<const LOWER: bool, const ROBUST: bool>(
    side: &mut BSide<'_>,
    node: &mut NodeScratch,
    f: &Between,
    x: &Vector2<f64>,
    cfg: &BSettings,
    totals: &mut Totals,
    max_step: &mut AbsMax<f64>,
    g_mid: &mut Vector2<f64>,
) {
    let inner = side.inner;
    // Δxᵢ = uᵢ + Gᵢ Δx_{i±1}
    let dx = node.u + node.gain * inner.dx;
    node.dx = dx;
    max_step.push_vector(&dx);
    let p = x + dx;
    let t = node_unary::<ROBUST, ROBUST, ROBUST>(
        &mut side.unary,
        !LOWER,
        side.index,
        &p,
        x,
        &dx,
        cfg.newton,
    );
    side.index = if LOWER {
        side.index.wrapping_sub(1)
    } else {
        side.index.wrapping_add(1)
    };
    let omega = Sym2::from_matrix(&f.information);
    let r = if LOWER {
        inner.p - p - f.delta
    } else {
        inner.p - p + f.delta
    };
    let wr = omega.mul_vec(&r);
    totals.sum += r.dot(&wr) + t.rho;
    if cfg.scattered {
        node.u = wr;
        node.gain = Matrix2::zeros();
    } else if ROBUST {
        park_terms(node, &t);
    }
    if ROBUST {
        // Change of the factor: (r + Δr)ᵀΩ(r + Δr) − rᵀΩr = Δrᵀ Ω (2r + Δr).
        let r_old = if LOWER {
            inner.x - x - f.delta
        } else {
            inner.x - x + f.delta
        };
        let dr = inner.dx - dx;
        totals.delta += dr.dot(&omega.mul_vec(&(2.0 * r_old + dr))) + t.delta;
    }
    if side.first {
        *g_mid += wr;
        side.first = false;
    } else {
        totals.gradient.push_vector(&(inner.g + wr));
    }
    side.inner = BCarry {
        dx,
        x: *x,
        p,
        g: t.g - wr,
    };
}

/// Sweep 2: back substitution outwards from the middle, evaluating the trial point `x + Δx`.
/// With `ROBUST` the unary terms at the trial point (with the `hessian` given) are parked for
/// the next elimination, and the cost change is summed; `ROBUST = false` requires
/// `!problem.is_robust()`.
pub(crate) fn back_sweep<const ROBUST: bool>(
    problem: &ChainProblem<'_>,
    x: &[Vector2<f64>],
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
    let Some((x_lower, x_rest)) = x.split_at_checked(h.m) else {
        return nan;
    };
    let Some((x_mid, x_upper)) = x_rest.split_first() else {
        return nan;
    };
    let scattered = !problem.is_sorted();
    let cfg = BSettings {
        newton: hessian == RobustHessian::Newton,
        scattered,
    };
    let mut totals = totals_start();
    let mut max_step = AbsMax::zero();

    let mid = h.middle;
    mid.dx = mid.u;
    if scattered {
        // The middle has no factor of its own towards a middle.
        mid.u = Vector2::zeros();
        mid.gain = Matrix2::zeros();
    }
    max_step.push_vector(&mid.dx);
    let p_mid = x_mid + mid.dx;
    let mut cursor = h.middle_unary;
    let t = node_unary::<ROBUST, ROBUST, ROBUST>(
        &mut cursor,
        true,
        h.m,
        &p_mid,
        x_mid,
        &mid.dx,
        cfg.newton,
    );
    if ROBUST && !scattered {
        park_terms(mid, &t);
    }
    totals.sum += t.rho;
    totals.delta += t.delta;
    let start = BCarry {
        dx: mid.dx,
        x: *x_mid,
        p: p_mid,
        g: Vector2::zeros(),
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
        .zip(x_lower.iter().rev());
    let hi_steps = h.upper.iter_mut().zip(h.upper_between).zip(x_upper);
    for ((hi_node, hi_f), hi_x) in hi_steps {
        let Some(((lo_node, lo_f), lo_x)) = lo_steps.next() else {
            break;
        };
        let (t, s) = (&mut totals, &mut max_step);
        b_step::<true, ROBUST>(&mut lo, lo_node, lo_f, lo_x, &cfg, t, s, &mut g_mid);
        b_step::<false, ROBUST>(&mut hi, hi_node, hi_f, hi_x, &cfg, t, s, &mut g_mid);
    }
    for ((lo_node, lo_f), lo_x) in lo_steps {
        let (t, s) = (&mut totals, &mut max_step);
        b_step::<true, ROBUST>(&mut lo, lo_node, lo_f, lo_x, &cfg, t, s, &mut g_mid);
    }
    // The outermost nodes have no factor beyond them: their gradients are complete.
    if !lo.first {
        totals.gradient.push_vector(&lo.inner.g);
    }
    if !hi.first {
        totals.gradient.push_vector(&hi.inner.g);
    }
    totals.gradient.push_vector(&g_mid);
    let mut max_gradient = totals.gradient.get();
    if scattered {
        let (sum, delta, g) = scatter_after_back_sweep::<ROBUST>(problem, x, ws, cfg.newton);
        totals.sum += sum;
        totals.delta += delta;
        max_gradient = g;
    }
    Trial {
        cost: 0.5 * totals.sum,
        delta: 0.5 * totals.delta,
        max_gradient,
        max_step: max_step.get(),
    }
}

/// Fold an accepted step into the estimate: `x ← x + Δx`.
pub(crate) fn fold_step(x: &mut [Vector2<f64>], ws: &[NodeScratch]) {
    for (x, s) in x.iter_mut().zip(ws) {
        *x += s.dx;
    }
}
