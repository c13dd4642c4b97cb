//! The route map configuration refuses every out-of-range field, naming it.

use cable_catenary::{CableParams, Envelope, SigmaLimits};
use cable_frame::CablePoint;
use cable_graph::route::ConfigField;
use cable_graph::{AnchorCorrelation, Kernel, RouteBuffers, RouteError, RouteMap, RouteMapConfig};

const BAD_POSITIVE: [f64; 5] = [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

fn invalid(field: ConfigField) -> Result<RouteMapConfig, RouteError> {
    Err(RouteError::InvalidConfig(field))
}

#[test]
fn observation_sigma_and_d_obs_must_be_finite_and_positive() {
    for bad in BAD_POSITIVE {
        assert_eq!(
            RouteMapConfig::try_new(bad, 2.0, 3),
            invalid(ConfigField::ObservationSigma),
            "{bad}"
        );
        assert_eq!(
            RouteMapConfig::try_new(3.0, bad, 3),
            invalid(ConfigField::DObs),
            "{bad}"
        );
    }
}

#[test]
fn n_obs_below_two_is_refused() {
    for bad in [0, 1] {
        assert_eq!(
            RouteMapConfig::try_new(3.0, 2.0, bad),
            invalid(ConfigField::NObs)
        );
    }
    assert!(RouteMapConfig::try_new(3.0, 2.0, 2).is_ok());
}

#[test]
fn sigma_max_must_be_in_the_sigma_range_as_the_default_anchor() {
    // Both are valid catenary limits, but the envelope's sigma_max is also the default
    // anchor sigma: the map refuses it when it is built, naming the field, even with an
    // anchor sigma of its own.
    let prior: Vec<CablePoint> = (0..10)
        .map(|i| CablePoint::new(f64::from(i), 0.0))
        .collect();
    for limits in [
        SigmaLimits::try_new(0.0, 0.0).unwrap(),
        SigmaLimits::try_new(3.0, f64::INFINITY).unwrap(),
        SigmaLimits::try_new(0.0, 5e-299).unwrap(),
        SigmaLimits::try_new(3.0, 2.0 * cable_graph::route::MAX_SIGMA_M).unwrap(),
    ] {
        let envelope = Envelope::<64>::try_new(CableParams::PAPER_TRIAL, limits, 0.1).unwrap();
        let mut buffers = Box::new(RouteBuffers::<10, 8>::new());
        let own = RouteMapConfig::paper_trial()
            .with_anchor(14.14, AnchorCorrelation::Independent)
            .unwrap();
        for config in [RouteMapConfig::paper_trial(), own] {
            assert_eq!(
                RouteMap::try_new(config, envelope.clone(), &prior, buffers.storage()).map(|_| ()),
                Err(RouteError::InvalidConfig(ConfigField::SigmaMax)),
                "{limits:?}"
            );
        }
    }
}

#[test]
fn refinements_refuse_bad_values() {
    let config = RouteMapConfig::paper_trial();
    for c in BAD_POSITIVE {
        assert_eq!(
            config.with_kernel(Kernel::Cauchy { c }),
            invalid(ConfigField::KernelScale)
        );
        assert_eq!(
            config.with_kernel(Kernel::Huber { c }),
            invalid(ConfigField::KernelScale)
        );
        assert_eq!(
            config.with_anchor(c, AnchorCorrelation::Independent),
            invalid(ConfigField::AnchorSigma)
        );
        assert_eq!(
            config.with_along_sigma_m(c),
            invalid(ConfigField::AlongSigma)
        );
    }
    assert_eq!(
        config.with_max_iterations(0),
        invalid(ConfigField::MaxIterations)
    );
    // The positive controls: the same calls with good values succeed.
    assert!(config.with_kernel(Kernel::Quadratic).is_ok());
    assert!(config.with_max_iterations(1).is_ok());
    assert!(
        config
            .with_anchor(1.0, AnchorCorrelation::Independent)
            .is_ok()
    );
    assert!(config.with_along_sigma_m(0.1).is_ok());
}

/// Every standard deviation the map takes (observation, anchor, along-track) lies in
/// `[MIN_SIGMA_M, MAX_SIGMA_M]`; one outside is refused by name at configuration, so that
/// its information `1 / sigma^2` can neither overflow nor round to 0 in a later solve.
#[test]
fn sigmas_outside_their_range_are_refused_by_name() {
    use cable_graph::route::{MAX_SIGMA_M, MIN_SIGMA_M, RouteMapSettings};
    let outside = [
        MIN_SIGMA_M / 2.0,
        2e-92,
        0.0,
        -1.0,
        f64::NAN,
        MAX_SIGMA_M * 1.000_001,
        2.8e209,
        f64::INFINITY,
    ];
    type Field = fn(&mut RouteMapSettings, f64);
    let fields: [(Field, ConfigField); 3] = [
        (
            |s, v| s.observation_sigma_m = v,
            ConfigField::ObservationSigma,
        ),
        (|s, v| s.anchor_sigma_m = Some(v), ConfigField::AnchorSigma),
        (|s, v| s.along_sigma_m = v, ConfigField::AlongSigma),
    ];
    for (set, field) in fields {
        for edge in [MIN_SIGMA_M, MAX_SIGMA_M] {
            let mut settings = RouteMapSettings::paper_trial();
            set(&mut settings, edge);
            assert!(settings.build().is_ok(), "{field:?} {edge}");
        }
        for sigma in outside {
            let mut settings = RouteMapSettings::paper_trial();
            set(&mut settings, sigma);
            assert_eq!(
                settings.build(),
                Err(RouteError::InvalidConfig(field)),
                "{field:?} {sigma}"
            );
        }
    }
    let config = RouteMapConfig::paper_trial();
    for sigma in outside {
        assert!(
            config
                .with_anchor(sigma, AnchorCorrelation::Independent)
                .is_err()
        );
        assert!(config.with_along_sigma_m(sigma).is_err());
    }
}
