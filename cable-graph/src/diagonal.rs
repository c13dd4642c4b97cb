//! The decoupled fast path: both sweeps of an iteration when every block of `H` is diagonal.
//!
//! # When it applies
//!
//! In the cable route map and in the benchmark chain every information matrix is diagonal
//! (shape factors `diag(along, lateral)` in the cable frame, isotropic observations and
//! anchors). [`ChainProblem::is_diagonal`] records at construction whether every `Ωᵢ` and
//! every unary `W` has both off-diagonal entries exactly `0.0`. Then, in the normal equations
//! of [`problem`](crate::problem),
//!
//! ```text
//! Aᵢ = Σ K_u + Ω_{i−1} + Ωᵢ  and  −Ωᵢ  are diagonal, so  H = P (Hₓ ⊕ H_y) Pᵀ
//! ```
//!
//! for a permutation `P`: the `x` and the `y` components are two independent scalar
//! tridiagonal systems `Hₓ Δx = −gₓ`, `H_y Δy = −g_y`. The block recursion of
//! [`block_tridiagonal`](crate::block_tridiagonal) then holds entry by entry (every product
//! of diagonal blocks is the lane-wise product, `D⁻¹ = diag(1/Dₓ, 1/D_y)`):
//!
//! ```text
//! Dᵢ = Aᵢ (1 + λ) − Ω_{i∓1} G_{i∓1}      (lane-wise, both lanes x and y)
//! Gᵢ = Ωᵢ / Dᵢ,   uᵢ = (Ω_{i∓1} u_{i∓1} − gᵢ) / Dᵢ,   Δxᵢ = uᵢ + Gᵢ Δx_{i±1}
//! ```
//!
//! which is the scalar Thomas (LDLᵀ) recurrence, run once per lane with `x` and `y` as the
//! two lanes of the same operations: the pairing that the compiler turns into two-wide SIMD
//! (see [`lanes`](crate::lanes)). Each pivot is positive if and only if the corresponding
//! 2×2 pivot of the block recursion is positive definite, so the same factorisation failures
//! are reported. Otherwise the sweeps are those of [`sweep`](crate::sweep), in the same
//! twisted order (both ends towards the middle, then outwards), and they compute the same
//! cost, gradient, step and cost change, with fewer operations: a 2×2 inverse and three 2×2
//! products per node become two reciprocals and four lane-wise products.
//!
//! # Robust kernels
//!
//! The IRLS Hessian `ρ'(s) W` of a unary factor is diagonal with `W`. The Newton Hessian's
//! second-order term `2ρ''(s) (W e)(W e)ᵀ` is not; on this path
//! [`RobustHessian::Newton`] keeps its diagonal `2ρ''(s) diag((We)ₓ², (We)_y²)` and drops its
//! off-diagonal entry, so that the system stays decoupled (see [`kernel`](crate::kernel)).
//! The step is then a quasi-Newton step; the solver's safeguards are unchanged (a step that
//! increases the cost, or a pivot that fails, falls back to IRLS from the same point).
//!
//! With robust kernels the back substitution sums only the cost change `ΔF`, factor by
//! factor, not the cost itself: the solver takes `F(x + Δx) = F(x) + ΔF` (the cost of the
//! accepted estimate is known), which saves the logarithm of `ρ(s)` per robust factor. The
//! robust factors' kernel evaluation is an out-of-line call (`robust_unary`), made for the
//! rare robust factor only.
//!
//! # Storage
//!
//! Per node, `Gᵢ` is diagonal: it is stored in the first column of the `gain` slot
//! (`m₁₁` for `x`, `m₂₁` for `y`, adjacent in memory), `uᵢ` and `Δxᵢ` in their usual slots.
//! Parked unary terms (robust kernels, for the next elimination) use `u` for the gradient
//! and the second column of `gain` for the diagonal Hessian, which the elimination reads
//! before it writes the first column and `u`.
//!
//! The back substitution moves the estimate to the trial point in place, `x ← x + Δx`, and
//! keeps the old `x` in the first column of `gain` (whose `Gᵢ` it has just used), so an
//! accepted step needs no separate folding pass; the solver calls `restore` for a step it
//! rejects, which puts the old estimate back bit for bit.
//!
//! The path needs unary factors sorted by node ([`ChainProblem::is_sorted`]); unsorted
//! problems take the general path.

