//! The closed-form solution of the lateral friction catenary: the analytic reference that
//! the integrator is tested against.
//!
//! With arc length `s` from the point where the cable leaves its as-laid line, the friction
//! balance on a cable element (the paper's Eqs. 11 and 12, read as the reaction that the
//! tension must balance: axial friction raises the tension towards the load, normal friction
//! bends the cable) is
//!
//! ```text
//! dT/ds   = mu_a w           T(0)   = T0
//! dpsi/ds = mu_n w / T       psi(0) = 0
//! dx/ds   = cos psi          x(0)   = 0
//! dy/ds   = sin psi          y(0)   = 0
//! ```
//!
//! The tension grows linearly, `T(s) = T0 tau(s)` with `tau = 1 + mu_a w s / T0`, so
//! `dpsi/ds = mu_n w / (T0 tau)` integrates to
//!
//! ```text
//! psi(s) = (mu_n / mu_a) ln tau = (mu_n w s / T0) * ln(1 + eps) / eps,   eps = mu_a w s / T0.
//! ```
//!
//! Changing variable to `u = ln tau` (so `ds = (T0 / (mu_a w)) e^u du`, `psi = k u`,
//! `k = mu_n / mu_a`) turns the position integrals into `int e^u cos(ku) du` and
//! `int e^u sin(ku) du`, whose antiderivatives are `e^u (cos ku + k sin ku) / (1 + k^2)` and
//! `e^u (sin ku - k cos ku) / (1 + k^2)`. Multiplying out `T0 / (mu_a w (1 + k^2)) =
//! T0 mu_a / (w (mu_a^2 + mu_n^2))` removes every division by `mu_a`:
//!
//! ```text
//! x(s) = T0 / (w (mu_a^2 + mu_n^2)) * [ mu_a (tau cos psi - 1) + mu_n tau sin psi ]
//! y(s) = T0 / (w (mu_a^2 + mu_n^2)) * [ mu_a tau sin psi - mu_n (tau cos psi - 1) ]
//! ```
//!
//! At `mu_a = 0` these are the circle `x = R sin psi`, `y = R (1 - cos psi)` of radius
//! `R = T0 / (mu_n w)`, with `psi = s / R`: the formulas hold there too, and `ln(1 + eps) /
//! eps` is taken as 1 at `eps = 0`. The profile therefore depends only on `R` and `k`:
//! `y(x) = R f(x / R; k)` (the scaling law).
//!
//! The profile ends where the tension reaches `T_MBL`, at `s = (T_MBL - T0) / (mu_a w)`, or
//! where `psi` reaches `pi / 2`, at `tau = exp(pi mu_a / (2 mu_n))`, whichever comes first.

use core::f64::consts::FRAC_PI_2;

use crate::params::CableParams;

/// One point of the profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProfileNode {
    /// Along-route distance from the point of departure, m.
    pub x_m: f64,
    /// Lateral displacement from the as-laid line, m.
    pub y_m: f64,
    /// Angle of the cable to the as-laid line, rad.
    pub psi_rad: f64,
    /// Tension, N.
    pub tension_n: f64,
    /// Arc length from the point of departure, m.
    pub arc_length_m: f64,
}

/// What ends a profile.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum ProfileEnd {
    /// The tension reached the minimum breaking load: beyond it the cable would part.
    BreakingLoad,
    /// The cable turned to `psi = pi / 2`, normal to its as-laid line.
    RightAngle,
    /// The requested along-route distance, or the storage, ran out first.
    Truncated,
}

/// `ln(1 + eps) / eps`, taken as its limit 1 at `eps = 0`.
fn log1p_ratio(eps: f64) -> f64 {
    if eps == 0.0 {
        1.0
    } else {
        libm::log1p(eps) / eps
    }
}

/// `expm1(a) / a`, taken as its limit 1 at `a = 0`.
fn expm1_ratio(a: f64) -> f64 {
    if a == 0.0 { 1.0 } else { libm::expm1(a) / a }
}

