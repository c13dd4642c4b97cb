//! The diagonal block: two lanes, with a reciprocal pivot.
//!
//! # When it applies
//!
//! In the cable route map and in the benchmark chain every information matrix is diagonal
//! (shape factors `diag(along, lateral)` in the cable frame, isotropic observations and
//! anchors). [`ChainProblem::is_diagonal`](crate::ChainProblem::is_diagonal) records at
//! construction whether every `Ωᵢ` and every unary `W` has both off-diagonal entries exactly
//! `0.0`. Then, in the normal equations of [`problem`](crate::problem),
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
//! (see [`algebra`](crate::algebra)). Each pivot is positive if and only if the
//! corresponding 2×2 pivot of the block recursion is positive definite, so the same
//! factorisation failures are reported. A 2×2 inverse and three 2×2 products per node become
//! two reciprocals and four lane-wise products.
//!
//! The pivot check: every pivot must be finite and at least `f64::MIN_POSITIVE` (a finite
//! reciprocal). It is made on the bits, read as a signed integer, which are ordered as the
//! values are for positive ones and negative for every negative value (`−0.0` and negative
//! NaNs included), while positive infinity and NaNs lie above every finite value: the pivots
//! pass if and only if the smallest bits are at least those of `f64::MIN_POSITIVE` and the
//! largest below those of infinity. Integer comparisons, where a part without a
//! double-precision FPU makes every floating-point comparison a call.
//!
//! # Robust kernels
//!
//! The IRLS Hessian `ρ'(s) W` of a unary factor is diagonal with `W`. The Newton Hessian's
//! second-order term `2ρ''(s) (W e)(W e)ᵀ` is not; with this block
//! [`RobustHessian::Newton`](crate::RobustHessian::Newton) keeps its diagonal
//! `2ρ''(s) diag((We)ₓ², (We)_y²)` and drops its off-diagonal entry, so that the system stays
//! decoupled (see [`kernel`](crate::kernel)). The step is then a quasi-Newton step; the
//! solver's safeguards are unchanged (a step that increases the cost, or a pivot that fails,
//! falls back to IRLS from the same point). The robust factors' kernel evaluation
//! (`robust_unary`) is reached only by factors with a robust kernel.
//!
//! # Slots
//!
//! `Gᵢ` is diagonal: it is stored in the first column of the `gain` slot (`m₁₁` for `x`,
//! `m₂₁` for `y`, adjacent in memory), `uᵢ` in `u`. Parked unary terms use `u` for the
//! gradient and the second column of `gain` for the diagonal Hessian, which the elimination
//! reads before it writes the first column and `u`.
//!
//! The block type needs unary factors sorted by node
//! ([`ChainProblem::is_sorted`](crate::ChainProblem::is_sorted)): unsorted problems use
//! [`Full2`](super::full::Full2).

use nalgebra::Matrix2;

use super::block::{Block, Terms};
use crate::algebra::{Sym2, V2};
use crate::factors::Unary;
use crate::kernel::{Kernel, LogSum};
use crate::workspace::NodeScratch;

/// Diagonal blocks as two lanes (module docs).
pub(crate) enum Diag2 {}

/// The pivot checks of a sweep (module docs), over both lanes.
#[derive(Clone, Copy)]
pub(crate) struct Pivots {
    /// The smallest and the largest bits of a pivot so far, as signed integers.
    min: i64,
    max: i64,
}

/// The bits of `v` as a signed integer (module docs).
#[inline(always)]
fn signed_bits(v: f64) -> i64 {
    v.to_bits().cast_signed()
}

impl Block for Diag2 {
    type Sym = V2;
    type Gain = V2;
    /// `1 / D`, lane by lane.
    type Factor = V2;
    type Pivots = Pivots;

    const UNSORTED: bool = false;
    const ZERO: V2 = V2::ZERO;
    const ZERO_GAIN: V2 = V2::ZERO;
    const PIVOTS: Pivots = Pivots {
        min: i64::MAX,
        max: i64::MIN,
    };