use nalgebra::Vector2;

use crate::block_tridiagonal::NotPositiveDefinite;
use crate::eliminate::{Elimination, Linearised};
use crate::factors::{Between, Unary};
use crate::kernel::{Kernel, RobustHessian};
use crate::lanes::{AbsMax, VecL};
use crate::problem::ChainProblem;
use crate::sweep::{Trial, halves};
use crate::workspace::NodeScratch;

/// Sums over a node's unary factors: gradient, diagonal Hessian, `ρ` and `Δρ`. The two sums
/// are kept as lanes whose total is the sum (a quadratic factor's `eᵀWe` lane by lane, a
/// robust one's `ρ` in the `x` lane), so that the horizontal addition is made once per sweep.
#[derive(Clone, Copy)]
struct Terms {
    g: VecL<f64>,
    a: VecL<f64>,
    rho: VecL<f64>,
    delta: VecL<f64>,
}

impl Terms {
    #[inline(always)]
    fn zero() -> Self {
        Terms {
            g: VecL::zero(),
            a: VecL::zero(),
            rho: VecL::zero(),
            delta: VecL::zero(),
        }
    }
}

/// `(v, 0)`: a scalar sum in the `x` lane.
#[inline(always)]
fn in_x(v: f64) -> VecL<f64> {
    VecL { x: v, y: 0.0 }
}

/// The total of the lanes.
#[inline(always)]
fn total(v: VecL<f64>) -> f64 {
    v.x + v.y
}

/// Add one unary factor at `p` to `t`: gradient `ρ' W e`, diagonal Hessian (if `HESSIAN`):
/// `ρ' W` plus, for Newton, `2ρ'' diag((We)ₓ², (We)_y²)` (module docs), `ρ(s)` and (if
/// `DELTA`) `ρ(s') − ρ(s)` for the step `dx` from `x_old`. Without `ROBUST` the kernel is
/// known to be quadratic. `W = diag(w)`, so `We = w ∘ e` and `s = e · (w ∘ e)`.
#[inline(always)]
fn add_unary<const ROBUST: bool, const HESSIAN: bool, const DELTA: bool>(
    t: &mut Terms,
    f: &Unary,
    p: VecL<f64>,
    x_old: VecL<f64>,
    dx: VecL<f64>,
    newton: bool,
) {
    let w = VecL::diagonal(&f.information);
    let z = VecL::from_vector(&f.target);
    let e = p.sub(z);
    let we = w.mul(e);
    // A quadratic factor (every factor without `ROBUST`): ρ(s) = s, ρ' = 1, ρ'' = 0, all in
    // lanes; the kernel's scalar path is only for the robust ones.
    if !ROBUST || f.kernel == Kernel::Quadratic {
        // A robust back substitution takes the cost from the cost change (`back_sweep`).
        if !(ROBUST && DELTA) {
            t.rho = t.rho.add(e.mul(we));
        }
        t.g = t.g.add(we);
        if HESSIAN {
            t.a = t.a.add(w);
        }
        if DELTA {
            // s' − s = Δxᵀ W (2 e_old + Δx) = Δxᵀ W (e_old + e), lane by lane.
            let e_old = x_old.sub(z);
            t.delta = t.delta.add(dx.mul(w.mul(e_old.add(e))));
        }
        return;
    }
    robust_unary::<HESSIAN, DELTA>(t, f, e, x_old.sub(z), dx, newton);
}

