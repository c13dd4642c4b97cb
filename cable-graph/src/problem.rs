//! The validated chain problem, its cost, and its linearisation.
//!
//! # Cost
//!
//! For nodes `x₀ … x_{n−1}`, between factors `(δᵢ, Ωᵢ)` for `i = 0 … n−2`, optional bend
//! factors `(κᵢ, Ψᵢ)` for `i = 0 … n−3` and unary factors `(k, z, W, ρ)`:
//!
//! ```text
//! F(x) = ½ Σᵢ eᵢᵀ Ωᵢ eᵢ  +  ½ Σᵢ bᵢᵀ Ψᵢ bᵢ  +  ½ Σ_u ρ_u(e_uᵀ W_u e_u),
//!        eᵢ = x_{i+1} − x_i − δᵢ,   bᵢ = x_{i+2} − 2 x_{i+1} + x_i − κᵢ,   e_u = x_k − z
//! ```
//!
//! (the bend sum is empty for a problem built by [`ChainProblem::try_new`]).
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
//! are the between informations themselves, and `A_j`, `g_j` are formed on the fly by the
//! [`sweep`](crate::sweep)s, so none of them is ever stored.
//!
//! # Bend factors
//!
//! A bend factor's Jacobian on its nodes `(i, i+1, i+2)` is `(I, −2I, I)`, so it adds
//!
//! ```text
//! g_i += Ψᵢ bᵢ,   g_{i+1} −= 2 Ψᵢ bᵢ,   g_{i+2} += Ψᵢ bᵢ
//! H_ii += Ψᵢ,   H_{i+1,i+1} += 4 Ψᵢ,   H_{i+2,i+2} += Ψᵢ
//! H_{i,i+1} += −2 Ψᵢ,   H_{i+1,i+2} += −2 Ψᵢ,   H_{i,i+2} += Ψᵢ
//! ```
//!
//! and the normal equations become block pentadiagonal: see
//! [`block_pentadiagonal`](crate::block_pentadiagonal) for their O(n) solution.

use nalgebra::Vector2;

use crate::algebra::Sym2;
use crate::error::{Error, Input};
use crate::factors::{Bend, Between, InformationFault, Unary, check_information, is_finite_vec};
use crate::kernel::Kernel;

/// A chain of `n` nodes with its factors, validated once.
///
/// Holding one proves that every factor is finite, every information matrix is symmetric
/// positive definite, every unary factor names an existing node, every kernel scale is valid
/// and there are exactly `n − 1` between factors (and either no bend factor or exactly
/// `n − 2`, with the unary factors then sorted by node). The slices are borrowed immutably, so they
/// cannot change afterwards; solves then trust them.
#[derive(Debug, Clone, Copy)]
pub struct ChainProblem<'a> {
    n: usize,
    between: &'a [Between],
    bend: &'a [Bend],
    unary: &'a [Unary],
    robust: bool,
    sorted: bool,
    diagonal: bool,
}

