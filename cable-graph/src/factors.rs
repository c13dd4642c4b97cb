//! Factor types: plain data, validated once by [`ChainProblem::try_new`](crate::ChainProblem)
//! (or [`ChainProblem::try_new_bent`](crate::ChainProblem::try_new_bent)).
//!
//! Factors are plain `Copy` structs with public fields so that a caller can fill a slice of
//! 100,000 of them in place (from a prior map, or from flash on a microcontroller) without
//! going through a constructor per element. Validity (finite values, symmetric positive definite
//! information, node indices in range, valid kernel scales) is checked once for the whole slice
//! when the [`ChainProblem`](crate::ChainProblem) is built, and the solver trusts it afterwards.
//!
//! # Residual conventions
//!
//! * [`Between`] `i` joins node `i` and node `i + 1`:
//!   `eᵢ = (x_{i+1} − x_i) − δᵢ`, cost `½ eᵢᵀ Ωᵢ eᵢ`.
//! * [`Bend`] `i` joins nodes `i`, `i + 1` and `i + 2`: the second difference
//!   `eᵢ = (x_{i+2} − 2 x_{i+1} + x_i) − κᵢ`, cost `½ eᵢᵀ Ωᵢ eᵢ`. `κᵢ` is the expected second
//!   difference in metres: for nodes `h` apart along a route of curvature `k`, the lateral
//!   component of `κ` is about `k h²` (a straight prior has `κ = 0`).
//! * [`Unary`] on node `k`: `e = x_k − z`, cost `½ ρ(eᵀ W e)`. (The opposite sign convention,
//!   `z − x_k`, gives the same cost, gradient and Hessian; this crate uses `x_k − z`.)

use nalgebra::{Matrix2, Vector2};

use crate::algebra::{Sym2, is_finite_bits, is_positive_finite_bits};
use crate::kernel::Kernel;

/// A quadratic relative ("shape") factor between consecutive nodes `i` and `i + 1`.
///
/// The factor's position in the between slice is `i`; there are exactly `n − 1` of them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Between {
    /// Expected displacement `δ = x_{i+1} − x_i`, metres.
    pub delta: Vector2<f64>,
    /// Information `Ω` (inverse covariance, 1/m²), symmetric positive definite.
    pub information: Matrix2<f64>,
}

impl Between {
    /// A between factor with a full information matrix.
    ///
    /// ```
    /// use cable_graph::Between;
    /// use nalgebra::{Matrix2, Vector2};
    /// let f = Between::new(Vector2::new(1.2, 0.0), Matrix2::new(4.0, 0.0, 0.0, 4.0));
    /// assert_eq!(f.information.m22, 4.0);
    /// ```
    pub const fn new(delta: Vector2<f64>, information: Matrix2<f64>) -> Self {
        Between { delta, information }
    }

    /// A between factor with the same standard deviation `sigma_m` on both axes:
    /// `Ω = I / σ²`.
    ///
    /// ```
    /// use cable_graph::Between;
    /// use nalgebra::Vector2;
    /// let f = Between::isotropic(Vector2::new(1.2, 0.0), 0.5);
    /// assert_eq!(f.information.m11, 4.0);
    /// ```
    pub fn isotropic(delta: Vector2<f64>, sigma_m: f64) -> Self {
        Between {
            delta,
            information: isotropic_information(sigma_m),
        }
    }
}

/// A quadratic curvature ("bend") factor on three consecutive nodes `i`, `i + 1`, `i + 2`.
///
/// Residual `e = (x_{i+2} − 2 x_{i+1} + x_i) − κ` (module docs). The factor's position in the
/// bend slice is `i`; a bent problem has exactly `n − 2` of them
/// ([`ChainProblem::try_new_bent`](crate::ChainProblem::try_new_bent)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bend {
    /// Expected second difference `κ = x_{i+2} − 2 x_{i+1} + x_i`, metres.
    pub kappa: Vector2<f64>,
    /// Information `Ω` (inverse covariance, 1/m²), symmetric positive definite.
    pub information: Matrix2<f64>,
}

impl Bend {
    /// A bend factor with a full information matrix.
    ///
    /// ```
    /// use cable_graph::Bend;
    /// use nalgebra::{Matrix2, Vector2};
    /// let f = Bend::new(Vector2::new(0.0, 0.01), Matrix2::new(1e4, 0.0, 0.0, 1e4));
    /// assert_eq!(f.information.m22, 1e4);
    /// ```
    pub const fn new(kappa: Vector2<f64>, information: Matrix2<f64>) -> Self {
        Bend { kappa, information }
    }