/// The profile at arc length `arc_length_m >= 0`, from the closed form.
///
/// ```
/// use cable_catenary::{closed_form, CableParams};
/// let n = closed_form::at_arc_length(&CableParams::PAPER_TRIAL, 0.0);
/// assert_eq!((n.x_m, n.y_m, n.psi_rad), (0.0, 0.0, 0.0));
/// ```
#[must_use]
pub fn at_arc_length(params: &CableParams, arc_length_m: f64) -> ProfileNode {
    let w = params.wet_weight_n_per_m();
    let (mu_n, mu_a, t0) = (
        params.mu_normal(),
        params.mu_axial(),
        params.lay_tension_n(),
    );
    let eps = mu_a * w * arc_length_m / t0;
    let tau = 1.0 + eps;
    let psi = mu_n * w * arc_length_m / t0 * log1p_ratio(eps);
    let (sin, cos) = libm::sincos(psi);
    let scale = t0 / (w * (mu_a * mu_a + mu_n * mu_n));
    // tau cos psi - 1 = eps cos psi - 2 sin^2(psi / 2): no cancellation for small psi.
    let half = libm::sin(0.5 * psi);
    let tau_cos_minus_one = eps * cos - 2.0 * half * half;
    ProfileNode {
        x_m: scale * (mu_a * tau_cos_minus_one + mu_n * tau * sin),
        y_m: scale * (mu_a * tau * sin - mu_n * tau_cos_minus_one),
        psi_rad: psi,
        tension_n: t0 * tau,
        arc_length_m,
    }
}

/// The arc length at which the profile ends, and why.
///
/// ```
/// use cable_catenary::{closed_form, CableParams, ProfileEnd};
/// let (s_end, why) = closed_form::end_arc_length(&CableParams::PAPER_TRIAL);
/// assert_eq!(why, ProfileEnd::RightAngle);
/// assert!(s_end > 200.0 && s_end < 210.0);
/// ```
#[must_use]
pub fn end_arc_length(params: &CableParams) -> (f64, ProfileEnd) {
    let w = params.wet_weight_n_per_m();
    let (mu_n, mu_a, t0) = (
        params.mu_normal(),
        params.mu_axial(),
        params.lay_tension_n(),
    );
    let right_angle = FRAC_PI_2 * t0 / (mu_n * w) * expm1_ratio(FRAC_PI_2 * mu_a / mu_n);
    let breaking = if mu_a > 0.0 {
        (params.mbl_n() - t0) / (mu_a * w)
    } else {
        f64::INFINITY
    };
    if breaking < right_angle {
        (breaking, ProfileEnd::BreakingLoad)
    } else {
        (right_angle, ProfileEnd::RightAngle)
    }
}

/// The lateral displacement `y` at along-route distance `x_m`, from the closed form, or
/// `None` beyond the end of the profile (or for negative or NaN `x_m`).
///
/// `x(s)` increases strictly with `s` while `psi < pi / 2`, so `s` is found by bisection:
/// 200 halvings of `[0, s_end]`, which reach the resolution of `f64`.
///
/// ```
/// use cable_catenary::{closed_form, CableParams};
/// let y = closed_form::lateral_offset_at_m(&CableParams::PAPER_TRIAL, 49.0).unwrap_or(0.0);
/// assert!((y - 10.0).abs() < 0.5);
/// ```
#[must_use]
pub fn lateral_offset_at_m(params: &CableParams, x_m: f64) -> Option<f64> {
    let (s_end, _) = end_arc_length(params);
    if x_m.is_nan() || x_m < 0.0 || x_m > at_arc_length(params, s_end).x_m {
        return None;
    }
    let (mut low, mut high) = (0.0_f64, s_end);
    for _ in 0..200 {
        let mid = 0.5 * (low + high);
        if mid <= low || mid >= high {
            break;
        }
        if at_arc_length(params, mid).x_m < x_m {
            low = mid;
        } else {
            high = mid;
        }
    }
    Some(at_arc_length(params, 0.5 * (low + high)).y_m)
}