impl<'a> ChainProblem<'a> {
    /// Validate a chain of `nodes` nodes.
    ///
    /// `between[i]` joins node `i` and `i + 1`, so `between.len()` must be `nodes − 1`.
    /// `unary` may be in any order, hold several factors on one node, or be empty (the
    /// Hessian is then singular, and a solve reports a numerical failure). Sorted by node
    /// (non-decreasing [`Unary::node`]) is fastest: the solver then meets each node's factors
    /// in order while it sweeps the chain; otherwise it scatters them in extra passes (see
    /// [`sweep`](crate::sweep)), about 1.5× slower.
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
        Self::try_new_bent(nodes, between, &[], unary)
    }

    /// Validate a chain of `nodes` nodes with bend (curvature) factors as well.
    ///
    /// `bend` is either empty (then this is [`Self::try_new`], and the problem is solved
    /// exactly as that one's) or holds exactly `nodes − 2` factors, `bend[i]` on nodes `i`,
    /// `i + 1`, `i + 2` ([`Bend`]). With bend factors the normal equations are block
    /// pentadiagonal ([`block_pentadiagonal`](crate::block_pentadiagonal)), the unary factors
    /// must be sorted by node ([`Error::UnsortedUnary`] otherwise), and a solve needs a bend
    /// workspace ([`Workspace::with_bend`](crate::Workspace::with_bend)). The bend factors
    /// are validated as the between factors are (finite `κ`, symmetric positive definite
    /// information) and reported with [`Input::Bend`].
    ///
    /// ```
    /// use cable_graph::{Bend, Between, ChainProblem, Error, Input, Unary};
    /// use nalgebra::Vector2;
    /// let between = [Between::isotropic(Vector2::new(1.0, 0.0), 0.5); 2];
    /// let bend = [Bend::isotropic(Vector2::zeros(), 0.01)];
    /// let unary = [Unary::isotropic(0, Vector2::zeros(), 1.0)];
    /// let problem = ChainProblem::try_new_bent(3, &between, &bend, &unary).unwrap();
    /// assert!(problem.is_bent());
    /// assert_eq!(
    ///     ChainProblem::try_new_bent(3, &between, &[bend[0]; 2], &unary).unwrap_err(),
    ///     Error::LengthMismatch { input: Input::Bend, expected: 1, found: 2 }
    /// );
    /// ```
    pub fn try_new_bent(
        nodes: usize,
        between: &'a [Between],
        bend: &'a [Bend],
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
        if !bend.is_empty() && bend.len() != nodes - 2 {
            return Err(Error::LengthMismatch {
                input: Input::Bend,
                expected: nodes - 2,
                found: bend.len(),
            });
        }
        for (index, f) in bend.iter().enumerate() {
            if !is_finite_vec(&f.kappa) {
                return Err(Error::NonFinite {
                    input: Input::Bend,
                    index,
                });
            }
            check_information(&f.information)
                .map_err(|fault| fault_error(fault, Input::Bend, index))?;
        }
        let mut diagonal = between.iter().all(|f| is_diagonal(&f.information))
            && bend.iter().all(|f| is_diagonal(&f.information));
        let mut previous_node = 0;
        let mut sorted = true;
        for (index, f) in unary.iter().enumerate() {
            sorted &= f.node >= previous_node;
            diagonal &= is_diagonal(&f.information);
            previous_node = f.node;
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
        if !bend.is_empty()
            && let Some(index) = first_unsorted(unary)
        {
            return Err(Error::UnsortedUnary { index });
        }
        Ok(ChainProblem {
            n: nodes,
            between,
            bend,
            unary,
            robust: unary.iter().any(|f| f.kernel != Kernel::Quadratic),
            sorted,
            diagonal,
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

    /// Whether the unary factors are sorted by node (the fast path; see
    /// [`sweep`](crate::sweep)).
    pub fn is_sorted(&self) -> bool {
        self.sorted
    }

    /// Whether the problem has bend factors ([`Self::try_new_bent`]).
    pub fn is_bent(&self) -> bool {
        !self.bend.is_empty()
    }

    /// Whether every information matrix (between and bend `Ω`, unary `W`) is diagonal: both
    /// off-diagonal entries exactly `0.0`. Then the `x` and `y` components of the normal
    /// equations decouple, and a solve of a sorted problem runs its sweeps with diagonal
    /// blocks, `x` and `y` as two lanes, which is faster (the private `sweep::diag` module's
    /// docs have the equations; with robust kernels it changes the Newton Hessian, see
    /// [`RobustHessian`](crate::RobustHessian)).
    ///
    /// ```
    /// use cable_graph::{Between, ChainProblem, Unary};
    /// use nalgebra::{Matrix2, Vector2};
    /// let between = [Between::isotropic(Vector2::new(1.0, 0.0), 0.5)];
    /// let unary = [Unary::isotropic(0, Vector2::zeros(), 1.0)];
    /// assert!(ChainProblem::try_new(2, &between, &unary).unwrap().is_diagonal());
    /// let tilted = [Unary::new(0, Vector2::zeros(), Matrix2::new(2.0, 0.5, 0.5, 1.0))];
    /// assert!(!ChainProblem::try_new(2, &between, &tilted).unwrap().is_diagonal());
    /// ```
    pub fn is_diagonal(&self) -> bool {
        self.diagonal
    }

    /// The between factors.
    pub fn between(&self) -> &'a [Between] {
        self.between
    }

    /// The bend factors (empty unless [`Self::is_bent`]).
    pub fn bend(&self) -> &'a [Bend] {
        self.bend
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
        for (triple, f) in nodes.windows(3).zip(self.bend) {
            if let [a, b, c] = triple {
                let e = c - 2.0 * b + a - f.kappa;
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
}

/// The index of the first unary factor whose node is below its predecessor's, if any.
fn first_unsorted(unary: &[Unary]) -> Option<usize> {
    unary
        .windows(2)
        .position(|pair| matches!(pair, [a, b] if b.node < a.node))
        .map(|i| i + 1)
}

/// Both off-diagonal entries are exactly zero (`-0.0` included).
fn is_diagonal(m: &nalgebra::Matrix2<f64>) -> bool {
    m.m12 == 0.0 && m.m21 == 0.0
}

fn fault_error(fault: InformationFault, input: Input, index: usize) -> Error {
    match fault {
        InformationFault::NonFinite => Error::NonFinite { input, index },
        InformationFault::NotPositiveDefinite => Error::NotPositiveDefinite { input, index },
    }
}
