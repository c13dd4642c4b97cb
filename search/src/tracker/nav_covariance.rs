//! The navigation's covariance at the image time, as the observation's standard deviation.
//!
//! # The rule
//!
//! A frame may carry the vehicle's 2 x 2 position covariance `C` at the image time (m^2,
//! world north-east, from the navigation filter:
//! [`FrameResult::nav_covariance_m2`](super::FrameResult::nav_covariance_m2)). The
//! observation made from the frame then enters the route graph with the isotropic variance
//!
//! ```text
//! sigma_k^2 = max(sigma_obs^2, lambda_max(C))
//! ```
//!
//! where `sigma_obs` is the configured observation sigma (the paper's 3 m, the default and
//! floor) and `lambda_max(C) = (c_nn + c_ee) / 2 + sqrt(((c_nn - c_ee) / 2)^2 + c_ne^2)`.
//! Without a covariance, and for one whose largest eigenvalue is below `sigma_obs^2`, the
//! observation gets exactly `sigma_obs`.
//!
//! # Why an isotropic bound
//!
//! `sigma_k^2 I - C` is positive semi-definite, so the information `I / sigma_k^2` is no more
//! than the navigation's `C^-1` in any direction: the graph never trusts an observation more
//! than the navigation filter does. Rotating `C` into the cable frame and keeping the full
//! matrix would be tighter along the cable's better-known direction, but it needs a 2 x 2
//! information block per factor, where the route map keeps one number (its chain solver
//! takes the two lanes apart; module `window` of `cable-graph`), and the tracker's lateral
//! estimate, the quantity that matters, is bounded the same way. The floor keeps the
//! detector's own accuracy: a navigation filter that is better than the classifier does not
//! make the line any sharper than `sigma_obs`.
//!
//! # What is refused
//!
//! The step is refused ([`TrackerError::NavCovariance`](super::TrackerError::NavCovariance),
//! the tracker unchanged) for a covariance with a NaN or infinite entry, or whose largest
//! eigenvalue overflows ([`CovarianceFault::NonFinite`]); one that is not symmetric within
//! [`SYMMETRY_TOLERANCE`] of its largest entry ([`CovarianceFault::Asymmetric`]); one with a
//! negative diagonal entry or an eigenvalue below `-EIGEN_TOLERANCE lambda_max`
//! ([`CovarianceFault::NotPositiveSemiDefinite`]).

use core::fmt;

/// Relative tolerance on the symmetry of a covariance: `|c_ne - c_en|` at most this times its
/// largest entry's magnitude (rounding in the filter that produced it, not a real asymmetry).
pub const SYMMETRY_TOLERANCE: f64 = 1e-6;

/// Relative tolerance on the smallest eigenvalue: at least `-EIGEN_TOLERANCE lambda_max`
/// (rounding of a singular covariance, not a negative variance).
pub const EIGEN_TOLERANCE: f64 = 1e-9;

/// Why a navigation covariance was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum CovarianceFault {
    /// An entry is NaN or infinite, or the largest eigenvalue overflows.
    NonFinite,
    /// `c_ne` and `c_en` differ by more than [`SYMMETRY_TOLERANCE`] of the largest entry.
    Asymmetric,
    /// A negative variance on the diagonal, or a negative eigenvalue beyond rounding.
    NotPositiveSemiDefinite,
}

impl fmt::Display for CovarianceFault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::NonFinite => "an entry is NaN or infinite, or its eigenvalues overflow",
            Self::Asymmetric => "it is not symmetric",
            Self::NotPositiveSemiDefinite => "it has a negative eigenvalue",
        })
    }
}

