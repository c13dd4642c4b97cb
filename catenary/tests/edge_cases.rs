//! Every rejected input, and the limits of the table.

use cable_catenary::{
    CableParams, Envelope, Error, Parameter, ProfileEnd, ProfileIter, SigmaLimits,
};

#[test]
fn cable_params_reject_bad_values() {
    let ok = (12.7, 1.0, 0.1, 1540.0, 200_000.0);
    let build = |w, n, a, t, m| CableParams::try_new(w, n, a, t, m);
    assert_eq!(
        build(f64::NAN, ok.1, ok.2, ok.3, ok.4),
        Err(Error::NonFinite(Parameter::WetWeight))
    );
    assert_eq!(
        build(f64::INFINITY, ok.1, ok.2, ok.3, ok.4),
        Err(Error::NonFinite(Parameter::WetWeight))
    );
    assert_eq!(
        build(0.0, ok.1, ok.2, ok.3, ok.4),
        Err(Error::NotPositive(Parameter::WetWeight))
    );
    assert_eq!(
        build(-1.0, ok.1, ok.2, ok.3, ok.4),
        Err(Error::NotPositive(Parameter::WetWeight))
    );
    assert_eq!(
        build(ok.0, 0.0, ok.2, ok.3, ok.4),
        Err(Error::NotPositive(Parameter::MuNormal))
    );
    assert_eq!(
        build(ok.0, f64::NAN, ok.2, ok.3, ok.4),
        Err(Error::NonFinite(Parameter::MuNormal))
    );
    assert_eq!(
        build(ok.0, ok.1, -0.1, ok.3, ok.4),
        Err(Error::Negative(Parameter::MuAxial))
    );
    assert_eq!(
        build(ok.0, ok.1, f64::NAN, ok.3, ok.4),
        Err(Error::NonFinite(Parameter::MuAxial))
    );
    assert_eq!(
        build(ok.0, ok.1, f64::INFINITY, ok.3, ok.4),
        Err(Error::NonFinite(Parameter::MuAxial))
    );
    assert_eq!(
        build(ok.0, ok.1, ok.2, 0.0, ok.4),
        Err(Error::NotPositive(Parameter::LayTension))
    );
    assert_eq!(
        build(ok.0, ok.1, ok.2, ok.3, -5.0),
        Err(Error::NotPositive(Parameter::MinimumBreakingLoad))
    );
    assert_eq!(
        build(ok.0, ok.1, ok.2, ok.3, f64::INFINITY),
        Err(Error::NonFinite(Parameter::MinimumBreakingLoad))
    );
    assert_eq!(
        build(ok.0, ok.1, ok.2, 5000.0, 5000.0),
        Err(Error::LayTensionAtOrAboveMbl)
    );
    assert!(
        build(ok.0, ok.1, 0.0, ok.3, ok.4).is_ok(),
        "mu_a = 0 is the circle limit"
    );
}

#[test]
fn limits_reject_bad_values() {
    assert_eq!(SigmaLimits::try_new(5.0, 3.0), Err(Error::SigmaMinAboveMax));
    assert_eq!(
        SigmaLimits::try_new(f64::NAN, 3.0),
        Err(Error::NonFinite(Parameter::SigmaMin))
    );
    assert_eq!(
        SigmaLimits::try_new(f64::INFINITY, f64::INFINITY),
        Err(Error::NonFinite(Parameter::SigmaMin))
    );
    assert_eq!(
        SigmaLimits::try_new(0.0, f64::NAN),
        Err(Error::NonFinite(Parameter::SigmaMax))
    );
    assert_eq!(
        SigmaLimits::try_new(-1.0, 3.0),
        Err(Error::Negative(Parameter::SigmaMin))
    );
    assert!(SigmaLimits::try_new(0.0, f64::INFINITY).is_ok());
    assert!(SigmaLimits::try_new(3.0, 3.0).is_ok());
}

