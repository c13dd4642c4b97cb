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
//! The gradient of `½ ρ(s)` with respect to the node is `ρ'(s) W e`. The solver uses the
//! iteratively reweighted (IRLS) Hessian `ρ'(s) W`, dropping the `ρ''` term: for Huber and
//! Cauchy `ρ` is concave in `s`, so `ρ'(s) W` is positive semidefinite (the true Hessian of an
//! outlier's Cauchy cost is indefinite), and the reweighted quadratic majorises the robust cost,
//! so a full reweighted step never increases it. Shape factors stay quadratic; only unary factors
//! carry a kernel.

/// The loss applied to the squared whitened residual `s = eᵀ W e` of a unary factor.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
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