/// The robust-kernel part of [`add_unary`], for a factor with residual `e` at the trial point
/// and `e_old` at `x_old`. Out of line: the kernels call `libm` (`log1p`, `sqrt`), and a call
/// inside the sweep loop would make the compiler keep the loop's whole state on the stack
/// (every SIMD register is caller-saved); here only the rare robust factor pays for it.
#[inline(never)]
fn robust_unary<const HESSIAN: bool, const DELTA: bool>(
    t: &mut Terms,
    f: &Unary,
    e: VecL<f64>,
    e_old: VecL<f64>,
    dx: VecL<f64>,
    newton: bool,
) {
    let w = VecL::diagonal(&f.information);
    let we = w.mul(e);
    let s = e.dot(we);
    let (weight, beta) = if DELTA {
        // The back substitution needs no ρ (module docs): no logarithm here.
        f.kernel.weight_curvature(s, newton)
    } else {
        let (rho, weight, beta) = f.kernel.rho_weight_curvature(s);
        t.rho = t.rho.add(in_x(rho));
        (weight, if newton { beta } else { 0.0 })
    };
    t.g = t.g.add(we.scale(weight));
    if HESSIAN {
        // β = 0 (IRLS) adds exactly +0.
        t.a = t.a.add(w.scale(weight)).add(we.mul(we).scale(beta));
    }
    if DELTA {
        // s' − s = Δxᵀ W (2 e_old + Δx), without cancellation.
        let ds = dx.dot(w.mul(e_old.add(e_old).add(dx)));
        let d_rho = f.kernel.rho_difference(e_old.dot(w.mul(e_old)), ds, s);
        t.delta = t.delta.add(in_x(d_rho));
    }
}

/// The unary terms of `node`, whose factors are next at the front (`front`) or back of the
/// sorted cursor; advances the cursor past them.
#[inline(always)]
#[allow(clippy::too_many_arguments)] // an inlined part of one loop, not an API
fn node_unary<const ROBUST: bool, const HESSIAN: bool, const DELTA: bool>(
    cursor: &mut &[Unary],
    front: bool,
    node: usize,
    p: VecL<f64>,
    x_old: VecL<f64>,
    dx: VecL<f64>,
    newton: bool,
) -> Terms {
    let mut t = Terms::zero();
    loop {
        let next = if front {
            cursor.split_first()
        } else {
            cursor.split_last()
        };
        let Some((f, rest)) = next else { break };
        if f.node != node {
            break;
        }
        *cursor = rest;
        add_unary::<ROBUST, HESSIAN, DELTA>(&mut t, f, p, x_old, dx, newton);
    }
    t
}

/// The unary terms parked by [`park`]: gradient in `u`, diagonal Hessian in `gain`'s second
/// column (module docs).
#[inline(always)]
fn parked(node: &NodeScratch) -> Terms {
    Terms {
        g: VecL::from_vector(&node.u),
        a: VecL {
            x: node.gain.m12,
            y: node.gain.m22,
        },
        rho: VecL::zero(),
        delta: VecL::zero(),
    }
}

/// Park a node's unary terms for the next elimination (the inverse of [`parked`]).
#[inline(always)]
fn park(node: &mut NodeScratch, t: &Terms) {
    node.u = t.g.to_vector();
    node.gain.m12 = t.a.x;
    node.gain.m22 = t.a.y;
}

/// The diagonal gain `Gᵢ` stored in `gain`'s first column.
#[inline(always)]
fn gain_of(node: &NodeScratch) -> VecL<f64> {
    VecL {
        x: node.gain.m11,
        y: node.gain.m21,
    }
}

/// Carry of an elimination from one node to the next towards the middle (all diagonal).
#[derive(Clone, Copy)]
struct Carry {
    /// The outer between factor's gradient contribution `Ω r` to this node.
    wr: VecL<f64>,
    /// The outer between factor's information `Ω`.
    omega: VecL<f64>,
    /// `Ω G` of the outer node (`Ω² / D`).
    coupling: VecL<f64>,
    /// `u` of the outer node.
    u: VecL<f64>,
}

impl Carry {
    /// Before the outermost node: no outer factor.
    #[inline(always)]
    fn start() -> Self {
        Carry {
            wr: VecL::zero(),
            omega: VecL::zero(),
            coupling: VecL::zero(),
            u: VecL::zero(),
        }
    }
}

/// Running totals of an elimination, shared by both chain ends (fewer live registers than a
/// set per end; the additions are off the critical path of the recurrences).
#[derive(Clone, Copy)]
struct Totals {
    /// `Σ eᵀWe` (twice the cost), in lanes (see [`Terms`]).
    sum: VecL<f64>,
    gradient: AbsMax<f64>,
    /// Lane-wise smallest pivot so far.
    pivot_min: VecL<f64>,
    /// `Σ (d − d)` over the pivots: 0, or NaN once a pivot was NaN or infinite (which the
    /// minimum alone would not keep).
    pivot_probe: VecL<f64>,
}

