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

use crate::algebra::{abs_bits, is_positive_finite_bits};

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
            Kernel::Huber { c } | Kernel::Cauchy { c } => is_positive_finite_bits(c),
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
    /// `2 ρ'' (W e)(W e)ᵀ` of [`RobustHessian::Newton`]. The Cauchy kernel's `ρ` is not
    /// returned but added to `log` (its first element is then 0): the sweeps sum it there, with
    /// one logarithm per sweep instead of one per factor ([`LogSum`]).
    #[inline]
    pub(crate) fn rho_weight_curvature(&self, s: f64, log: &mut LogSum) -> (f64, f64, f64) {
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
                // ρ = c² ln(1 + s/c²)
                log.push(c2, s / c2);
                (0.0, w, beta)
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
    /// the step acceptance test must still see the sign right. The Cauchy kernel's change,
    /// `c² ln(1 + ds / (c² + s_old))`, is not returned (0) but added to `log` ([`LogSum`]).
    #[inline]
    pub(crate) fn rho_difference(&self, s_old: f64, ds: f64, s_new: f64, log: &mut LogSum) -> f64 {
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
                log.push(c2, ds / (c2 + s_old));
                0.0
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

/// A sum `Σₖ c²ₖ ln(1 + aₖ)`, the Cauchy kernel's part of a sweep's `Σ ρ` (`aₖ = sₖ / c²`) or
/// of its `Σ Δρ` (`aₖ = Δsₖ / (c² + sₖ)`), with one logarithm per run of terms of equal `c²`
/// instead of one per term (on a microcontroller without a double-precision FPU, `log1p` is
/// the most expensive operation of a robust factor):
///
/// ```text
/// ln(1 + a) + ln(1 + b) = ln(1 + p),   p = a + b + a b   ((1 + a)(1 + b) = 1 + p)
/// ```
///
/// `p` is accumulated term by term and its `ln(1 + p)` taken (by `log1p`, exact for small `p`)
/// when `c²` changes and at the end. For small terms `p` is their sum to first order, with the
/// rounding of a plain sum, so the cost change near convergence, whose sign the step test
/// needs, is as accurate as the sum of one `log1p` per term (not bit for bit the same). `1 + p`
/// is kept within `[½, 2¹⁰⁰]` (beyond, the product so far is taken and a new one started), so
/// that the product can neither overflow nor lose its significance towards 0; a term beyond
/// `2¹⁰⁰`, an infinite or a NaN one is taken on its own, so non-finite sums stay non-finite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LogSum {
    /// `c²` of the terms in `product`.
    scale: f64,
    /// `p = Π (1 + aₖ) − 1` of the current run.
    product: f64,
    /// The runs taken so far.
    total: f64,
}

/// The bits of the largest `p` (and `|a|`) a [`LogSum`] keeps in its product, 2¹⁰⁰, and of the
/// most negative `p`, −½ (as `|p|`).
const LOG_SUM_LIMIT_BITS: u64 = 0x4630_0000_0000_0000;
const LOG_SUM_HALF_BITS: u64 = 0x3fe0_0000_0000_0000;

/// `−½ ≤ p < 2¹⁰⁰` (false for NaN), on the bits.
#[inline(always)]
fn in_product_range(p: f64) -> bool {
    if p.is_sign_negative() {
        abs_bits(p) <= LOG_SUM_HALF_BITS
    } else {
        p.to_bits() < LOG_SUM_LIMIT_BITS
    }
}

impl LogSum {
    /// No term.
    pub(crate) const ZERO: Self = LogSum {
        scale: 0.0,
        product: 0.0,
        total: 0.0,
    };

    /// Adds `scale · ln(1 + a)`, for `a > −1`. The tests are on the bits (integer
    /// comparisons: on a part without a double-precision FPU a floating-point one is a call).
    #[inline(always)]
    pub(crate) fn push(&mut self, scale: f64, a: f64) {
        if scale.to_bits() != self.scale.to_bits() {
            self.take();
            self.scale = scale;
        }
        if abs_bits(a) >= LOG_SUM_LIMIT_BITS {
            // Huge, infinite or NaN: on its own.
            self.total += scale * libm::log1p(a);
            return;
        }
        // (1 + p)(1 + a) = 1 + (p + a + p a)
        let p = self.product + a + self.product * a;
        if in_product_range(p) {
            self.product = p;
        } else {
            self.take();
            self.product = a;
        }
    }

    /// Moves the current run into the total.
    #[inline(always)]
    fn take(&mut self) {
        if abs_bits(self.product) != 0 {
            self.total += self.scale * libm::log1p(self.product);
            self.product = 0.0;
        }
    }

    /// The sum.
    #[inline(always)]
    pub(crate) fn get(mut self) -> f64 {
        self.take();
        self.total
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
                let mut log = LogSum::ZERO;
                let (rho, w, beta) = k.rho_weight_curvature(s, &mut log);
                assert_eq!(rho + log.get(), k.rho(s), "{k:?} {s}");
                assert_eq!(k.weight_curvature(s, true), (w, beta), "{k:?} {s}");
                assert_eq!(k.weight_curvature(s, false), (w, 0.0), "{k:?} {s}");
                assert_eq!(k.weight(s), w);
            }
        }
    }

    /// One logarithm per run of equal scales gives the sum of one `log1p` per term, to
    /// rounding, for terms of both signs and of every size (with restarts beyond the limits).
    #[test]
    fn log_sum_matches_the_sum_of_logarithms() {
        let terms: [(f64, f64); 12] = [
            (1.0, 1e-12),
            (1.0, -3e-13),
            (1.0, 0.25),
            (1.0, -0.4),
            (1.0, 1e20),
            (1.0, 1e25),
            (4.0, 1e-3),
            (4.0, -0.9),
            (4.0, -0.9),
            (4.0, 7.0),
            (1.0, 1e35),
            (1.0, 2e-16),
        ];
        let mut sum = LogSum::ZERO;
        let mut reference = 0.0;
        let mut magnitude = 0.0;
        for (scale, a) in terms {
            sum.push(scale, a);
            let term = scale * libm::log1p(a);
            reference += term;
            magnitude += libm::fabs(term);
        }
        let got = sum.get();
        assert!(
            libm::fabs(got - reference) <= 1e-14 * magnitude,
            "{got} against {reference}"
        );
        // Tiny terms alone: relative accuracy, not only absolute.
        let mut small = LogSum::ZERO;
        small.push(1.0, 1e-14);
        small.push(1.0, -4e-15);
        let expected = libm::log1p(1e-14) + libm::log1p(-4e-15);
        assert!(libm::fabs(small.get() - expected) <= 1e-15 * 1e-14);
        // Non-finite terms stay non-finite.
        let mut bad = LogSum::ZERO;
        bad.push(1.0, 0.5);
        bad.push(1.0, f64::NAN);
        assert!(bad.get().is_nan());
        let mut inf = LogSum::ZERO;
        inf.push(1.0, f64::INFINITY);
        assert_eq!(inf.get(), f64::INFINITY);
        assert_eq!(LogSum::ZERO.get(), 0.0);
    }
}
