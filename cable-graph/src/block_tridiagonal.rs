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
//! Each pass is one sweep over the nodes with a constant amount of work and no storage beyond
//! one [`NodeScratch`] per node: O(n) time and memory, no dense matrix, no recursion, no heap.
//! Pivoting is not needed: `H` is symmetric positive definite, and the 2×2 blocks are inverted
//! in closed form.

use nalgebra::{Matrix2, Vector2};

use crate::error::{Error, Input};
use crate::factors::Between;
use crate::kernel::RobustHessian;
use crate::problem::ChainProblem;
use crate::sym2::Sym2;
use crate::workspace::{NodeScratch, Workspace};

/// A pivot block `Dᵢ` was not positive definite.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct NotPositiveDefinite;

/// What one elimination step hands to the next in its direction.
#[derive(Clone, Copy)]
struct Carry {
    /// `Ω G` of the previous node (`Ω D⁻¹ Ω`, symmetric).
    coupling: Sym2,
    /// `Ω` between the previous node and this one.
    omega: Sym2,
    /// `u` of the previous node.
    u: Vector2<f64>,
}

impl Carry {
    const START: Carry = Carry {
        coupling: Sym2::ZERO,
        omega: Sym2::ZERO,
        u: Vector2::new(0.0, 0.0),
    };
}

/// `D = A + λ diag(A) − coupling`, its inverse, and the PD test, with the division's result
/// returned separately so that callers can overlap it with work on the adjugate.
#[inline(always)]
fn pivot(a: Sym2, lambda: f64, coupling: Sym2) -> Option<(Sym2, f64)> {
    let d = Sym2 {
        a: a.a * (1.0 + lambda) - coupling.a,
        b: a.b - coupling.b,
        c: a.c * (1.0 + lambda) - coupling.c,
    };
    let det = d.a * d.c - d.b * d.b;
    // `!(x > 0)` rather than `x <= 0` so that NaN also fails.
    if !(d.a > 0.0 && det > 0.0) {
        return None;
    }
    let r = 1.0 / det;
    if !r.is_finite() {
        return None;
    }
    // adj(D) = [[c, −b], [−b, a]]; D⁻¹ = adj(D) / det.
    Some((
        Sym2 {
            a: d.c,
            b: -d.b,
            c: d.a,
        },
        r,
    ))
}

/// One elimination step on `node` with the next coupling `omega_out` in the sweep direction:
/// stores `G = D⁻¹ Ω_out` and `u = D⁻¹ y`, returns the carry for the next node.
#[inline(always)]
fn eliminate(
    node: &mut NodeScratch,
    lambda: f64,
    carry: &Carry,
    omega_out: Sym2,
) -> Result<Carry, NotPositiveDefinite> {
    let (adj, r) = pivot(node.a, lambda, carry.coupling).ok_or(NotPositiveDefinite)?;
    // Independent of r: these overlap with the division.
    let gain_unscaled = adj.mul_mat(&omega_out.to_matrix());
    let coupling_unscaled = omega_out.mul_mat_sym(&gain_unscaled);
    let y = carry.omega.mul_vec(&carry.u) - node.g;
    let u = adj.mul_vec(&y) * r;
    node.u = u;
    node.gain = gain_unscaled * r;
    Ok(Carry {
        coupling: coupling_unscaled.scale(r),
        omega: omega_out,
        u,
    })
}

/// As [`eliminate`] without a right-hand side, storing `D⁻¹` in place of `A`.
#[inline(always)]
fn eliminate_for_marginals(
    node: &mut NodeScratch,
    carry: &Carry,
    omega_out: Sym2,
) -> Result<Carry, NotPositiveDefinite> {
    let (adj, r) = pivot(node.a, 0.0, carry.coupling).ok_or(NotPositiveDefinite)?;
    let gain_unscaled = adj.mul_mat(&omega_out.to_matrix());
    let coupling_unscaled = omega_out.mul_mat_sym(&gain_unscaled);
    node.a = adj.scale(r);
    node.gain = gain_unscaled * r;
    Ok(Carry {
        coupling: coupling_unscaled.scale(r),
        omega: omega_out,
        u: Vector2::zeros(),
    })
}

