//! Block-tridiagonal factorisation, solve and marginal covariances, all in O(n).
//!
//! # The system
//!
//! The chain's normal equations (see [`problem`](crate::problem)) are `H Δx = −g` with
//!
//! ```text
//!     ⎡ A₀   −Ω₀                 ⎤
//! H = ⎢ −Ω₀   A₁   −Ω₁           ⎥      Aᵢ, Ωᵢ symmetric 2×2
//!     ⎢       −Ω₁   A₂   ⋱       ⎥
//!     ⎣             ⋱   A_{n−1}  ⎦
//! ```
//!
//! # Block LDLᵀ, fused with the forward substitution
//!
//! `H = L D Lᵀ` with `L` unit lower block-bidiagonal, `L_{i+1,i} = −Ωᵢ Dᵢ⁻¹`. Writing
//! `Gᵢ = Dᵢ⁻¹ Ωᵢ` (so that `Ωᵢ Dᵢ⁻¹ = Gᵢᵀ`):
//!
//! ```text
//! D₀ = A₀ + λ diag(A₀)                     y₀ = −g₀
//! Dᵢ = Aᵢ + λ diag(Aᵢ) − Ω_{i−1} G_{i−1}    yᵢ = −gᵢ + Ω_{i−1} u_{i−1}
//! uᵢ = Dᵢ⁻¹ yᵢ,   Gᵢ = Dᵢ⁻¹ Ωᵢ
//! ```
//!
//! where `λ ≥ 0` is the Levenberg-Marquardt damping (Marquardt's diagonal scaling, so that it
//! does not depend on the units of the axes). `Ω_{i−1} G_{i−1} = Ω D⁻¹ Ω` is symmetric, so only
//! its upper triangle is formed. Every `Dᵢ` must be positive definite (checked by Sylvester's
//! criterion on the 2×2 block, which is exactly the condition for `H` to be positive definite);
//! if one is not, the factorisation stops and reports it.
//!
//! # Back substitution
//!
//! ```text
//! Δx_{n−1} = u_{n−1},     Δxᵢ = uᵢ + Gᵢ Δx_{i+1}
//! ```
//!
//! # Marginal covariances
//!
//! The diagonal blocks `Σᵢ = (H⁻¹)ᵢᵢ` follow from the same factors with one more backward pass
//! (the block-tridiagonal inverse recursion, the same algebra as a Rauch–Tung–Striebel
//! smoother):
//!
//! ```text
//! Σ_{n−1} = D_{n−1}⁻¹,      Σᵢ = Dᵢ⁻¹ + Gᵢ Σ_{i+1} Gᵢᵀ
//! ```
//!
//! # Twisted order: eliminating from both ends
//!
//! The elimination is a serial recurrence (`Dᵢ` needs `D_{i−1}⁻¹`), so its speed is set by
//! the latency of one step (a 2×2 determinant, a division, two 2×2 products), not by the
//! arithmetic throughput. The sweep therefore runs from both ends at once and meets at the
//! middle node `m = ⌊n/2⌋` (a "twisted" or burn-at-both-ends factorisation): nodes `0 … m−1`
//! are eliminated upwards with `Gᵢ = Dᵢ⁻¹ Ωᵢ` as above, nodes `n−1 … m+1` downwards with the
//! mirrored `Gᵢ = Dᵢ⁻¹ Ω_{i−1}`, the two independent recurrences interleaved in one loop so
//! that the processor overlaps their latencies. At the middle node both couplings meet:
//!
//! ```text
//! D_m = A_m + λ diag(A_m) − Ω_{m−1} G_{m−1} − Ω_m G_{m+1}
//! Δx_m = D_m⁻¹ (−g_m + Ω_{m−1} u_{m−1} + Ω_m u_{m+1})
//! ```
//!
//! and the back substitution and the marginal recursion run outwards from `m` in both
//! directions (`Δxᵢ = uᵢ + Gᵢ Δx_{i±1}`, `Σᵢ = Dᵢ⁻¹ + Gᵢ Σ_{i±1} Gᵢᵀ`). Within a step, the
//! division is kept off the critical path by forming `adj(D) Ω` and `Ω adj(D) Ω` while
//! `1 / det D` is computed, and scaling afterwards.
//!
//! The elimination is fused with the linearisation, and the back substitution with the
//! evaluation of the trial point, in the [`sweep`](crate::sweep) module.
//!
//! Each pass is one sweep over the nodes with a constant amount of work and no storage beyond
//! one [`NodeScratch`](crate::NodeScratch) per node: O(n) time and memory, no dense matrix, no recursion, no heap.
//! Pivoting is not needed: `H` is symmetric positive definite, and the 2×2 blocks are inverted
//! in closed form.