impl Totals {
    #[inline(always)]
    fn start() -> Self {
        Totals {
            sum: VecL::zero(),
            gradient: AbsMax::zero(),
            pivot_min: VecL {
                x: f64::INFINITY,
                y: f64::INFINITY,
            },
            pivot_probe: VecL::zero(),
        }
    }

    /// Record a pivot (both lanes).
    #[inline(always)]
    fn push_pivot(&mut self, d: VecL<f64>) {
        let m = self.pivot_min;
        self.pivot_min = VecL {
            x: if d.x < m.x { d.x } else { m.x },
            y: if d.y < m.y { d.y } else { m.y },
        };
        self.pivot_probe = self.pivot_probe.add(d.sub(d));
    }

    /// Every pivot was finite and at least `f64::MIN_POSITIVE` (a finite reciprocal): the
    /// lane-wise counterpart of the block recursion's positive-definiteness test.
    #[inline(always)]
    fn pivots_ok(&self) -> bool {
        self.pivot_min.x >= f64::MIN_POSITIVE
            && self.pivot_min.y >= f64::MIN_POSITIVE
            && total(self.pivot_probe) == 0.0
    }
}

/// One elimination step of one chain end, lane-wise (module docs): `r` is the residual of
/// the between factor `omega` towards the middle. Returns `(Gᵢ, uᵢ)`.
#[inline(always)]
fn step<const EVALUATE: bool>(
    t: &Terms,
    omega: VecL<f64>,
    r: VecL<f64>,
    one_plus_lambda: f64,
    carry: &mut Carry,
    totals: &mut Totals,
) -> (VecL<f64>, VecL<f64>) {
    let outer = *carry;
    let wr = omega.mul(r);
    // ∂/∂xᵢ of the inner factor is −Ω r; the outer factor's +Ω r arrives in the carry.
    let g = t.g.add(outer.wr).sub(wr);
    if EVALUATE {
        totals.sum = totals.sum.add(r.mul(wr)).add(t.rho);
        totals.gradient.push(g);
    }
    // D = (A_unary + Ω_outer + Ω)(1 + λ) − (Ω G)_outer
    let d =
        t.a.add(outer.omega)
            .add(omega)
            .scale(one_plus_lambda)
            .sub(outer.coupling);
    // Once a pivot fails, the rest are meaningless but harmless (the sweep only goes on to
    // finish the cost and the gradient).
    totals.push_pivot(d);
    let rd = VecL {
        x: 1.0 / d.x,
        y: 1.0 / d.y,
    };
    let gain = omega.mul(rd);
    // u = (Ω_outer u_outer − g) / D
    let u = outer.omega.mul(outer.u).sub(g).mul(rd);
    *carry = Carry {
        wr,
        omega,
        coupling: omega.mul(gain),
        u,
    };
    (gain, u)
}

/// Write one end's `Gᵢ` and `uᵢ` into its node.
#[inline(always)]
fn store(node: &mut NodeScratch, gain: VecL<f64>, u: VecL<f64>) {
    node.gain.m11 = gain.x;
    node.gain.m21 = gain.y;
    node.u = u.to_vector();
}

/// One end's cursor over its sorted unary factors.
struct Cursor<'p> {
    /// Its remaining sorted unary factors, outermost node's at the front (lower end) or back.
    unary: &'p [Unary],
    /// Index of the outermost remaining node.
    index: usize,
}

/// The unary terms of the outermost remaining node of one end (`LOWER`: the lower end,
/// moving up), at its position `p`, or the parked ones; advances the cursor.
#[inline(always)]
fn terms<const LOWER: bool, const ROBUST: bool>(
    cursor: &mut Cursor<'_>,
    node: &NodeScratch,
    p: VecL<f64>,
    reuse: bool,
    newton: bool,
) -> Terms {
    let t = if ROBUST && reuse {
        parked(node)
    } else {
        node_unary::<ROBUST, true, false>(
            &mut cursor.unary,
            LOWER,
            cursor.index,
            p,
            p,
            VecL::zero(),
            newton,
        )
    };
    cursor.index = if LOWER {
        cursor.index.wrapping_add(1)
    } else {
        cursor.index.wrapping_sub(1)
    };
    t
}