    #[inline(always)]
    fn information(m: &Matrix2<f64>) -> V2 {
        V2::diagonal(m)
    }
    #[inline(always)]
    fn add(a: V2, b: V2) -> V2 {
        a.add(b)
    }
    #[inline(always)]
    fn sub(a: V2, b: V2) -> V2 {
        a.sub(b)
    }
    #[inline(always)]
    fn mul(s: V2, v: V2) -> V2 {
        s.mul(v)
    }
    #[inline(always)]
    fn damp(a: V2, one_plus_lambda: f64, coupling: V2) -> V2 {
        a.scale(one_plus_lambda).sub(coupling)
    }
    #[inline(always)]
    fn push_pivot(p: &mut Pivots, d: V2) {
        let (x, y) = (signed_bits(d.x), signed_bits(d.y));
        p.min = p.min.min(x).min(y);
        p.max = p.max.max(x).max(y);
    }
    #[inline(always)]
    fn pivots_ok(p: &Pivots) -> bool {
        p.min >= signed_bits(f64::MIN_POSITIVE) && p.max < signed_bits(f64::INFINITY)
    }
    #[inline(always)]
    fn factor(d: V2) -> V2 {
        V2 {
            x: 1.0 / d.x,
            y: 1.0 / d.y,
        }
    }
    #[inline(always)]
    fn gain(rd: V2, omega: V2) -> (V2, V2) {
        let gain = omega.mul(rd);
        (gain, omega.mul(gain))
    }
    #[inline(always)]
    fn solve(rd: V2, y: V2) -> V2 {
        y.mul(rd)
    }
    #[inline(always)]
    fn solve_once(d: V2, y: V2) -> V2 {
        V2 {
            x: y.x / d.x,
            y: y.y / d.y,
        }
    }
    #[inline(always)]
    fn inverse(rd: V2) -> Sym2 {
        Sym2 {
            a: rd.x,
            b: 0.0,
            c: rd.y,
        }
    }

    /// `W = diag(w)`, so `We = w ∘ e` and `s = e · (w ∘ e)`; the Newton Hessian's diagonal
    /// only (module docs).
    #[inline(always)]
    fn add_unary<const ROBUST: bool, const HESSIAN: bool, const DELTA: bool>(
        t: &mut Terms<V2>,
        log: &mut LogSum,
        f: &Unary,
        p: V2,
        x_old: V2,
        dx: V2,
        newton: bool,
    ) {
        let w = V2::diagonal(&f.information);
        let z = V2::from_vector(&f.target);
        let e = p.sub(z);
        let we = w.mul(e);
        // A quadratic factor (every factor without `ROBUST`): ρ(s) = s, ρ' = 1, ρ'' = 0, all in
        // lanes; the kernel's scalar path is only for the robust ones.
        if !ROBUST || f.kernel == Kernel::Quadratic {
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
        robust_unary::<HESSIAN, DELTA>(t, log, f, e, x_old.sub(z), dx, newton);
    }

    #[inline(always)]
    fn store(node: &mut NodeScratch, gain: V2, u: V2) {
        node.gain.m11 = gain.x;
        node.gain.m21 = gain.y;
        node.u = u.to_vector();
    }
    #[inline(always)]
    fn back_step(node: &NodeScratch, dx_inner: V2) -> V2 {
        let gain = V2 {
            x: node.gain.m11,
            y: node.gain.m21,
        };
        V2::from_vector(&node.u).add(gain.mul(dx_inner))
    }
    #[inline(always)]
    fn park(node: &mut NodeScratch, t: &Terms<V2>) {
        node.u = t.g.to_vector();
        node.gain.m12 = t.a.x;
        node.gain.m22 = t.a.y;
    }
    #[inline(always)]
    fn parked(node: &NodeScratch) -> Terms<V2> {
        Terms {
            g: V2::from_vector(&node.u),
            a: V2 {
                x: node.gain.m12,
                y: node.gain.m22,
            },
            rho: V2::ZERO,
            delta: V2::ZERO,
        }
    }
}

/// The robust-kernel part of [`Diag2::add_unary`], for a factor with residual `e` at the trial
/// point and `e_old` at `x_old`. Inlined like the rest of the sweep: an out-of-line call
/// (meant to keep the kernels' `libm` calls from making the loop spill its state, every SIMD
/// register being caller-saved) measured slower.
#[inline(always)]
fn robust_unary<const HESSIAN: bool, const DELTA: bool>(
    t: &mut Terms<V2>,
    log: &mut LogSum,
    f: &Unary,
    e: V2,
    e_old: V2,
    dx: V2,
    newton: bool,
) {
    let w = V2::diagonal(&f.information);
    let we = w.mul(e);
    let s = e.dot(we);
    let (weight, beta) = if DELTA {
        // The back substitution needs no ρ: no logarithm here.
        f.kernel.weight_curvature(s, newton)
    } else {
        let (rho, weight, beta) = f.kernel.rho_weight_curvature(s, log);
        t.rho = t.rho.add(V2::in_x(rho));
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
        let d_rho = f.kernel.rho_difference(e_old.dot(w.mul(e_old)), ds, s, log);
        t.delta = t.delta.add(V2::in_x(d_rho));
    }
}
