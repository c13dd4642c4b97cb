//! `f64::clamp` without its panic, and `f64::max` / `f64::min` without a library call.

/// `x` clamped to `[lo, hi]`: `lo` below, `hi` above, `x` itself in between and for NaN,
/// exactly as `f64::clamp` for `lo <= hi`. `f64::clamp` asserts `lo <= hi`, which the
/// compiler cannot prove for bounds computed at run time, so its panic path stays in the
/// per-frame code (and fails the no-panic proof of `Tracker::step`); here bounds that break
/// the contract give `lo` or `hi` instead of a panic.
pub(crate) fn clamp_f64(x: f64, lo: f64, hi: f64) -> f64 {
    if x < lo {
        lo
    } else if x > hi {
        hi
    } else {
        x
    }
}

/// `a.max(b)` by comparison: the larger, or the other one when one is NaN (as
/// `f64::max`). `f64::max` is a library call (`fmax`) on a target whose FPU has no double
/// precision; this is one comparison call, on the per-probe path of the planners.
pub(crate) fn max_f64(a: f64, b: f64) -> f64 {
    if a > b || b.is_nan() { a } else { b }
}

/// `a.min(b)` by comparison: the smaller, or the other one when one is NaN (as
/// `f64::min`; see [`max_f64`]).
pub(crate) fn min_f64(a: f64, b: f64) -> f64 {
    if a < b || b.is_nan() { a } else { b }
}

#[cfg(test)]
mod tests {
    use super::{clamp_f64, max_f64, min_f64};

    #[test]
    fn max_and_min_match_f64_max_and_min() {
        let values = [
            f64::NEG_INFINITY,
            -1e300,
            -2.5,
            -1.0,
            0.0,
            0.5,
            1.0,
            3.0,
            1e300,
            f64::INFINITY,
            f64::NAN,
        ];
        for a in values {
            for b in values {
                let (max, min) = (max_f64(a, b), min_f64(a, b));
                assert_eq!(max.to_bits(), a.max(b).to_bits(), "max({a}, {b})");
                assert_eq!(min.to_bits(), a.min(b).to_bits(), "min({a}, {b})");
            }
        }
    }

    #[test]
    fn matches_f64_clamp_where_that_is_defined() {
        let values = [
            f64::NEG_INFINITY,
            -1e300,
            -2.5,
            -1.0,
            -0.0,
            0.0,
            0.5,
            1.0,
            3.0,
            1e300,
            f64::INFINITY,
        ];
        for lo in values {
            for hi in values.into_iter().filter(|&hi| hi >= lo) {
                for x in values {
                    let (ours, std) = (clamp_f64(x, lo, hi), x.clamp(lo, hi));
                    assert_eq!(ours.to_bits(), std.to_bits(), "{x} in [{lo}, {hi}]");
                }
                assert!(clamp_f64(f64::NAN, lo, hi).is_nan());
            }
        }
    }

    #[test]
    fn crossed_or_nan_bounds_do_not_panic() {
        assert_eq!(clamp_f64(5.0, 2.0, 1.0), 1.0);
        assert_eq!(clamp_f64(0.0, 2.0, 1.0), 2.0);
        assert_eq!(clamp_f64(0.5, f64::NAN, f64::NAN), 0.5);
    }
}