/// The chain split for the twisted order: nodes `0..m` (eliminated upwards), the middle node
/// `m`, nodes `m+1..n` (eliminated downwards), and the between factors of each side
/// (`between[0..m]` couple the lower side upwards, `between[m..n−1]` the upper side
/// downwards). `None` only if the slices are inconsistent, which validation excludes.
struct Split<'w, 'b> {
    lower: &'w mut [NodeScratch],
    middle: &'w mut NodeScratch,
    upper: &'w mut [NodeScratch],
    lower_between: &'b [Between],
    upper_between: &'b [Between],
}

fn split<'w, 'b>(ws: &'w mut [NodeScratch], between: &'b [Between]) -> Option<Split<'w, 'b>> {
    let m = ws.len() / 2;
    let (lower, rest) = ws.split_at_mut(m);
    let (middle, upper) = rest.split_first_mut()?;
    let lower_between = between.get(..m)?;
    let upper_between = between.get(m..)?;
    Some(Split {
        lower,
        middle,
        upper,
        lower_between,
        upper_between,
    })
}

fn omega(f: &Between) -> Sym2 {
    Sym2::from_matrix(&f.information)
}

/// Factorise `H + λ diag(H)` in twisted order and solve for `−g`, storing `Gᵢ`, `uᵢ` and, at
/// the middle node, the step `Δx_m` in `dx`. `Aᵢ` and `gᵢ` are left intact so that a failed or
/// rejected step can be retried with more damping without linearising again.
pub(crate) fn factor_forward(
    ws: &mut [NodeScratch],
    between: &[Between],
    lambda: f64,
) -> Result<(), NotPositiveDefinite> {
    let sp = split(ws, between).ok_or(NotPositiveDefinite)?;
    let mut lower = sp.lower.iter_mut().zip(sp.lower_between.iter().map(omega));
    let mut upper = sp
        .upper
        .iter_mut()
        .rev()
        .zip(sp.upper_between.iter().rev().map(omega));
    let mut lo = Carry::START;
    let mut hi = Carry::START;
    // The upper side is never longer than the lower one, and `zip` drops the first
    // iterator's item when the second runs out: upper first, then the lower remainder.
    for ((hn, ho), (ln, lo_out)) in upper.by_ref().zip(lower.by_ref()) {
        let next_hi = eliminate(hn, lambda, &hi, ho)?;
        let next_lo = eliminate(ln, lambda, &lo, lo_out)?;
        hi = next_hi;
        lo = next_lo;
    }
    for (ln, lo_out) in lower {
        lo = eliminate(ln, lambda, &lo, lo_out)?;
    }
    let mid = sp.middle;
    let coupling = lo.coupling.add(hi.coupling);
    let (adj, r) = pivot(mid.a, lambda, coupling).ok_or(NotPositiveDefinite)?;
    let y = lo.omega.mul_vec(&lo.u) + hi.omega.mul_vec(&hi.u) - mid.g;
    mid.u = adj.mul_vec(&y) * r;
    mid.gain = Matrix2::zeros();
    Ok(())
}

/// One back-substitution step `Δx = u + G Δx_prev`, with the bookkeeping fused into the sweep
/// (each touches every node once anyway): fold an accepted trial point into `x` first, zero the
/// accumulators for the next linearisation, track the largest step.
#[inline(always)]
fn back_step(
    node: &mut NodeScratch,
    dx_prev: &Vector2<f64>,
    commit: bool,
    zero_hessian: bool,
    max_step: &mut f64,
) -> Vector2<f64> {
    if commit {
        node.x += node.dx;
    }
    let dx = node.u + node.gain * dx_prev;
    node.dx = dx;
    if zero_hessian {
        node.a = Sym2::ZERO;
    }
    node.g = Vector2::zeros();
    for c in [dx.x.abs(), dx.y.abs()] {
        // NaN sticks: `c > NaN` is false, and a NaN `c` replaces the maximum.
        if c > *max_step || c.is_nan() {
            *max_step = c;
        }
    }
    dx
}

