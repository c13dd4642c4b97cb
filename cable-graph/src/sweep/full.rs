//! The general block: symmetric 2×2, with an adj/det pivot.
//!
//! # One elimination step, in the order it is computed
//!
//! For the outermost remaining node `i` of a side, with inner neighbour `j = i ± 1`, between
//! factor `(δ, Ω)` towards it, and carry `(Ω r, Ω, Ω G, u)` of the outer neighbour (see
//! [`eliminate`](super::eliminate)):
//!
//! ```text
//! D = (unary Aᵢ + Ω_outer + Ω)(1 + λ on the diagonal) − (Ω G)_outer
//! det = D₁₁ D₂₂ − D₁₂²,   adj D = [[D₂₂, −D₁₂], [−D₁₂, D₁₁]],   D⁻¹ = adj D / det
//! K = adj D · Ω,   Gᵢ = K / det,   (Ω G)ᵢ = Ω K / det       (symmetric: upper triangle only)
//! uᵢ = adj D · (Ω_outer u_outer − gᵢ) / det
//! ```
//!
//! The only division is the one reciprocal `1 / det` per node, and it overlaps with forming
//! `K` and `Ω K`, which do not need it. A pivot passes if `D₁₁ > 0` and
//! `det ≥ f64::MIN_POSITIVE` (Sylvester's criterion, with a reciprocal that does not
//! overflow; false for NaN).
//!
//! # Unary factors
//!
//! The Newton Hessian of a robust factor is `ρ' W + 2ρ'' (W e)(W e)ᵀ` in full (see
//! [`kernel`](crate::kernel)). The robust factors' kernel evaluation (`robust_unary`) is
//! reached only by factors with a robust kernel; a quadratic one takes the short path.
//!
//! # Slots
//!
//! `Gᵢ` fills the `gain` slot, `uᵢ` the `u` slot. Parked unary terms use `u` for the
//! gradient and the upper triangle of `gain` (`m₁₁`, `m₁₂`, `m₂₂`) for the Hessian block.
//!
//! This is the block type for every problem with a non-diagonal information matrix, and for
//! every problem with unsorted unary factors ([`Block::UNSORTED`]).

use nalgebra::Matrix2;

use super::block::{Block, Terms};
use crate::algebra::{Sym2, V2};
use crate::factors::Unary;
use crate::kernel::{Kernel, LogSum};
use crate::workspace::NodeScratch;

/// Symmetric 2×2 blocks (module docs).
pub(crate) enum Full2 {}

/// A factorised pivot: `D` and `1 / det D`.
#[derive(Clone, Copy)]
pub(crate) struct Adjugate {
    d: Sym2,
    rdet: f64,
}

impl Block for Full2 {
    type Sym = Sym2;
    type Gain = Matrix2<f64>;
    type Factor = Adjugate;
    /// Every pivot so far was positive definite.
    type Pivots = bool;

    const UNSORTED: bool = true;
    const ZERO: Sym2 = Sym2::ZERO;
    const ZERO_GAIN: Matrix2<f64> = Matrix2::new(0.0, 0.0, 0.0, 0.0);
    const PIVOTS: bool = true;

    #[inline(always)]
    fn information(m: &Matrix2<f64>) -> Sym2 {
        Sym2::from_matrix(m)
    }
    #[inline(always)]
    fn add(a: Sym2, b: Sym2) -> Sym2 {
        a.add(b)
    }
    #[inline(always)]
    fn sub(a: Sym2, b: Sym2) -> Sym2 {
        a.sub(b)
    }
    #[inline(always)]
    fn mul(s: Sym2, v: V2) -> V2 {
        s.mul_vec(v)
    }
    #[inline(always)]
    fn damp(a: Sym2, one_plus_lambda: f64, coupling: Sym2) -> Sym2 {
        Sym2 {
            a: a.a * one_plus_lambda - coupling.a,
            b: a.b - coupling.b,
            c: a.c * one_plus_lambda - coupling.c,
        }
    }
    #[inline(always)]
    fn push_pivot(p: &mut bool, d: Sym2) {
        // Once a pivot fails, the remaining ones are meaningless but harmless: the sweep only
        // goes on to finish the cost and the gradient.
        let det = d.a * d.c - d.b * d.b;
        *p &= d.a > 0.0 && det >= f64::MIN_POSITIVE;
    }
    #[inline(always)]
    fn pivots_ok(p: &bool) -> bool {
        *p
    }
    #[inline(always)]
    fn factor(d: Sym2) -> Adjugate {
        let det = d.a * d.c - d.b * d.b;
        Adjugate { d, rdet: 1.0 / det }
    }
    #[inline(always)]
    fn gain(f: Adjugate, omega: Sym2) -> (Matrix2<f64>, Sym2) {
        let (d, rdet) = (f.d, f.rdet);
        // K = adj(D) Ω and Ω K, independent of the division.
        let k11 = d.c * omega.a - d.b * omega.b;
        let k12 = d.c * omega.b - d.b * omega.c;
        let k21 = d.a * omega.b - d.b * omega.a;
        let k22 = d.a * omega.c - d.b * omega.b;
        let ok = Sym2 {
            a: omega.a * k11 + omega.b * k21,
            b: omega.a * k12 + omega.b * k22,
            c: omega.b * k12 + omega.c * k22,
        };
        let gain = Matrix2::new(k11 * rdet, k12 * rdet, k21 * rdet, k22 * rdet);
        (gain, ok.scale(rdet))
    }
    #[inline(always)]
    fn solve(f: Adjugate, y: V2) -> V2 {
        let (d, rdet) = (f.d, f.rdet);
        V2 {
            x: (d.c * y.x - d.b * y.y) * rdet,
            y: (d.a * y.y - d.b * y.x) * rdet,
        }
    }
    #[inline(always)]
    fn solve_once(d: Sym2, y: V2) -> V2 {
        Self::solve(Self::factor(d), y)
    }
    #[inline(always)]
    fn inverse(f: Adjugate) -> Sym2 {
        let (d, rdet) = (f.d, f.rdet);
        Sym2 {
            a: d.c * rdet,
            b: (0.0 - d.b) * rdet,
            c: d.a * rdet,
        }
    }

