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

mod back;
mod eliminate;
#[cfg(test)]
mod tests;

pub(crate) use back::{back_sweep, restore};
pub(crate) use eliminate::eliminate_sweep;

use crate::factors::Unary;
use crate::kernel::Kernel;
use crate::lanes::VecL;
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
