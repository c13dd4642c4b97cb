//! The block arithmetic the sweeps are written over.
//!
//! The sweeps ([`eliminate`](super::eliminate), [`back`](super::back)) are written once; what
//! differs between a general symmetric 2×2 block and a diagonal one is only the algebra of
//! one block and where a node's intermediate results are kept in its [`NodeScratch`]. That is
//! the [`Block`] trait, with two implementations: [`Full2`](super::full::Full2) (symmetric
//! 2×2 blocks, adj/det pivots) and [`Diag2`](super::diag::Diag2) (diagonal blocks as two
//! lanes, reciprocal pivots). Everything is `#[inline(always)]`: after monomorphisation each
//! sweep is one straight loop for its block type, and the associated constants fold away.
//!
//! # Slots
//!
//! Every block type keeps the old estimate of a back substitution in the `dx` slot (see
//! [`save_estimate`](super::save_estimate)); the rest of the layout is the block type's own:
//! `store` and `back_step` for the elimination results `Gᵢ`, `uᵢ`, and `park` / `parked` for
//! the unary terms that a robust back substitution leaves for the next elimination, which
//! reads them before it overwrites them with its own results.

use nalgebra::Matrix2;

use crate::algebra::{Sym2, V2};
use crate::factors::Unary;
use crate::kernel::LogSum;
use crate::workspace::NodeScratch;

/// Sums over a node's unary factors: gradient, Hessian block, `ρ` and `Δρ`. The two scalar
/// sums are kept as lanes whose total is the sum, so that the horizontal addition is made
/// once per sweep.
#[derive(Clone, Copy)]
pub(crate) struct Terms<S> {
    pub g: V2,
    pub a: S,
    pub rho: V2,
    pub delta: V2,
}

/// The arithmetic of one kind of 2×2 block, and its slot layout in a [`NodeScratch`].
pub(crate) trait Block {
    /// A symmetric block: an information `Ω`, a Hessian block `A`, a pivot `D`, a coupling
    /// `Ω G`.
    type Sym: Copy;
    /// The gain `Gᵢ = Dᵢ⁻¹ Ω`.
    type Gain: Copy;
    /// A factorised pivot, ready to solve with.
    type Factor: Copy;
    /// The pivot checks of a sweep so far.
    type Pivots: Copy;

    /// Unsorted unary factors are supported, by the scatter passes of the private `unsorted`
    /// module; a block type without them is only used for sorted problems.
    const UNSORTED: bool;
    const ZERO: Self::Sym;
    const ZERO_GAIN: Self::Gain;
    /// No pivot yet.
    const PIVOTS: Self::Pivots;

    /// The block of an information matrix (validated symmetric positive definite, and
    /// diagonal for a diagonal block type).
    fn information(m: &Matrix2<f64>) -> Self::Sym;
    fn add(a: Self::Sym, b: Self::Sym) -> Self::Sym;
    fn sub(a: Self::Sym, b: Self::Sym) -> Self::Sym;
    /// `S v`.
    fn mul(s: Self::Sym, v: V2) -> V2;
    /// `D = A` with its diagonal times `1 + λ`, minus `coupling`.
    fn damp(a: Self::Sym, one_plus_lambda: f64, coupling: Self::Sym) -> Self::Sym;
    /// Record the pivot `D` in `p`.
    fn push_pivot(p: &mut Self::Pivots, d: Self::Sym);
    /// Every pivot recorded was positive definite, finite, with a finite inverse.
    fn pivots_ok(p: &Self::Pivots) -> bool;
    /// Factorise the pivot `D`.
    fn factor(d: Self::Sym) -> Self::Factor;
    /// `(G, Ω G)` with `G = D⁻¹ Ω`.
    fn gain(f: Self::Factor, omega: Self::Sym) -> (Self::Gain, Self::Sym);
    /// `D⁻¹ y`.
    fn solve(f: Self::Factor, y: V2) -> V2;
    /// `D⁻¹ y` for a pivot used only once (the middle node).
    fn solve_once(d: Self::Sym, y: V2) -> V2;
    /// `D⁻¹`, for the marginal covariances.
    fn inverse(f: Self::Factor) -> Sym2;
    /// Add one unary factor at `p` to `t`: gradient `ρ' W e`, Hessian `K` (if `HESSIAN`,
    /// module [`problem`](crate::problem)), `ρ(s)` (unless `ROBUST && DELTA`, whose sweep
    /// takes the cost from the cost change) and (if `DELTA`) `ρ(s') − ρ(s)` for the step `dx`
    /// from `x_old`. Without `ROBUST` the kernel is known to be quadratic. The Cauchy
    /// kernel's `ρ(s)` or `ρ(s') − ρ(s)` goes into `log` instead of `t` ([`LogSum`]).
    fn add_unary<const ROBUST: bool, const HESSIAN: bool, const DELTA: bool>(
        t: &mut Terms<Self::Sym>,
        log: &mut LogSum,
        f: &Unary,
        p: V2,
        x_old: V2,
        dx: V2,
        newton: bool,
    );

    /// Write a node's elimination results `Gᵢ` and `uᵢ`.
    fn store(node: &mut NodeScratch, gain: Self::Gain, u: V2);
    /// `Δxᵢ = uᵢ + Gᵢ Δx_inner` from the stored results.
    fn back_step(node: &NodeScratch, dx_inner: V2) -> V2;
    /// Park a node's unary terms for the next elimination (after `back_step` has read the
    /// node's results; never touches `dx`).
    fn park(node: &mut NodeScratch, t: &Terms<Self::Sym>);
    /// The terms left by [`park`](Self::park) (with zero `ρ` and `Δρ`).
    fn parked(node: &NodeScratch) -> Terms<Self::Sym>;
}
