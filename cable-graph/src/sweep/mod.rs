//! The two fused sweeps that make up one solver iteration.
//!
//! Each iteration touches every node exactly twice:
//!
//! 1. **Eliminate** (ends → middle, in the private `eliminate` module with its step
//!    equations): at each node, evaluate its unary factors and the between factor towards the
//!    middle, form `gᵢ` and `Aᵢ` in registers (the contribution of the between factor on the
//!    outer side arrives as a carry from the previous step), and eliminate the node at once
//!    (see [`block_tridiagonal`](crate::block_tridiagonal) for the recursion). Nothing but the
//!    elimination results `Gᵢ`, `uᵢ` is stored: `A` and `g` never reach memory.
//! 2. **Back-substitute** (middle → ends, the private `back` module): compute `Δxᵢ`, move the
//!    estimate to the trial point `x + Δx` in place, and evaluate it on the fly: the cost
//!    change factor by factor, the gradient (each node's gradient being complete one step
//!    after its step is known) and, without robust kernels, the cost.
//!
//! The estimate `x` is the caller's node slice itself; the workspace holds only `G` and `u`
//! per node, and the estimate before the step. The elimination only reads `x` (so the first
//! sweep can double as the check that the caller's nodes are finite, see
//! [`Solver::solve`](crate::Solver::solve)). The back substitution keeps each node's old
//! estimate in its `dx` slot as it moves it, so an accepted step needs no separate pass, and
//! the solver undoes a rejected one with `restore`, which puts the old estimate back bit for
//! bit.
//!
//! # The trial cost
//!
//! With robust kernels the back substitution sums only the cost change `ΔF`, factor by
//! factor, not the cost itself: the trial cost is `F(x + Δx) = F(x) + ΔF` with `F(x)` the
//! cost of the accepted estimate. `ΔF` is summed factor by factor, so this is as accurate as
//! summing `F` itself (and non-finite whenever that would be); it is also what the step test
//! needs, accurate where `F(x + Δx) − F(x)` would be rounding noise. Without robust kernels the
//! cost is a sum of squares that the sweep has at hand, and is summed directly.
//!
//! The Cauchy kernel's terms, `c² ln(1 + s/c²)` in the elimination's `F` and
//! `c² ln(1 + Δs/(c² + s))` in the back substitution's `ΔF`, are summed as the logarithm of a
//! product, `Σ c² ln(1 + aₖ) = c² ln(Π (1 + aₖ))`, with one `log1p` per sweep rather than one
//! per factor (the kernel module's `LogSum`, which keeps small terms as accurate as a plain
//! sum).
//!
//! # One sweep, two block types
//!
//! Both sweeps are written once, over a block type (the private `block` module): a general
//! symmetric 2×2 block (`full`), and a diagonal one (`diag`), where every information matrix
//! is diagonal ([`ChainProblem::is_diagonal`]) and `x` and `y` decouple into the two lanes of
//! the same operations. The solver picks the block type once per solve.
//!
//! Fusing linearisation with elimination needs each node's unary factors at hand when the
//! sweep reaches it, which is why [`ChainProblem`] prefers unary factors sorted by node: the
//! sweeps then walk the unary slice with a cursor from each end. Unsorted factors are
//! supported (general block only) by scattering their terms in extra passes (the private
//! `unsorted` module: one before the elimination, into the slots the elimination reads its
//! parked terms from; one after the back substitution, followed by a gradient assembly pass).
//! That was the first design for all inputs: it touches each node's memory four times per
//! iteration instead of two.
//!
//! Both sweeps are generic over `ROBUST`: without robust kernels (`!problem.is_robust()`)
//! every unary factor is quadratic, so the kernel dispatch, the factor-by-factor cost change
//! and the parking of unary terms for the next sweep are compiled out.

mod back;
pub(crate) mod block;
pub(crate) mod diag;
mod eliminate;
pub(crate) mod full;
#[cfg(test)]
mod tests;
mod unsorted;

use nalgebra::Vector2;

pub(crate) use back::{back_sweep, predicted_step};
pub(crate) use block::Block;
pub(crate) use eliminate::{eliminate_sweep, stored_inverse};

use crate::algebra::V2;
use crate::factors::{Between, Unary};
use crate::kernel::{LogSum, RobustHessian};
use crate::problem::ChainProblem;
use crate::workspace::NodeScratch;
use block::Terms;

/// The passes of a solver iteration over one kind of normal equations and its storage: the
/// solver's loop ([`Solver`](crate::Solver)) is written once over them. [`Tridiagonal`] is
/// this module's two sweeps; problems with bend factors use the block-pentadiagonal ones
/// ([`block_pentadiagonal`](crate::block_pentadiagonal)).
pub(crate) trait Passes {
    /// A robust back substitution parks the unary terms for the next elimination
    /// ([`Elimination::reuse`]).
    const PARKS: bool;
    /// Sweep 1 ([`eliminate_sweep`]).
    fn eliminate<const ROBUST: bool>(
        &mut self,
        problem: &ChainProblem<'_>,
        x: &[Vector2<f64>],
        cfg: &Elimination,
    ) -> Linearised;
    /// The largest step component, without taking the step ([`predicted_step`]).
    fn predicted_step(&self) -> f64;
    /// Sweep 2 ([`back_sweep`]).
    fn back<const ROBUST: bool>(
        &mut self,
        problem: &ChainProblem<'_>,
        x: &mut [Vector2<f64>],
        hessian: RobustHessian,
        cost: f64,
    ) -> Trial;
    /// Undo sweep 2's move ([`restore`]).
    fn restore(&self, x: &mut [Vector2<f64>]);
}