    #[inline(always)]
    fn add_unary<const ROBUST: bool, const HESSIAN: bool, const DELTA: bool>(
        t: &mut Terms<Sym2>,
        log: &mut LogSum,
        f: &Unary,
        p: V2,
        x_old: V2,
        dx: V2,
        newton: bool,
    ) {
        let w = Sym2::from_matrix(&f.information);
        let z = V2::from_vector(&f.target);
        let e = p.sub(z);
        // A quadratic factor (every factor without `ROBUST`): ρ(s) = s, ρ' = 1, ρ'' = 0; the
        // kernel's scalar path is only for the robust ones.
        if !ROBUST || f.kernel == Kernel::Quadratic {
            let we = w.mul_vec(e);
            if !(ROBUST && DELTA) {
                t.rho = t.rho.add(V2::in_x(e.dot(we)));
            }
            t.g = t.g.add(we);
            if HESSIAN {
                t.a = t.a.add(w);
            }
            if DELTA {
                // s' − s = Δxᵀ W (2 e_old + Δx) = Δxᵀ W (e_old + e).
                let e_old = x_old.sub(z);
                t.delta = t.delta.add(V2::in_x(dx.dot(w.mul_vec(e_old.add(e)))));
            }
            return;
        }
        robust_unary::<HESSIAN, DELTA>(t, log, f, e, x_old.sub(z), dx, newton);
    }

    #[inline(always)]
    fn store(node: &mut NodeScratch, gain: Matrix2<f64>, u: V2) {
        node.gain = gain;
        node.u = u.to_vector();
    }
    #[inline(always)]
    fn back_step(node: &NodeScratch, dx_inner: V2) -> V2 {
        let g = &node.gain;
        V2 {
            x: node.u.x + (g.m11 * dx_inner.x + g.m12 * dx_inner.y),
            y: node.u.y + (g.m21 * dx_inner.x + g.m22 * dx_inner.y),
        }
    }
    #[inline(always)]
    fn park(node: &mut NodeScratch, t: &Terms<Sym2>) {
        node.u = t.g.to_vector();
        node.gain = Matrix2::new(t.a.a, t.a.b, 0.0, t.a.c);
    }
    #[inline(always)]
    fn parked(node: &NodeScratch) -> Terms<Sym2> {
        Terms {
            g: V2::from_vector(&node.u),
            a: Sym2 {
                a: node.gain.m11,
                b: node.gain.m12,
                c: node.gain.m22,
            },
            rho: V2::ZERO,
            delta: V2::ZERO,
        }
    }
}

/// The robust-kernel part of [`Full2::add_unary`], for a factor with residual `e` at the trial
/// point and `e_old` at `x_old`. Inlined like the rest of the sweep: an out-of-line call
/// (meant to keep the kernels' `libm` calls from making the loop spill its state) measured
/// slower.
#[inline(always)]
fn robust_unary<const HESSIAN: bool, const DELTA: bool>(
    t: &mut Terms<Sym2>,
    log: &mut LogSum,
    f: &Unary,
    e: V2,
    e_old: V2,
    dx: V2,
    newton: bool,
) {
    let w = Sym2::from_matrix(&f.information);
    let we = w.mul_vec(e);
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
        t.a = t.a.add(w.scale(weight));
        if beta != 0.0 {
            t.a = t.a.add(Sym2::outer(we).scale(beta));
        }
    }
    if DELTA {
        // s' − s = Δxᵀ W (2 e_old + Δx), without cancellation.
        let ds = dx.dot(w.mul_vec(e_old.add(e_old).add(dx)));
        let d_rho = f
            .kernel
            .rho_difference(e_old.dot(w.mul_vec(e_old)), ds, s, log);
        t.delta = t.delta.add(V2::in_x(d_rho));
    }
}