/// Per-sweep constants of an elimination.
#[derive(Clone, Copy)]
struct Settings {
    newton: bool,
    one_plus_lambda: f64,
}

/// The state of one chain end during an elimination.
struct End<'p> {
    cursor: Cursor<'p>,
    /// Position of the outermost remaining node.
    p: VecL<f64>,
    carry: Carry,
}

/// Linearise and eliminate the outermost remaining node of one end (`LOWER`: the lower end,
/// moving up), joined by `f` to its inner neighbour at `inner`.
#[inline(always)]
fn end_step<const LOWER: bool, const ROBUST: bool, const EVALUATE: bool>(
    end: &mut End<'_>,
    node: &mut NodeScratch,
    f: &Between,
    inner: &Vector2<f64>,
    settings: &Settings,
    totals: &mut Totals,
) {
    // Parked terms exactly when not evaluating (see `eliminate_sweep`): a constant, so the
    // sweep over parked terms has no factor evaluation (and no `libm` call) in its loop.
    let t = terms::<LOWER, ROBUST>(&mut end.cursor, node, end.p, !EVALUATE, settings.newton);
    let p_inner = VecL::from_vector(inner);
    // The residual towards the middle: r = x_{i+1} − x_i − δ (lower), x_{i−1} − x_i + δ (upper).
    let delta = VecL::from_vector(&f.delta);
    let r = if LOWER {
        p_inner.sub(end.p).sub(delta)
    } else {
        p_inner.sub(end.p).add(delta)
    };
    end.p = p_inner;
    let omega = VecL::diagonal(&f.information);
    let (gain, u) = step::<EVALUATE>(
        &t,
        omega,
        r,
        settings.one_plus_lambda,
        &mut end.carry,
        totals,
    );
    store(node, gain, u);
}

/// Sweep 1 on the decoupled path: linearise at `x` and eliminate towards the middle, which
/// is solved last (its step in `u`). Requires `problem.is_diagonal() && problem.is_sorted()`,
/// and `ROBUST = problem.is_robust()`. `x` is only read. The counterpart of the general
/// `eliminate_sweep`, with the same results.
pub(crate) fn eliminate_sweep<const ROBUST: bool>(
    problem: &ChainProblem<'_>,
    x: &[Vector2<f64>],
    ws: &mut [NodeScratch],
    cfg: &Elimination,
) -> Linearised {
    // After the first sweep of a solve the solver needs only the factorisation; with parked
    // terms the cost would be incomplete anyway (they carry no ρ).
    if ROBUST && cfg.reuse {
        eliminate::<ROBUST, false>(problem, x, ws, cfg)
    } else {
        eliminate::<ROBUST, true>(problem, x, ws, cfg)
    }
}