/// The observation's standard deviation from the navigation covariance `c` (module docs):
/// `sqrt(max(sigma_obs^2, lambda_max(c)))`, exactly `floor_m` (`sigma_obs`) when `c` is
/// `None` or its largest eigenvalue is at most `floor_m^2`.
///
/// # Errors
/// The [`CovarianceFault`] that `c` has.
pub(super) fn observation_sigma_m(
    c: Option<[[f64; 2]; 2]>,
    floor_m: f64,
) -> Result<f64, CovarianceFault> {
    let Some([[a, b], [c, d]]) = c else {
        return Ok(floor_m);
    };
    if !(a.is_finite() && b.is_finite() && c.is_finite() && d.is_finite()) {
        return Err(CovarianceFault::NonFinite);
    }
    let scale = libm::fmax(
        libm::fmax(libm::fabs(a), libm::fabs(d)),
        libm::fmax(libm::fabs(b), libm::fabs(c)),
    );
    if libm::fabs(b - c) > SYMMETRY_TOLERANCE * scale {
        return Err(CovarianceFault::Asymmetric);
    }
    if a < 0.0 || d < 0.0 {
        return Err(CovarianceFault::NotPositiveSemiDefinite);
    }
    // Halved before adding: no overflow for entries up to f64::MAX.
    let off = 0.5 * b + 0.5 * c;
    let mean = 0.5 * a + 0.5 * d;
    let radius = libm::hypot(0.5 * a - 0.5 * d, off);
    let lambda_max = mean + radius;
    if !lambda_max.is_finite() {
        return Err(CovarianceFault::NonFinite);
    }
    if mean - radius < -EIGEN_TOLERANCE * lambda_max {
        return Err(CovarianceFault::NotPositiveSemiDefinite);
    }
    Ok(if lambda_max <= floor_m * floor_m {
        floor_m
    } else {
        libm::sqrt(lambda_max)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_largest_eigenvalue_above_the_floor_sets_sigma() {
        assert_eq!(observation_sigma_m(None, 3.0), Ok(3.0));
        assert_eq!(
            observation_sigma_m(Some([[4.0, 0.0], [0.0, 1.0]]), 3.0),
            Ok(3.0)
        );
        assert_eq!(observation_sigma_m(Some([[0.0; 2]; 2]), 3.0), Ok(3.0));
        assert_eq!(
            observation_sigma_m(Some([[25.0, 0.0], [0.0, 1.0]]), 3.0),
            Ok(5.0)
        );
        // [[13, 12], [12, 13]] has eigenvalues 25 and 1.
        let s = observation_sigma_m(Some([[13.0, 12.0], [12.0, 13.0]]), 3.0).unwrap();
        assert!((s - 5.0).abs() < 1e-12, "{s}");
        let big = observation_sigma_m(Some([[f64::MAX, 0.0], [0.0, 0.0]]), 3.0).unwrap();
        assert!(big.is_finite() && big > 1e150);
    }

    #[test]
    fn bad_covariances_are_named() {
        let refused = |m| observation_sigma_m(Some(m), 3.0).unwrap_err();
        assert_eq!(
            refused([[f64::NAN, 0.0], [0.0, 1.0]]),
            CovarianceFault::NonFinite
        );
        assert_eq!(
            refused([[1.0, f64::INFINITY], [0.0, 1.0]]),
            CovarianceFault::NonFinite
        );
        assert_eq!(
            refused([[f64::MAX, f64::MAX], [f64::MAX, f64::MAX]]),
            CovarianceFault::NonFinite
        );
        assert_eq!(
            refused([[1.0, 0.5], [0.0, 1.0]]),
            CovarianceFault::Asymmetric
        );
        assert_eq!(
            refused([[-1.0, 0.0], [0.0, 1.0]]),
            CovarianceFault::NotPositiveSemiDefinite
        );
        // Eigenvalues 3 and -1.
        assert_eq!(
            refused([[1.0, 2.0], [2.0, 1.0]]),
            CovarianceFault::NotPositiveSemiDefinite
        );
        // Singular, with rounding: accepted.
        let third = 1.0 / 3.0;
        assert!(observation_sigma_m(Some([[third, third], [third, third]]), 3.0).is_ok());
    }
}
