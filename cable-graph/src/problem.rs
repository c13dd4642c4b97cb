//! The validated chain problem, its cost, and its linearisation.
//!
//! # Cost
//!
//! For nodes `x₀ … x_{n−1}`, between factors `(δᵢ, Ωᵢ)` for `i = 0 … n−2` and unary factors
//! `(k, z, W, ρ)`:
//!
//! ```text
//! F(x) = ½ Σᵢ eᵢᵀ Ωᵢ eᵢ  +  ½ Σ_u ρ_u(e_uᵀ W_u e_u),
//!        eᵢ = x_{i+1} − x_i − δᵢ,        e_u = x_k − z
//! ```
//!
//! # Linearisation (normal equations)
//!
//! With weights `w_u = ρ'_u(s_u)` the gradient and the Hessian are
//!
//! ```text
//! g_j = Σ_{u on j} w_u W_u e_u  +  Ω_{j−1} e_{j−1}  −  Ω_j e_j
//! H_jj = A_j = Σ_{u on j} K_u  +  Ω_{j−1}  +  Ω_j            (terms that exist)
//! H_j,j+1 = H_j+1,jᵀ = −Ω_j,                 all other blocks zero
//! ```
//!
//! where `K_u = w_u W_u` (IRLS) or `K_u = w_u W_u + β_u (W_u e_u)(W_u e_u)ᵀ` with `β_u = 2ρ''_u(s_u)` (Newton,
//! see [`kernel`](crate::kernel)); for a quadratic factor both are `W_u`, and for a linear
//! problem `H` is the exact Hessian of `F`.
//!
//! `H Δx = −g` is block tridiagonal with 2×2 blocks; see
//! [`block_tridiagonal`](crate::block_tridiagonal) for its solution. The off-diagonal blocks
//! are the between informations themselves, so only `A_j` and `g_j` are stored.

use nalgebra::Vector2;

use crate::error::{Error, Input};
use crate::factors::{Between, InformationFault, Unary, check_information, is_finite_vec};
use crate::kernel::{Kernel, RobustHessian};
use crate::sym2::Sym2;
use crate::workspace::NodeScratch;

/// A chain of `n` nodes with its factors, validated once.
///
/// Holding one proves that every factor is finite, every information matrix is symmetric
/// positive definite, every unary factor names an existing node, every kernel scale is valid
/// and there are exactly `n − 1` between factors. The slices are borrowed immutably, so they
/// cannot change afterwards; solves then trust them.
#[derive(Debug, Clone, Copy)]
pub struct ChainProblem<'a> {
    n: usize,
    between: &'a [Between],
    unary: &'a [Unary],
    robust: bool,
}

impl<'a> ChainProblem<'a> {
    /// Validate a chain of `nodes` nodes.
    ///
    /// `between[i]` joins node `i` and `i + 1`, so `between.len()` must be `nodes − 1`.
    /// `unary` may be empty (the Hessian is then singular, and a solve reports a numerical
    /// failure), hold several factors on one node, and be in any order.
    ///
    /// ```
    /// use cable_graph::{Between, ChainProblem, Error, Unary};
    /// use nalgebra::Vector2;
    /// let between = [Between::isotropic(Vector2::new(1.0, 0.0), 0.5)];
    /// let unary = [Unary::isotropic(0, Vector2::zeros(), 1.0)];
    /// assert!(ChainProblem::try_new(2, &between, &unary).is_ok());
    /// let bad = [Unary::isotropic(5, Vector2::zeros(), 1.0)];
    /// assert_eq!(
    ///     ChainProblem::try_new(2, &between, &bad).unwrap_err(),
    ///     Error::NodeOutOfRange { factor: 0, node: 5, nodes: 2 }
    /// );
    /// ```
    pub fn try_new(
        nodes: usize,
        between: &'a [Between],
        unary: &'a [Unary],
    ) -> Result<Self, Error> {
        if nodes < 2 {
            return Err(Error::TooFewNodes { nodes });
        }
        if between.len() != nodes - 1 {
            return Err(Error::LengthMismatch {
                input: Input::Between,
                expected: nodes - 1,
                found: between.len(),
            });
        }
        for (index, f) in between.iter().enumerate() {
            if !is_finite_vec(&f.delta) {
                return Err(Error::NonFinite {
                    input: Input::Between,
                    index,
                });
            }
            check_information(&f.information)
                .map_err(|fault| fault_error(fault, Input::Between, index))?;
        }
        for (index, f) in unary.iter().enumerate() {
            if f.node >= nodes {
                return Err(Error::NodeOutOfRange {
                    factor: index,
                    node: f.node,
                    nodes,
                });
            }
            if !is_finite_vec(&f.target) {
                return Err(Error::NonFinite {
                    input: Input::Unary,
                    index,
                });
            }
            check_information(&f.information)
                .map_err(|fault| fault_error(fault, Input::Unary, index))?;
            if !f.kernel.is_valid() {
                return Err(Error::InvalidKernelScale { index });
            }
        }
        Ok(ChainProblem {
            n: nodes,
            between,
            unary,
            robust: unary.iter().any(|f| f.kernel != Kernel::Quadratic),
        })
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Always false: a chain has at least two nodes. (Present for API symmetry with `len`.)
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Whether any unary factor has a robust kernel (otherwise the problem is linear).
    pub fn is_robust(&self) -> bool {
        self.robust
    }

    /// The between factors.
    pub fn between(&self) -> &'a [Between] {
        self.between
    }

