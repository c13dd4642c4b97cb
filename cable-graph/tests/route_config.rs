//! The route map configuration refuses every out-of-range field, naming it.

use cable_graph::route::ConfigField;
use cable_graph::{AnchorCorrelation, Kernel, RouteError, RouteMapConfig};
use catenary::SigmaLimits;

const BAD_POSITIVE: [f64; 5] = [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

fn invalid(field: ConfigField) -> Result<RouteMapConfig, RouteError> {
    Err(RouteError::InvalidConfig(field))
}

#[test]
fn observation_sigma_and_d_obs_must_be_finite_and_positive() {
    let limits = SigmaLimits::PAPER_TRIAL;
    for bad in BAD_POSITIVE {
        assert_eq!(
            RouteMapConfig::try_new(bad, 2.0, 3, limits),
            invalid(ConfigField::ObservationSigma),
            "{bad}"
        );
        assert_eq!(
            RouteMapConfig::try_new(3.0, bad, 3, limits),
            invalid(ConfigField::DObs),
            "{bad}"
        );
    }
}

#[test]
fn n_obs_below_two_is_refused() {
    for bad in [0, 1] {
        assert_eq!(
            RouteMapConfig::try_new(3.0, 2.0, bad, SigmaLimits::PAPER_TRIAL),
            invalid(ConfigField::NObs)
        );
    }
    assert!(RouteMapConfig::try_new(3.0, 2.0, 2, SigmaLimits::PAPER_TRIAL).is_ok());
}

#[test]
fn sigma_max_must_be_finite_and_positive() {
    // Both are valid catenary limits, but sigma_max is also the default anchor sigma.
    for limits in [
        SigmaLimits::try_new(0.0, 0.0).unwrap(),
        SigmaLimits::try_new(3.0, f64::INFINITY).unwrap(),
    ] {
        assert_eq!(
            RouteMapConfig::try_new(3.0, 2.0, 3, limits),
            invalid(ConfigField::SigmaMax),
            "{limits:?}"
        );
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