#[test]
fn integrator_rejects_bad_steps() {
    let p = CableParams::PAPER_TRIAL;
    assert_eq!(
        ProfileIter::try_new(p, 0.0, 1.0).err(),
        Some(Error::NotPositive(Parameter::Step))
    );
    assert_eq!(
        ProfileIter::try_new(p, -0.1, 1.0).err(),
        Some(Error::NotPositive(Parameter::Step))
    );
    assert_eq!(
        ProfileIter::try_new(p, f64::NAN, 1.0).err(),
        Some(Error::NonFinite(Parameter::Step))
    );
    assert_eq!(
        ProfileIter::try_new(p, f64::INFINITY, 1.0).err(),
        Some(Error::NonFinite(Parameter::Step))
    );
    assert_eq!(
        ProfileIter::try_new(p, 0.1, f64::NAN).err(),
        Some(Error::NonFinite(Parameter::MaxX))
    );
    assert_eq!(
        ProfileIter::try_new(p, 0.1, -1.0).err(),
        Some(Error::Negative(Parameter::MaxX))
    );
    assert_eq!(
        Envelope::<16>::try_new(p, SigmaLimits::PAPER_TRIAL, 0.0).err(),
        Some(Error::NotPositive(Parameter::Step))
    );
}

#[test]
fn max_x_zero_gives_the_origin_only() {
    let nodes: Vec<_> = ProfileIter::try_new(CableParams::PAPER_TRIAL, 0.1, 0.0)
        .unwrap()
        .collect();
    assert_eq!(nodes.len(), 1);
    assert_eq!((nodes[0].x_m, nodes[0].y_m), (0.0, 0.0));
}

#[test]
fn a_step_larger_than_the_profile_ends_at_once() {
    let mut profile =
        ProfileIter::try_new(CableParams::PAPER_TRIAL, 1000.0, f64::INFINITY).unwrap();
    assert_eq!(profile.by_ref().count(), 1);
    assert_eq!(profile.end(), Some(ProfileEnd::RightAngle));
}

#[test]
fn full_table_is_truncated_and_falls_back_to_sigma_max() {
    let limits = SigmaLimits::try_new(0.0, f64::INFINITY).unwrap();
    let envelope = Envelope::<11>::try_new(CableParams::PAPER_TRIAL, limits, 1.0).unwrap();
    assert_eq!(envelope.end(), ProfileEnd::Truncated);
    assert_eq!(envelope.covered_m(), 10.0);
    assert!(envelope.sigma_m(10.0).is_finite());
    assert_eq!(envelope.sigma_m(10.5), f64::INFINITY);
    assert_eq!(envelope.segment_allowance_m(9.5, 1.0), 1.0);
}

#[test]
fn whole_profile_fits_and_ends_at_the_right_angle() {
    let envelope =
        Envelope::<2048>::try_new(CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.1).unwrap();
    assert_eq!(envelope.end(), ProfileEnd::RightAngle);
    assert!(envelope.covered_m() > 120.0 && envelope.covered_m() < 128.6);
}

#[test]
fn nan_and_infinite_distances() {
    let envelope =
        Envelope::<256>::try_new(CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.5).unwrap();
    assert_eq!(envelope.sigma_m(f64::NAN), 14.14);
    assert_eq!(envelope.sigma_m(f64::INFINITY), 14.14);
    assert_eq!(envelope.sigma_m(f64::NEG_INFINITY), 14.14);
    assert_eq!(envelope.segment_allowance_m(f64::NAN, 1.2), 1.2);
    assert_eq!(
        envelope.segment_allowance_m(0.0, f64::NAN),
        1.0 * cable_catenary::MIN_ALLOWANCE_FRACTION
            .max(envelope.unclamped_lateral_m(1.0) - envelope.unclamped_lateral_m(0.0))
    );
}

#[test]
fn errors_display() {
    let text = Error::NonFinite(Parameter::LayTension).to_string();
    assert!(text.contains("lay tension"));
    let text = Error::SigmaMinAboveMax.to_string();
    assert!(text.contains("sigma_min"));
}