/// [`eliminate_sweep`], accumulating the cost and the gradient norm only with `EVALUATE`;
/// without it (only with `ROBUST`), the unary terms are the parked ones.
fn eliminate<const ROBUST: bool, const EVALUATE: bool>(
    problem: &ChainProblem<'_>,
    x: &[Vector2<f64>],
    ws: &mut [NodeScratch],
    cfg: &Elimination,
) -> Linearised {
    let fail = Linearised {
        cost: f64::NAN,
        max_gradient: f64::NAN,
        factorised: Err(NotPositiveDefinite),
    };
    let n = problem.len();
    let Some(h) = halves(ws, problem) else {
        return fail;
    };
    let m = h.m;
    // Inner neighbours: x_{i+1} for the lower nodes 0..m, x_{i−1} for the upper m+1..n.
    let (Some(x_lower_inner), Some(x_upper_inner), Some(p_mid), Some(p_first), Some(p_last)) = (
        x.get(1..=m),
        x.get(m..n.saturating_sub(1)),
        x.get(m),
        x.first(),
        x.last(),
    ) else {
        return fail;
    };
    let newton = cfg.hessian == RobustHessian::Newton;
    let settings = Settings {
        newton,
        one_plus_lambda: 1.0 + cfg.lambda,
    };
    let mut lo_end = End {
        cursor: Cursor {
            unary: h.lower_unary,
            index: 0,
        },
        p: VecL::from_vector(p_first),
        carry: Carry::start(),
    };
    let mut hi_end = End {
        cursor: Cursor {
            unary: h.upper_unary,
            index: n.wrapping_sub(1),
        },
        p: VecL::from_vector(p_last),
        carry: Carry::start(),
    };
    let mut totals = Totals::start();
    let mut lo_steps = h.lower.iter_mut().zip(h.lower_between).zip(x_lower_inner);
    let hi_steps = h
        .upper
        .iter_mut()
        .rev()
        .zip(h.upper_between.iter().rev())
        .zip(x_upper_inner.iter().rev());

    let one_plus_lambda = settings.one_plus_lambda;
    // The upper end has `n−1−m` nodes, the lower `m`, at most one more.
    for ((hi_node, hi_f), hi_inner) in hi_steps {
        let Some(((lo_node, lo_f), lo_inner)) = lo_steps.next() else {
            break;
        };
        let (l, u, t) = (&mut lo_end, &mut hi_end, &mut totals);
        end_step::<true, ROBUST, EVALUATE>(l, lo_node, lo_f, lo_inner, &settings, t);
        end_step::<false, ROBUST, EVALUATE>(u, hi_node, hi_f, hi_inner, &settings, t);
    }
    for ((lo_node, lo_f), lo_inner) in lo_steps {
        let t = &mut totals;
        end_step::<true, ROBUST, EVALUATE>(&mut lo_end, lo_node, lo_f, lo_inner, &settings, t);
    }
    let (lo_carry, hi_carry) = (lo_end.carry, hi_end.carry);

    // The middle node meets both ends:
    // D_m = A_m (1 + λ) − Ω_{m−1} G_{m−1} − Ω_m G_{m+1},
    // Δx_m = (Ω_{m−1} u_{m−1} + Ω_m u_{m+1} − g_m) / D_m.
    let mid = h.middle;
    let t = if ROBUST && !EVALUATE {
        parked(mid)
    } else {
        let mut cursor = h.middle_unary;
        let p = VecL::from_vector(p_mid);
        node_unary::<ROBUST, true, false>(&mut cursor, true, m, p, p, VecL::zero(), newton)
    };
    let sum = total(totals.sum.add(t.rho));
    let g = t.g.add(lo_carry.wr).add(hi_carry.wr);
    totals.gradient.push(g);
    let d =
        t.a.add(lo_carry.omega)
            .add(hi_carry.omega)
            .scale(one_plus_lambda)
            .sub(lo_carry.coupling)
            .sub(hi_carry.coupling);
    totals.push_pivot(d);
    let ok = totals.pivots_ok();
    if ok {
        let y = lo_carry
            .omega
            .mul(lo_carry.u)
            .add(hi_carry.omega.mul(hi_carry.u))
            .sub(g);
        store(
            mid,
            VecL::zero(),
            VecL {
                x: y.x / d.x,
                y: y.y / d.y,
            },
        );
    }
    Linearised {
        cost: if EVALUATE { 0.5 * sum } else { f64::NAN },
        max_gradient: if EVALUATE {
            totals.gradient.get()
        } else {
            f64::NAN
        },
        factorised: if ok { Ok(()) } else { Err(NotPositiveDefinite) },
    }
}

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench_problem::{self, Variant};
    use crate::sweep;
    use crate::{Between, Unary};

    const N: usize = 101;
    const U: usize = bench_problem::unary_len(N);

    struct Bench {
        x0: [Vector2<f64>; N],
        between: [Between; N - 1],
        unary: [Unary; U],
    }

    fn bench(variant: Variant) -> Bench {
        let mut b = Bench {
            x0: [Vector2::zeros(); N],
            between: [Between::isotropic(Vector2::zeros(), 1.0); N - 1],
            unary: [Unary::isotropic(0, Vector2::zeros(), 1.0); U],
        };
        bench_problem::build(variant, &mut b.x0, &mut b.between, &mut b.unary).unwrap();
        b
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-11 * (1.0 + a.abs().max(b.abs()))
    }

    /// One iteration of both sweeps on the decoupled and on the general path, from the same
    /// point, with the IRLS Hessian (the one both paths share exactly), twice: the second
    /// elimination reads the parked terms.
    #[test]
    fn sweeps_agree_with_the_general_path() {
        for variant in [Variant::Linear, Variant::Robust] {
            let b = bench(variant);
            let problem = ChainProblem::try_new(N, &b.between, &b.unary).unwrap();
            assert!(problem.is_diagonal() && problem.is_sorted());
            let robust = problem.is_robust();
            let mut x = b.x0;
            let mut x_d = b.x0;
            let mut ws_d = [NodeScratch::ZERO; N];
            let mut ws_g = [NodeScratch::ZERO; N];
            let mut cost_x = f64::NAN;
            for round in 0..2 {
                let cfg = Elimination {
                    lambda: 0.25,
                    hessian: RobustHessian::Irls,
                    reuse: robust && round > 0,
                };
                let (ld, lg) = if robust {
                    (
                        eliminate_sweep::<true>(&problem, &x_d, &mut ws_d, &cfg),
                        sweep::eliminate_sweep::<false, true>(&problem, &x, &mut ws_g, &cfg),
                    )
                } else {
                    (
                        eliminate_sweep::<false>(&problem, &x_d, &mut ws_d, &cfg),
                        sweep::eliminate_sweep::<false, false>(&problem, &x, &mut ws_g, &cfg),
                    )
                };
                assert!(ld.factorised.is_ok() && lg.factorised.is_ok());
                if !cfg.reuse {
                    cost_x = lg.cost;
                    assert!(close(ld.cost, lg.cost), "{ld:?} {lg:?}");
                    assert!(close(ld.max_gradient, lg.max_gradient), "{ld:?} {lg:?}");
                }
                let (td, tg) = if robust {
                    (
                        back_sweep::<true>(&problem, &mut x_d, &mut ws_d, RobustHessian::Irls),
                        sweep::back_sweep::<true>(&problem, &x, &mut ws_g, RobustHessian::Irls),
                    )
                } else {
                    (
                        back_sweep::<false>(&problem, &mut x_d, &mut ws_d, RobustHessian::Irls),
                        sweep::back_sweep::<false>(&problem, &x, &mut ws_g, RobustHessian::Irls),
                    )
                };
                // The robust decoupled sweep returns only the change: F(x + Δx) = F(x) + ΔF.
                let cost_d = if robust { cost_x + td.delta } else { td.cost };
                assert!(close(cost_d, tg.cost), "{variant:?} {round} {td:?} {tg:?}");
                cost_x = tg.cost;
                assert!(
                    close(td.delta, tg.delta),
                    "{variant:?} {round} {td:?} {tg:?}"
                );
                assert!(close(td.max_step, tg.max_step), "{td:?} {tg:?}");
                assert!(
                    close(td.max_gradient, tg.max_gradient),
                    "{variant:?} {round} {td:?} {tg:?}"
                );
                for (d, g) in ws_d.iter().zip(&ws_g) {
                    assert!(close(d.dx.x, g.dx.x) && close(d.dx.y, g.dx.y));
                    if robust {
                        // Parked terms: gradient in u, diagonal Hessian in the second column
                        // here, the upper triangle (m11, m12, m22) there.
                        assert!(close(d.u.x, g.u.x) && close(d.u.y, g.u.y));
                        assert!(close(d.gain.m12, g.gain.m11) && close(d.gain.m22, g.gain.m22));
                    }
                }
                // The decoupled sweep moved its estimate to the trial point; `restore` undoes
                // that exactly.
                let mut back = x_d;
                restore(&mut back, &ws_d);
                assert_eq!(back, x);
                // ... and it is x + Δx exactly, as the general path's fold would make it.
                sweep::fold_step(&mut x, &ws_d);
                assert_eq!(x, x_d);
            }
        }
    }
}
