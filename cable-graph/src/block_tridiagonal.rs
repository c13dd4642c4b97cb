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
//! Each pass is one sweep over the nodes with a constant amount of work and no storage beyond
//! one [`NodeScratch`] per node: O(n) time and memory, no dense matrix, no recursion, no heap.
//! Pivoting is not needed: `H` is symmetric positive definite, and the 2×2 blocks are inverted
//! in closed form.

use nalgebra::{Matrix2, Vector2};

use crate::error::{Error, Input};
use crate::factors::Between;
use crate::problem::ChainProblem;
use crate::sym2::Sym2;
use crate::workspace::{NodeScratch, Workspace};

/// A pivot block `Dᵢ` was not positive definite.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct NotPositiveDefinite;

/// `Dᵢ = Aᵢ + λ diag(Aᵢ) − Ω_{i−1} G_{i−1}`.
#[inline]
fn pivot(a: Sym2, lambda: f64, omega_prev: Sym2, gain_prev: &Matrix2<f64>) -> Sym2 {
    let coupling = omega_prev.mul_mat_sym(gain_prev);
    Sym2 {
        a: a.a * (1.0 + lambda) - coupling.a,
        b: a.b - coupling.b,
        c: a.c * (1.0 + lambda) - coupling.c,
    }
}

/// Factorise `H + λ diag(H)` and run the forward substitution for `−g`, storing `Gᵢ` and `uᵢ`
/// in `ws`. `Aᵢ` and `gᵢ` are left intact so that a failed or rejected step can be retried with
/// more damping without linearising again.
pub(crate) fn factor_forward(
    ws: &mut [NodeScratch],
    between: &[Between],
    lambda: f64,
) -> Result<(), NotPositiveDefinite> {
    // Ω_{−1} = 0 and G_{−1} = 0 make the first node a special case of the general one.
    let mut omega_prev = Sym2::ZERO;
    let mut gain_prev = Matrix2::zeros();
    let mut u_prev = Vector2::zeros();
    // The last node has no between factor after it: Ω_{n−1} = 0 gives G_{n−1} = 0, which the
    // back substitution then uses without a special case.
    let omegas = between
        .iter()
        .map(|f| Sym2::from_matrix(&f.information))
        .chain(core::iter::once(Sym2::ZERO));
    for (node, omega) in ws.iter_mut().zip(omegas) {
        let d = pivot(node.a, lambda, omega_prev, &gain_prev);
        let d_inv = d.try_inverse_spd().ok_or(NotPositiveDefinite)?;
        let y = omega_prev.mul_vec(&u_prev) - node.g;
        node.u = d_inv.mul_vec(&y);
        node.gain = d_inv.mul_mat(&omega.to_matrix());
        omega_prev = omega;
        gain_prev = node.gain;
        u_prev = node.u;
    }
    Ok(())
}

/// Back substitution: `Δxᵢ = uᵢ + Gᵢ Δx_{i+1}`, stored in `dx`. Returns the largest step
/// component in metres (NaN if any is NaN).
///
/// Fused into the same sweep, because each touches every node once anyway: if `commit` is set
/// the previous trial point is first accepted (`x += dx`), and `A` and `g` are zeroed ready for
/// the next linearisation.
pub(crate) fn back_substitute(ws: &mut [NodeScratch], commit: bool) -> f64 {
    let mut dx_next = Vector2::zeros();
    let mut max_step: f64 = 0.0;
    for node in ws.iter_mut().rev() {
        if commit {
            node.x += node.dx;
        }
        let dx = node.u + node.gain * dx_next;
        node.dx = dx;
        node.a = Sym2::ZERO;
        node.g = Vector2::zeros();
        for c in [dx.x.abs(), dx.y.abs()] {
            if c > max_step || c.is_nan() {
                max_step = c;
            }
        }
        dx_next = dx;
    }
    max_step
}

/// Factorise `H` without damping or right-hand side, storing `Dᵢ⁻¹` in place of `Aᵢ` and `Gᵢ`.
fn factor_for_marginals(
    ws: &mut [NodeScratch],
    between: &[Between],
) -> Result<(), NotPositiveDefinite> {
    let mut omega_prev = Sym2::ZERO;
    let mut gain_prev = Matrix2::zeros();
    let omegas = between
        .iter()
        .map(|f| Sym2::from_matrix(&f.information))
        .chain(core::iter::once(Sym2::ZERO));
    for (node, omega) in ws.iter_mut().zip(omegas) {
        let d = pivot(node.a, 0.0, omega_prev, &gain_prev);
        let d_inv = d.try_inverse_spd().ok_or(NotPositiveDefinite)?;
        node.a = d_inv;
        node.gain = d_inv.mul_mat(&omega.to_matrix());
        omega_prev = omega;
        gain_prev = node.gain;
    }
    Ok(())
}

/// Per-node marginal covariances `Σᵢ = (H⁻¹)ᵢᵢ` (m², 2×2) at the estimate `nodes`, in O(n).
///
/// `H` is the Gauss-Newton Hessian at `nodes`, with the robust kernels' IRLS weights
/// `ρ'(s)` evaluated there (the usual Laplace approximation of g2o and GTSAM): call it with the
/// solution of a solve. `out` must have one entry per node; `workspace` is overwritten.
///
/// On error `out` is left unchanged, except that a [`Error::SingularHessian`] may be detected
/// only after part of the factorisation, which does not touch `out` either.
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
/// assert!((out[0] - Matrix2::identity()).abs().max() < 1e-15);
/// assert!((out[1] - 2.0 * Matrix2::identity()).abs().max() < 1e-15);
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
    let ws = workspace.nodes_mut(n)?;
    for (s, x) in ws.iter_mut().zip(nodes) {
        *s = NodeScratch {
            x: *x,
            ..NodeScratch::ZERO
        };
    }
    let lin = problem.linearise(ws, 0.0);
    if !lin.cost.is_finite() {
        return Err(Error::SingularHessian);
    }
    factor_for_marginals(ws, problem.between())
        .map_err(|NotPositiveDefinite| Error::SingularHessian)?;
    let mut sigma_next = Sym2::ZERO;
    for (s, o) in ws.iter().zip(out.iter_mut()).rev() {
        // Gᵢ = 0 for the last node, so this is Σ_{n−1} = D_{n−1}⁻¹ there.
        let sigma = s.a.add(sigma_next.congruence(&s.gain));
        *o = sigma.to_matrix();
        sigma_next = sigma;
    }
    Ok(())
}
