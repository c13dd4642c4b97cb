//! Bad inputs that the other tests do not reach: a negative `sigma_max` on its own, a
//! non-finite lay tension, and bad steps given to the envelope (not only to the integrator).

use cable_catenary::{CableParams, Envelope, Error, Parameter, SigmaLimits};

#[test]
fn negative_sigma_max_with_a_valid_sigma_min() {
    // sigma_min = 0 passes its own checks, so the negative sigma_max is what is reported.
    assert_eq!(
        SigmaLimits::try_new(0.0, -1.0),
        Err(Error::Negative(Parameter::SigmaMax))
    );
    assert_eq!(
        SigmaLimits::try_new(0.0, f64::NEG_INFINITY),
        Err(Error::Negative(Parameter::SigmaMax))
    );
}

#[test]
fn non_finite_lay_tension() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(
            CableParams::try_new(12.7, 1.0, 0.1, bad, 200_000.0),
            Err(Error::NonFinite(Parameter::LayTension))
        );
    }
}

#[test]
fn envelope_rejects_bad_steps() {
    let (params, limits) = (CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL);
    for bad in [0.0, -0.0, -0.1, f64::NEG_INFINITY] {
        let result = Envelope::<16>::try_new(params, limits, bad);
        let expected = if bad.is_finite() {
            Error::NotPositive(Parameter::Step)
        } else {
            Error::NonFinite(Parameter::Step)
        };
        assert_eq!(result.err(), Some(expected), "step {bad}");
    }
    for bad in [f64::NAN, f64::INFINITY] {
        assert_eq!(
            Envelope::<16>::try_new(params, limits, bad).err(),
            Some(Error::NonFinite(Parameter::Step)),
            "step {bad}"
        );
    }
}