use nalgebra::{Matrix2, Vector2};

use crate::algebra::Sym2;
use crate::error::{Error, Input};
use crate::kernel::RobustHessian;
use crate::problem::ChainProblem;
use crate::sweep::full::Full2;
use crate::sweep::{Elimination, eliminate_sweep, stored_inverse};
use crate::workspace::Workspace;

/// Per-node marginal covariances `Σᵢ = (H⁻¹)ᵢᵢ` (m², 2×2) at the estimate `nodes`, in O(n).
///
/// `H` is the Gauss-Newton Hessian at `nodes`, with the robust kernels' IRLS weights
/// `ρ'(s)` evaluated there (the usual Laplace approximation of g2o and GTSAM): call it with the
/// solution of a solve. `out` must have one entry per node; `workspace` is overwritten.
///
/// On error `out` is left unchanged: it is written only after the factorisation succeeded.
///
/// A problem with bend factors ([`ChainProblem::is_bent`]) needs the bend storage as well
/// ([`Workspace::with_bend`]); its marginals come from the banded inverse recursion of
/// [`block_pentadiagonal`](crate::block_pentadiagonal), also O(n).
///
/// ```
/// use cable_graph::{Between, ChainProblem, NodeScratch, Unary, Workspace, marginal_covariances};
/// use nalgebra::{Matrix2, Vector2};
/// let between = [Between::isotropic(Vector2::new(1.0, 0.0), 1.0)];
/// let unary = [Unary::isotropic(0, Vector2::zeros(), 1.0)];
/// let problem = ChainProblem::try_new(2, &between, &unary).unwrap();
/// let nodes = [Vector2::zeros(), Vector2::new(1.0, 0.0)];
/// let mut storage = [NodeScratch::ZERO; 2];
/// let mut out = [Matrix2::zeros(); 2];
/// marginal_covariances(&problem, &nodes, &mut Workspace::new(&mut storage), &mut out).unwrap();
/// // Node 0 is pinned with σ² = 1, node 1 adds a between factor of σ² = 1 in series.
/// assert!((out[0] - Matrix2::<f64>::identity()).abs().max() < 1e-15);
/// assert!((out[1] - Matrix2::<f64>::identity() * 2.0).abs().max() < 1e-15);
/// ```
pub fn marginal_covariances(
    problem: &ChainProblem<'_>,
    nodes: &[Vector2<f64>],
    workspace: &mut Workspace<'_>,
    out: &mut [Matrix2<f64>],
) -> Result<(), Error> {
    let n = problem.len();
    problem.check_nodes(nodes)?;
    if out.len() != n {
        return Err(Error::LengthMismatch {
            input: Input::Output,
            expected: n,
            found: out.len(),
        });
    }
    if problem.is_bent() {
        let (ws, bend) = workspace.bent_mut(n)?;
        return crate::block_pentadiagonal::marginals(problem, nodes, ws, bend, out)
            .map_err(|_| Error::SingularHessian);
    }
    let ws = workspace.nodes_mut(n)?;
    let cfg = Elimination {
        lambda: 0.0,
        hessian: RobustHessian::Irls,
        reuse: false,
    };
    // Always with full blocks: their `Gᵢ` fills the whole `gain` slot, which the recursion
    // below reads as a matrix (a diagonal problem has diagonal blocks there, exactly).
    let lin = if problem.is_robust() {
        eliminate_sweep::<Full2, true, true>(problem, nodes, ws, &cfg)
    } else {
        eliminate_sweep::<Full2, true, false>(problem, nodes, ws, &cfg)
    };
    if !lin.cost.is_finite() || lin.factorised.is_err() {
        return Err(Error::SingularHessian);
    }
    let m = n / 2;
    let (ws_lower, ws_rest) = ws.split_at(m);
    let (out_lower, out_rest) = out.split_at_mut(m);
    // Σ_m = D_m⁻¹ (G_m = 0), then outwards: Σᵢ = Dᵢ⁻¹ + Gᵢ Σ_{i±1} Gᵢᵀ.
    let mut sigma_hi = Sym2::ZERO;
    for (s, o) in ws_rest.iter().zip(out_rest.iter_mut()) {
        let sigma = stored_inverse(s).add(sigma_hi.congruence(&s.gain));
        *o = sigma.to_matrix();
        sigma_hi = sigma;
    }
    let mut sigma_lo = ws_rest.first().map_or(Sym2::ZERO, stored_inverse);
    for (s, o) in ws_lower.iter().zip(out_lower.iter_mut()).rev() {
        let sigma = stored_inverse(s).add(sigma_lo.congruence(&s.gain));
        *o = sigma.to_matrix();
        sigma_lo = sigma;
    }
    Ok(())
}