    /// A bend factor with the same standard deviation `sigma_m` on both axes:
    /// `Ω = I / σ²`.
    ///
    /// ```
    /// use cable_graph::Bend;
    /// use nalgebra::Vector2;
    /// let f = Bend::isotropic(Vector2::zeros(), 0.01);
    /// assert!((f.information.m11 - 1e4).abs() < 1e-9);
    /// ```
    pub fn isotropic(kappa: Vector2<f64>, sigma_m: f64) -> Self {
        Bend {
            kappa,
            information: isotropic_information(sigma_m),
        }
    }
}

/// An absolute factor on one node: a prior anchor or an observation, optionally robust.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unary {
    /// The node it acts on, `0..n`.
    pub node: usize,
    /// Target position `z`, metres. Residual `e = x_node − z`.
    pub target: Vector2<f64>,
    /// Information `W` (inverse covariance, 1/m²), symmetric positive definite.
    pub information: Matrix2<f64>,
    /// Loss on `s = eᵀ W e`.
    pub kernel: Kernel,
}

impl Unary {
    /// A quadratic unary factor with a full information matrix.
    ///
    /// ```
    /// use cable_graph::{Kernel, Unary};
    /// use nalgebra::{Matrix2, Vector2};
    /// let f = Unary::new(3, Vector2::new(3.6, 7.5), Matrix2::identity() / 9.0)
    ///     .with_kernel(Kernel::Cauchy { c: 1.0 });
    /// assert_eq!(f.node, 3);
    /// ```
    pub const fn new(node: usize, target: Vector2<f64>, information: Matrix2<f64>) -> Self {
        Unary {
            node,
            target,
            information,
            kernel: Kernel::Quadratic,
        }
    }

    /// A quadratic unary factor with standard deviation `sigma_m` on both axes.
    ///
    /// ```
    /// use cable_graph::Unary;
    /// use nalgebra::Vector2;
    /// let anchor = Unary::isotropic(0, Vector2::new(0.0, 0.0), 10.0);
    /// assert_eq!(anchor.information.m11, 0.01);
    /// ```
    pub fn isotropic(node: usize, target: Vector2<f64>, sigma_m: f64) -> Self {
        Unary::new(node, target, isotropic_information(sigma_m))
    }

    /// The same factor with another kernel.
    pub const fn with_kernel(mut self, kernel: Kernel) -> Self {
        self.kernel = kernel;
        self
    }
}

/// `I / σ²`. A non-finite or zero `σ` gives a non-finite or infinite information that
/// [`ChainProblem::try_new`](crate::ChainProblem::try_new) then rejects.
fn isotropic_information(sigma_m: f64) -> Matrix2<f64> {
    let w = 1.0 / (sigma_m * sigma_m);
    Matrix2::new(w, 0.0, 0.0, w)
}

/// How much `m12` and `m21` may differ, relative to the diagonal, before an information matrix
/// counts as asymmetric. Products such as `Rᵀ R` or a 2×2 inverse computed in floating point
/// are symmetric to a few ulps; anything larger is a caller mistake, not rounding.
const SYMMETRY_TOLERANCE: f64 = 1e-12;

/// Why an information matrix was rejected.
pub(crate) enum InformationFault {
    NonFinite,
    NotPositiveDefinite,
}

/// Validate an information matrix and return its upper triangle.
pub(crate) fn check_information(m: &Matrix2<f64>) -> Result<Sym2, InformationFault> {
    let finite = |v: f64| is_finite_bits(v);
    if !(finite(m.m11) && finite(m.m12) && finite(m.m21) && finite(m.m22)) {
        return Err(InformationFault::NonFinite);
    }
    if is_zero(m.m12) && is_zero(m.m21) {
        // Diagonal (the route map's factors, isotropic ones): symmetric, and by Sylvester's
        // criterion positive definite iff `m11 > 0` and `det = m11 m22 > 0` is finite, the
        // general test below with `b = 0`, without its other arithmetic (on a part without
        // a double-precision FPU every operation is a call).
        let det = m.m11 * m.m22;
        return if is_positive_finite_bits(m.m11) && is_positive_finite_bits(det) {
            Ok(Sym2 {
                a: m.m11,
                b: m.m12,
                c: m.m22,
            })
        } else {
            Err(InformationFault::NotPositiveDefinite)
        };
    }
    let scale = m.m11.abs() + m.m22.abs();
    if (m.m12 - m.m21).abs() > SYMMETRY_TOLERANCE * scale {
        return Err(InformationFault::NotPositiveDefinite);
    }
    let s = Sym2::from_matrix(m);
    if s.is_positive_definite() {
        Ok(s)
    } else {
        Err(InformationFault::NotPositiveDefinite)
    }
}

/// Whether `v` is `+0.0` or `−0.0`, by its bits (no floating-point comparison).
#[inline(always)]
fn is_zero(v: f64) -> bool {
    v.to_bits() << 1 == 0
}

/// Whether both components are finite.
#[inline]
pub(crate) fn is_finite_vec(v: &Vector2<f64>) -> bool {
    is_finite_bits(v.x) && is_finite_bits(v.y)
}