/// This module's sweeps with block type `B`, over the node storage (`n` entries).
pub(crate) struct Tridiagonal<'w, B> {
    ws: &'w mut [NodeScratch],
    block: core::marker::PhantomData<fn() -> B>,
}

impl<'w, B> Tridiagonal<'w, B> {
    pub(crate) fn new(ws: &'w mut [NodeScratch]) -> Self {
        Tridiagonal {
            ws,
            block: core::marker::PhantomData,
        }
    }
}

impl<B: Block> Passes for Tridiagonal<'_, B> {
    const PARKS: bool = true;
    #[inline(always)]
    fn eliminate<const ROBUST: bool>(
        &mut self,
        problem: &ChainProblem<'_>,
        x: &[Vector2<f64>],
        cfg: &Elimination,
    ) -> Linearised {
        eliminate_sweep::<B, false, ROBUST>(problem, x, self.ws, cfg)
    }
    #[inline(always)]
    fn predicted_step(&self) -> f64 {
        predicted_step::<B>(self.ws)
    }
    #[inline(always)]
    fn back<const ROBUST: bool>(
        &mut self,
        problem: &ChainProblem<'_>,
        x: &mut [Vector2<f64>],
        hessian: RobustHessian,
        cost: f64,
    ) -> Trial {
        back_sweep::<B, ROBUST>(problem, x, self.ws, hessian, cost)
    }
    #[inline(always)]
    fn restore(&self, x: &mut [Vector2<f64>]) {
        restore(x, self.ws);
    }
}

/// A pivot block `Dᵢ` was not positive definite.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct NotPositiveDefinite;

/// Settings of one elimination sweep.
#[derive(Clone, Copy)]
pub(crate) struct Elimination {
    /// Levenberg-Marquardt damping `λ`.
    pub lambda: f64,
    /// Hessian of robust factors.
    pub hessian: RobustHessian,
    /// The unary terms at the linearisation point were parked in the nodes' slots by the
    /// previous [`back_sweep`] (which evaluated them at its trial point, with the same Hessian
    /// type): read them instead of evaluating the factors a second time.
    pub reuse: bool,
}

/// What an elimination sweep found at the linearisation point.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Linearised {
    /// `F` at the linearisation point, and `max |g|` there; only without `reuse` (then NaN),
    /// which the solver needs only for the first sweep.
    pub cost: f64,
    pub max_gradient: f64,
    /// `Err` if a pivot was not positive definite (then `G`, `u` are meaningless, but `cost`
    /// and `max_gradient` are still right: the sweep goes on evaluating).
    pub factorised: Result<(), NotPositiveDefinite>,
}

/// What a back-substitution sweep found at the trial point.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Trial {
    /// `F(x + Δx)` (module docs).
    pub cost: f64,
    /// `F(x + Δx) − F(x)` summed factor by factor (only with `ROBUST`, else 0).
    pub delta: f64,
    pub max_gradient: f64,
    /// Largest step component, metres (NaN if any is NaN).
    pub max_step: f64,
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

/// The unary terms of `node`, whose factors are next at the front (`front`) or back of the
/// sorted cursor; advances the cursor past them. Their Cauchy kernels' `ρ` (or `Δρ`) go into
/// `log`, the sweep's running [`LogSum`].
#[inline(always)]
#[allow(clippy::too_many_arguments)] // an inlined part of one loop, not an API
pub(crate) fn node_unary<B: Block, const ROBUST: bool, const HESSIAN: bool, const DELTA: bool>(
    cursor: &mut &[Unary],
    log: &mut LogSum,
    front: bool,
    node: usize,
    p: V2,
    x_old: V2,
    dx: V2,
    newton: bool,
) -> Terms<B::Sym> {
    let mut t = Terms {
        g: V2::ZERO,
        a: B::ZERO,
        rho: V2::ZERO,
        delta: V2::ZERO,
    };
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
        B::add_unary::<ROBUST, HESSIAN, DELTA>(&mut t, log, f, p, x_old, dx, newton);
    }
    t
}

/// Keep a node's estimate before the step in its `dx` slot (see [`restore`]).
#[inline(always)]
pub(crate) fn save_estimate(node: &mut NodeScratch, x: V2) {
    node.dx = x.to_vector();
}

/// Undo a [`back_sweep`]'s move to the trial point: `x ← x_old`, bit for bit (the solver calls
/// it for a step it does not accept; the next elimination does not read the saved copies).
pub(crate) fn restore(x: &mut [Vector2<f64>], ws: &[NodeScratch]) {
    for (x, s) in x.iter_mut().zip(ws) {
        *x = s.dx;
    }
}
