//! Angle arithmetic.

use core::f64::consts::PI;

/// Wraps an angle in radians into `[-pi, pi]`.
///
/// Uses `libm::remainder`, which is exact (no rounding) for finite input, so wrapping never
/// loses precision, however many turns the input holds. NaN and infinity give NaN.
///
/// ```
/// use cable_frame::wrap_angle_rad;
/// let a = wrap_angle_rad(3.0 * core::f64::consts::PI / 2.0);
/// assert!((a + core::f64::consts::FRAC_PI_2).abs() < 1e-12);
/// ```
#[must_use]
pub fn wrap_angle_rad(angle_rad: f64) -> f64 {
    libm::remainder(angle_rad, 2.0 * PI)
}
