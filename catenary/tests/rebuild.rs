//! An envelope rebuilt in place ([`Envelope::rebuild`]) is the one built by value
//! ([`Envelope::try_new`]), and a refused rebuild changes nothing.

use cable_catenary::{CableParams, Envelope, Error, Parameter, SigmaLimits};

fn same<const N: usize>(a: &Envelope<N>, b: &Envelope<N>) {
    assert_eq!(a.table(), b.table());
    assert_eq!(a.end(), b.end());
    assert_eq!(a.limits(), b.limits());
    assert_eq!(a.step_m(), b.step_m());
    assert_eq!(a.params(), b.params());
    assert_eq!(
        a.interpolation_error_bound_m(),
        b.interpolation_error_bound_m()
    );
    for d in [0.0, 1.0, 10.0, 49.0, 100.0, 1e6] {
        assert_eq!(a.sigma_m(d), b.sigma_m(d));
        assert_eq!(a.segment_allowance_m(d, 1.2), b.segment_allowance_m(d, 1.2));
    }
}

#[test]
fn an_empty_envelope_is_sigma_max_everywhere() {
    let envelope = Envelope::<64>::empty();
    assert!(envelope.table().is_empty());
    assert_eq!(envelope.covered_m(), 0.0);
    for d in [0.0, 10.0, f64::NAN] {
        assert_eq!(envelope.sigma_m(d), SigmaLimits::PAPER_TRIAL.max_m());
    }
    assert_eq!(envelope.distance_to_reach_m(3.0), None);
}

#[test]
fn a_rebuilt_envelope_is_the_one_try_new_builds() {
    let limits = SigmaLimits::try_new(2.0, 9.0).unwrap();
    let mut envelope = Envelope::<2048>::empty();
    for (params, limits, step) in [
        (CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.1),
        // A shorter table than before: the old entries beyond it must go.
        (CableParams::PAPER_TRIAL, limits, 0.5),
        // Truncated: the table fills up.
        (CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.01),
    ] {
        envelope.rebuild(params, limits, step).unwrap();
        same(&envelope, &Envelope::try_new(params, limits, step).unwrap());
    }
}

#[test]
fn a_refused_rebuild_changes_nothing() {
    let mut envelope =
        Envelope::<512>::try_new(CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.5).unwrap();
    let before = envelope.clone();
    let limits = SigmaLimits::try_new(1.0, 5.0).unwrap();
    for (step, expected) in [
        (0.0, Error::NotPositive(Parameter::Step)),
        (-1.0, Error::NotPositive(Parameter::Step)),
        (f64::NAN, Error::NonFinite(Parameter::Step)),
        (f64::INFINITY, Error::NonFinite(Parameter::Step)),
    ] {
        assert_eq!(
            envelope.rebuild(CableParams::PAPER_TRIAL, limits, step),
            Err(expected)
        );
        same(&envelope, &before);
    }
}