/// Back substitution outwards from the middle node. Returns the largest step component in
/// metres (NaN if any is NaN). If `commit`, the previous trial point is first accepted
/// (`x += dx`); `g` (and `A` if `zero_hessian`) are zeroed ready for the next linearisation.
pub(crate) fn back_substitute(
    ws: &mut [NodeScratch],
    between: &[Between],
    commit: bool,
    zero_hessian: bool,
) -> f64 {
    let mut max_step: f64 = 0.0;
    let Some(sp) = split(ws, between) else {
        return f64::NAN;
    };
    // G = 0 at the middle: Δx_m = u_m.
    let dx_mid = back_step(
        sp.middle,
        &Vector2::zeros(),
        commit,
        zero_hessian,
        &mut max_step,
    );
    let mut lower = sp.lower.iter_mut().rev();
    let mut upper = sp.upper.iter_mut();
    let mut dx_lo = dx_mid;
    let mut dx_hi = dx_mid;
    for (hn, ln) in upper.by_ref().zip(lower.by_ref()) {
        dx_hi = back_step(hn, &dx_hi, commit, zero_hessian, &mut max_step);
        dx_lo = back_step(ln, &dx_lo, commit, zero_hessian, &mut max_step);
    }
    for ln in lower {
        dx_lo = back_step(ln, &dx_lo, commit, zero_hessian, &mut max_step);
    }
    max_step
}

/// Factorise `H` in twisted order without damping or right-hand side, storing `Dᵢ⁻¹` in
/// place of `Aᵢ` and `Gᵢ` (the middle node gets its full `D_m⁻¹ = Σ_m`, `G_m = 0`).
fn factor_for_marginals(
    ws: &mut [NodeScratch],
    between: &[Between],
) -> Result<(), NotPositiveDefinite> {
    let sp = split(ws, between).ok_or(NotPositiveDefinite)?;
    let mut lower = sp.lower.iter_mut().zip(sp.lower_between.iter().map(omega));
    let mut upper = sp
        .upper
        .iter_mut()
        .rev()
        .zip(sp.upper_between.iter().rev().map(omega));
    let mut lo = Carry::START;
    let mut hi = Carry::START;
    for ((hn, ho), (ln, lo_out)) in upper.by_ref().zip(lower.by_ref()) {
        let next_hi = eliminate_for_marginals(hn, &hi, ho)?;
        let next_lo = eliminate_for_marginals(ln, &lo, lo_out)?;
        hi = next_hi;
        lo = next_lo;
    }
    for (ln, lo_out) in lower {
        lo = eliminate_for_marginals(ln, &lo, lo_out)?;
    }
    let mid = sp.middle;
    let (adj, r) = pivot(mid.a, 0.0, lo.coupling.add(hi.coupling)).ok_or(NotPositiveDefinite)?;
    mid.a = adj.scale(r);
    mid.gain = Matrix2::zeros();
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
    let ws = workspace.nodes_mut(n)?;
    for (s, x) in ws.iter_mut().zip(nodes) {
        *s = NodeScratch {
            x: *x,
            ..NodeScratch::ZERO
        };
    }
    let lin = problem.linearise::<false, true>(ws, RobustHessian::Irls);
    if !lin.cost.is_finite() {
        return Err(Error::SingularHessian);
    }
    factor_for_marginals(ws, problem.between())
        .map_err(|NotPositiveDefinite| Error::SingularHessian)?;
    let m = n / 2;
    let (ws_lower, ws_rest) = ws.split_at(m);
    let (out_lower, out_rest) = out.split_at_mut(m);
    // Σ_m = D_m⁻¹ (G_m = 0), then outwards: Σᵢ = Dᵢ⁻¹ + Gᵢ Σ_{i±1} Gᵢᵀ.
    let mut sigma_hi = Sym2::ZERO;
    for (s, o) in ws_rest.iter().zip(out_rest.iter_mut()) {
        let sigma = s.a.add(sigma_hi.congruence(&s.gain));
        *o = sigma.to_matrix();
        sigma_hi = sigma;
    }
    let mut sigma_lo = ws_rest.first().map_or(Sym2::ZERO, |s| s.a);
    for (s, o) in ws_lower.iter().zip(out_lower.iter_mut()).rev() {
        let sigma = s.a.add(sigma_lo.congruence(&s.gain));
        *o = sigma.to_matrix();
        sigma_lo = sigma;
    }
    Ok(())
}
