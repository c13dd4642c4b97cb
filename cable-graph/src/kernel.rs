//! Robust kernels for unary (observation) factors.
//!
//! A unary factor with residual `e` and information `W` has squared whitened norm
//! `s = eᵀ W e`. Its cost is `½ ρ(s)`:
//!
//! | kernel | `ρ(s)` | weight `ρ'(s)` |
//! |---|---|---|
//! | quadratic | `s` | `1` |
//! | Huber, scale `c` | `s` if `√s ≤ c`, else `2 c √s − c²` | `1` if `√s ≤ c`, else `c / √s` |
//! | Cauchy, scale `c` | `c² ln(1 + s / c²)` | `1 / (1 + s / c²)` |
//!
//! The scale `c` acts on the norm `√s` of the whitened residual, i.e. in units of standard
//! deviations of the whole 2-D factor, not per axis.
//!
//! # Gradient and the two Hessians
//!
//! The gradient of `½ ρ(s)` with respect to the node is `ρ'(s) W e`. Its exact Hessian is
//!
//! ```text
//! ∇² ½ρ = ρ'(s) W + 2 ρ''(s) (W e)(W e)ᵀ
//! ```
//!
//! whose eigenvalue along the whitened residual ("radial") is `ρ' + 2 s ρ''` and across it
//! `ρ'`. Two approximations are offered ([`RobustHessian`]):
//!
//! * **IRLS**, `ρ'(s) W`: drop the `ρ''` term. For Huber and Cauchy `ρ` is concave in `s`, so
//!   the reweighted quadratic majorises the robust cost; as every residual here is linear in
//!   the nodes, a full reweighted step never increases the cost (majorise–minimise). But the
//!   convergence is only linear: about a factor 3 per iteration on the benchmark chain, 30
//!   iterations to a 10⁻⁹ gradient.
//! * **Newton**, the exact Hessian `ρ'(s) W + 2 ρ''(s) (W e)(W e)ᵀ` (Triggs' second-order
//!   correction). A single Cauchy factor beyond `√s = c` has negative radial curvature, but
//!   the total Hessian (shape and prior factors included) is usually still positive definite,
//!   and the block factorisation checks exactly that. Where it holds, the step is a true
//!   Newton step and converges quadratically: 3 iterations on the benchmark chain. The solver
//!   falls back to an IRLS step from the same point whenever the Newton Hessian is not
//!   positive definite or its step would increase the cost, so the decrease guarantee is kept.
//!   Clamping only the negative radial curvatures at zero (Ceres drops the term instead) was
//!   tried and rejected: on the benchmark even the inliers sit just beyond `√s = c`, and the
//!   clamp there slowed convergence to linear again (10 iterations). For Huber the exact
//!   radial curvature beyond `c` is exactly zero, so both views agree.
//! * With diagonal blocks, for diagonal informations (see
//!   [`ChainProblem::is_diagonal`](crate::ChainProblem::is_diagonal)), **Newton** keeps only the
//!   diagonal of the second-order term, `ρ'(s) W + 2 ρ''(s) diag((We)ₓ², (We)_y²)`, so that the
//!   `x` and `y` systems stay decoupled: a quasi-Newton step, with the same fallback. On the
//!   benchmark chain it converges linearly but fast, 5 iterations instead of 3 (each about
//!   2.2× cheaper in instructions), to the same minimum: the cost agrees to all 13 printed
//!   digits. IRLS is diagonal anyway and unchanged.
//!
//! Shape factors stay quadratic; only unary factors carry a kernel.

/// Which Hessian approximation the solver uses for robust unary factors (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum RobustHessian {
    /// `ρ'(s) W`: plain iteratively reweighted least squares.
    Irls,
    /// `ρ'(s) W + 2 ρ''(s) (W e)(W e)ᵀ`, the exact Hessian; the solver falls back to IRLS for
    /// a step where it is not positive definite or would increase the cost. On problems with
    /// only diagonal informations, only its diagonal (module docs).
    #[default]
    Newton,
}

/// The loss applied to the squared whitened residual `s = eᵀ W e` of a unary factor.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum Kernel {
    /// Plain least squares: `ρ(s) = s`.
    #[default]
    Quadratic,
    /// Huber: quadratic up to `√s = c` standard deviations, linear in `√s` beyond.
    Huber {
        /// Scale on the whitened norm, in standard deviations; finite and > 0.
        c: f64,
    },
    /// Cauchy (Lorentzian): `ρ(s) = c² ln(1 + s / c²)`.
    Cauchy {
        /// Scale on the whitened norm, in standard deviations; finite and > 0.
        c: f64,
    },
}

impl Kernel {
    /// Whether the kernel's scale is valid (finite and strictly positive).
    pub fn is_valid(&self) -> bool {
        match *self {
            Kernel::Quadratic => true,
            Kernel::Huber { c } | Kernel::Cauchy { c } => c.is_finite() && c > 0.0,
        }
    }

    /// `ρ(s)` for `s ≥ 0`.
    ///
    /// ```
    /// use cable_graph::Kernel;
    /// assert_eq!(Kernel::Quadratic.rho(4.0), 4.0);
    /// assert_eq!(Kernel::Huber { c: 1.0 }.rho(4.0), 3.0); // 2·1·2 − 1
    /// assert!((Kernel::Cauchy { c: 1.0 }.rho(4.0) - 5.0_f64.ln()).abs() < 1e-15);
    /// ```
    #[inline]
    pub fn rho(&self, s: f64) -> f64 {
        self.rho_and_weight(s).0
    }

