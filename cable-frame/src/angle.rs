//! Angle arithmetic.

use core::f64::consts::PI;

/// Wraps an angle in radians into `[-pi, pi]`.
///
/// Uses `libm::remainder`, which is exact (no rounding) for finite input, so wrapping never
/// loses precision, however many turns the input holds. NaN and infinity give NaN. An angle
/// already in `[-pi, pi]` is returned as it is, without the call: there the quotient
/// `angle / 2 pi` lies in `[-1/2, 1/2]` and rounds to 0 (ties to even), so `remainder`
/// returns the angle itself. An angle within one turn of that range, `pi < |angle| < 3 pi`,
/// is `angle -/+ 2 pi`, also without the call: the quotient rounds to `+/-1` there, and the
/// difference is exact (Sterbenz: `angle` is within a factor 2 of `2 pi`), so it is the
/// remainder itself, bit for bit (tested against `libm::remainder`). A turn and a half
/// exactly is left to `remainder` (a tie, rounded to the even quotient).
///
/// ```
/// use cable_frame::wrap_angle_rad;
/// let a = wrap_angle_rad(3.0 * core::f64::consts::PI / 2.0);
/// assert!((a + core::f64::consts::FRAC_PI_2).abs() < 1e-12);
/// ```
#[must_use]
pub fn wrap_angle_rad(angle_rad: f64) -> f64 {
    // One comparison each (`fabs` and the sign are bit operations; NaN fails both).
    let magnitude = libm::fabs(angle_rad);
    if magnitude <= PI {
        return angle_rad;
    }
    // `3 pi` rounds to the f64 `1.5 (2 pi)` exactly, the tie, which stays out.
    if magnitude < 3.0 * PI {
        // The negative side negated from the positive: `-2 pi` gives `-0`, as `remainder`
        // does.
        let wrapped = magnitude - 2.0 * PI;
        return if angle_rad.is_sign_negative() {
            -wrapped
        } else {
            wrapped
        };
    }
    libm::remainder(angle_rad, 2.0 * PI)
}

#[cfg(test)]
mod tests {
    use super::wrap_angle_rad;
    use core::f64::consts::PI;

    #[test]
    fn an_angle_in_range_is_what_remainder_gives() {
        let special = [-PI, -0.0, 0.0, PI, f64::MIN_POSITIVE, -f64::MIN_POSITIVE];
        let steps = (0..=20_000).map(|k| -PI + f64::from(k) * (2.0 * PI / 20_000.0));
        for a in special.into_iter().chain(steps).filter(|a| a.abs() <= PI) {
            let by_remainder = libm::remainder(a, 2.0 * PI);
            assert_eq!(wrap_angle_rad(a).to_bits(), by_remainder.to_bits(), "{a}");
        }
    }

    #[test]
    fn an_angle_within_a_turn_of_the_range_is_what_remainder_gives() {
        let three_pi = 3.0 * PI;
        let edges = [
            PI.next_up(),
            three_pi.next_down(),
            three_pi,
            three_pi.next_up(),
            2.0 * PI,
            1.5 * PI,
        ];
        let steps = (0..=200_000).map(|k| PI + f64::from(k) * (2.0 * PI / 200_000.0));
        // Multiples of 2 pi by odd factors of ulps near the edges, and both signs.
        let near = (1..200).flat_map(|k| {
            let ulp = f64::from(k) * f64::EPSILON;
            [
                PI * (1.0 + ulp),
                three_pi * (1.0 - ulp),
                2.0 * PI * (1.0 + ulp),
            ]
        });
        for a in edges.into_iter().chain(steps).chain(near) {
            for a in [a, -a] {
                let by_remainder = libm::remainder(a, 2.0 * PI);
                assert_eq!(wrap_angle_rad(a).to_bits(), by_remainder.to_bits(), "{a}");
            }
        }
    }

    #[test]
    fn an_angle_out_of_range_is_wrapped() {
        for a in [PI.next_up(), (-PI).next_down(), 4.0, -4.0, 1e10, -1e300] {
            let wrapped = wrap_angle_rad(a);
            assert_eq!(wrapped.to_bits(), libm::remainder(a, 2.0 * PI).to_bits());
            assert!(wrapped.abs() <= PI, "{a} -> {wrapped}");
        }
        assert!(wrap_angle_rad(f64::NAN).is_nan());
        assert!(wrap_angle_rad(f64::INFINITY).is_nan());
    }
}