    /// The unary factors.
    pub fn unary(&self) -> &'a [Unary] {
        self.unary
    }

    /// The cost `F(x)` (module docs) at `nodes`, in O(n) with no workspace.
    ///
    /// ```
    /// use cable_graph::{Between, ChainProblem, Unary};
    /// use nalgebra::Vector2;
    /// let between = [Between::isotropic(Vector2::new(1.0, 0.0), 1.0)];
    /// let unary = [Unary::isotropic(0, Vector2::zeros(), 1.0)];
    /// let problem = ChainProblem::try_new(2, &between, &unary).unwrap();
    /// let cost = problem.cost(&[Vector2::new(1.0, 0.0), Vector2::new(1.0, 0.0)]).unwrap();
    /// assert_eq!(cost, 1.0); // ½·1 (between) + ½·1 (unary)
    /// ```
    pub fn cost(&self, nodes: &[Vector2<f64>]) -> Result<f64, Error> {
        self.check_nodes(nodes)?;
        let mut sum = 0.0;
        for (pair, f) in nodes.windows(2).zip(self.between) {
            if let [a, b] = pair {
                let e = b - a - f.delta;
                sum += Sym2::from_matrix(&f.information).quad(&e);
            }
        }
        for f in self.unary {
            if let Some(x) = nodes.get(f.node) {
                let e = x - f.target;
                sum += f.kernel.rho(Sym2::from_matrix(&f.information).quad(&e));
            }
        }
        Ok(0.5 * sum)
    }

    /// Check a node slice: right length, all finite.
    pub(crate) fn check_nodes(&self, nodes: &[Vector2<f64>]) -> Result<(), Error> {
        if nodes.len() != self.n {
            return Err(Error::LengthMismatch {
                input: Input::Node,
                expected: self.n,
                found: nodes.len(),
            });
        }
        match nodes.iter().position(|x| !is_finite_vec(x)) {
            Some(index) => Err(Error::NonFinite {
                input: Input::Node,
                index,
            }),
            None => Ok(()),
        }
    }

    /// Accumulate the cost, gradient and diagonal Hessian blocks into `ws` (whose `a` and `g`
    /// must be zero on entry and whose length must be `n`), at `x` (`TRIAL = false`) or at the
    /// trial point `x + dx` (`TRIAL = true`).
    ///
    /// Reading the trial point as `x + dx` saves storing it, and lets the trial pass also sum
    /// the cost *change* factor by factor, `ΔF = ½ Σ (ρ(s + Δs) − ρ(s))` with
    /// `Δs = Δeᵀ W (2e + Δe)`: near convergence `ΔF` is far below the rounding error of `F`
    /// itself (F ≈ 10³ on the benchmark, its last bit ≈ 10⁻¹³), so comparing two totals would
    /// reject good steps at random.
    ///
    /// Unary factors are scattered first (they may come in any order); the between pass then
    /// streams through the chain once and finalises each node's gradient as it leaves it, so
    /// the gradient's max-norm comes for free.
    ///
    /// With `HESSIAN = false` only the cost and gradient are formed and `A` is left alone:
    /// without robust kernels the Hessian is the same at every point, so the solver forms it
    /// once per solve. The factor-by-factor cost change is only summed for robust problems
    /// (for a quadratic `F` the solver knows the sign of the change without it).
    pub(crate) fn linearise<const TRIAL: bool, const HESSIAN: bool>(
        &self,
        ws: &mut [NodeScratch],
        hessian: RobustHessian,
    ) -> Linearisation {
        let newton = hessian == RobustHessian::Newton;
        let with_delta = TRIAL && self.robust;
        let mut sum = 0.0;
        let mut delta = 0.0;
        for f in self.unary {
            // Validated at construction: every index is in range.
            if let Some(node) = ws.get_mut(f.node) {
                let x = if TRIAL { node.x + node.dx } else { node.x };
                let e = x - f.target;
                let w = Sym2::from_matrix(&f.information);
                let we = w.mul_vec(&e);
                let s = e.dot(&we);
                let (rho, weight, beta) = if newton {
                    f.kernel.rho_weight_curvature(s)
                } else {
                    let (rho, weight) = f.kernel.rho_and_weight(s);
                    (rho, weight, 0.0)
                };
                sum += rho;
                if with_delta {
                    let e_old = node.x - f.target;
                    let ds = node.dx.dot(&w.mul_vec(&(2.0 * e_old + node.dx)));
                    delta += f.kernel.rho_difference(w.quad(&e_old), ds, s);
                }
                node.g += we * weight;
                if HESSIAN {
                    let mut h = w.scale(weight);
                    if beta != 0.0 {
                        h = h.add(Sym2 {
                            a: beta * we.x * we.x,
                            b: beta * we.x * we.y,
                            c: beta * we.y * we.y,
                        });
                    }
                    node.a = node.a.add(h);
                }
            }
        }

        let mut max_gradient = 0.0;
        let mut iter = ws.iter_mut();
        if let Some(mut prev) = iter.next() {
            for (cur, f) in iter.zip(self.between) {
                let (x_prev, x_cur) = if TRIAL {
                    (prev.x + prev.dx, cur.x + cur.dx)
                } else {
                    (prev.x, cur.x)
                };
                let e = x_cur - x_prev - f.delta;
                let w = Sym2::from_matrix(&f.information);
                let we = w.mul_vec(&e);
                sum += e.dot(&we);
                if with_delta {
                    let e_old = cur.x - prev.x - f.delta;
                    let de = cur.dx - prev.dx;
                    delta += de.dot(&w.mul_vec(&(2.0 * e_old + de)));
                }
                prev.g -= we;
                max_gradient = max_abs(max_gradient, &prev.g);
                cur.g += we;
                if HESSIAN {
                    prev.a = prev.a.add(w);
                    cur.a = cur.a.add(w);
                }
                prev = cur;
            }
            max_gradient = max_abs(max_gradient, &prev.g);
        }
        Linearisation {
            cost: 0.5 * sum,
            delta: 0.5 * delta,
            max_gradient,
        }
    }
}

fn fault_error(fault: InformationFault, input: Input, index: usize) -> Error {
    match fault {
        InformationFault::NonFinite => Error::NonFinite { input, index },
        InformationFault::NotPositiveDefinite => Error::NotPositiveDefinite { input, index },
    }
}

/// `max(m, |v.x|, |v.y|)`, propagating NaN (so that a NaN gradient never passes a convergence
/// test): `f64::max` would silently drop it.
#[inline]
fn max_abs(m: f64, v: &Vector2<f64>) -> f64 {
    let mut out = m;
    for c in [v.x.abs(), v.y.abs()] {
        // Once `out` is NaN, `c > out` is false and NaN sticks.
        if c > out || c.is_nan() {
            out = c;
        }
    }
    out
}

/// Result of one linearisation pass.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Linearisation {
    /// `F` at the linearisation point.
    pub cost: f64,
    /// `F(x + dx) − F(x)` summed factor by factor (trial passes of robust problems only,
    /// else 0).
    pub delta: f64,
    /// `max |g|` over all components.
    pub max_gradient: f64,
}