    /// The IRLS weight `ρ'(s)` for `s ≥ 0`, in `(0, 1]`.
    #[inline]
    pub fn weight(&self, s: f64) -> f64 {
        self.rho_and_weight(s).1
    }

    /// `(ρ(s), ρ'(s), 2 ρ''(s))`: the last is the coefficient of the second-order term
    /// `2 ρ'' (W e)(W e)ᵀ` of [`RobustHessian::Newton`].
    #[inline]
    pub(crate) fn rho_weight_curvature(&self, s: f64) -> (f64, f64, f64) {
        match *self {
            Kernel::Quadratic => (s, 1.0, 0.0),
            Kernel::Huber { c } => {
                let r = libm::sqrt(s);
                if r <= c {
                    (s, 1.0, 0.0)
                } else {
                    // 2ρ'' = −c s^(−3/2) = −w/s: the radial curvature ρ' + 2sρ'' is exactly 0.
                    let w = c / r;
                    (2.0 * c * r - c * c, w, -w / s)
                }
            }
            Kernel::Cauchy { c } => {
                let c2 = c * c;
                let w = c2 / (c2 + s);
                // ρ'' = −w²/c²; the radial curvature ρ' + 2sρ'' = w(1 − s/c²)/(1 + s/c²) is
                // negative beyond s = c²; the factorisation decides if the total survives it.
                let beta = -2.0 * w * w / c2;
                (c2 * libm::log1p(s / c2), w, beta)
            }
        }
    }

    /// `(ρ'(s), 2 ρ''(s))` (Newton) or `(ρ'(s), 0)` (IRLS) without `ρ(s)`: no logarithm, for a
    /// sweep that takes the cost change from [`rho_difference`](Self::rho_difference) rather
    /// than summing `ρ`. The same expressions as [`rho_weight_curvature`](Self::rho_weight_curvature).
    #[inline]
    pub(crate) fn weight_curvature(&self, s: f64, newton: bool) -> (f64, f64) {
        let (w, beta) = match *self {
            Kernel::Quadratic => (1.0, 0.0),
            Kernel::Huber { c } => {
                let r = libm::sqrt(s);
                if r <= c {
                    (1.0, 0.0)
                } else {
                    let w = c / r;
                    (w, -w / s)
                }
            }
            Kernel::Cauchy { c } => {
                let c2 = c * c;
                let w = c2 / (c2 + s);
                (w, -2.0 * w * w / c2)
            }
        };
        (w, if newton { beta } else { 0.0 })
    }

    /// `ρ(s_old + ds) − ρ(s_old)`, computed without the cancellation of subtracting two nearly
    /// equal costs: near convergence the cost changes by less than its own rounding error, and
    /// the step acceptance test must still see the sign right.
    #[inline]
    pub(crate) fn rho_difference(&self, s_old: f64, ds: f64, s_new: f64) -> f64 {
        match *self {
            Kernel::Quadratic => ds,
            Kernel::Huber { c } => {
                let c2 = c * c;
                if s_old <= c2 && s_new <= c2 {
                    ds
                } else if s_old > c2 && s_new > c2 {
                    // 2c(√s_new − √s_old), rationalised.
                    2.0 * c * ds / (libm::sqrt(s_new) + libm::sqrt(s_old))
                } else {
                    // Crossing the knee: the change is not small, plain subtraction is fine.
                    self.rho(s_new) - self.rho(s_old)
                }
            }
            Kernel::Cauchy { c } => {
                let c2 = c * c;
                c2 * libm::log1p(ds / (c2 + s_old))
            }
        }
    }

    /// `(ρ(s), ρ'(s))` together, as the solver's inner loop needs both.
    #[inline]
    pub fn rho_and_weight(&self, s: f64) -> (f64, f64) {
        match *self {
            Kernel::Quadratic => (s, 1.0),
            Kernel::Huber { c } => {
                let r = libm::sqrt(s);
                if r <= c {
                    (s, 1.0)
                } else {
                    (2.0 * c * r - c * c, c / r)
                }
            }
            Kernel::Cauchy { c } => {
                let c2 = c * c;
                // log1p keeps inliers (s ≪ c²) accurate: ρ(s) → s as s → 0.
                (c2 * libm::log1p(s / c2), c2 / (c2 + s))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weight_curvature_matches_rho_weight_curvature() {
        let kernels = [
            Kernel::Quadratic,
            Kernel::Huber { c: 1.3 },
            Kernel::Cauchy { c: 0.7 },
        ];
        for k in kernels {
            for s in [0.0, 0.01, 0.5, 1.69, 2.0, 30.0, 1e6] {
                let (_, w, beta) = k.rho_weight_curvature(s);
                assert_eq!(k.weight_curvature(s, true), (w, beta), "{k:?} {s}");
                assert_eq!(k.weight_curvature(s, false), (w, 0.0), "{k:?} {s}");
                assert_eq!(k.weight(s), w);
            }
        }
    }
}
