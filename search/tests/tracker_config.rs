//! The tracker settings are checked once, when built, and a bad value is refused with the
//! field that holds it.

use cable_detect_tiles::Camera;
use cable_graph::RouteError;
use cable_graph::route::ConfigField;
use cable_search::{Acquisition, Field, Improvements, TrackerError, TrackerSettings};

fn settings() -> TrackerSettings {
    let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).unwrap();
    TrackerSettings::paper_trial(camera)
}

const NOT_POSITIVE: [f64; 5] = [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
const NOT_NON_NEGATIVE: [f64; 4] = [-1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
const NOT_IN_QUARTER_TURN: [f64; 6] = [
    0.0,
    -0.5,
    core::f64::consts::FRAC_PI_2,
    2.0,
    f64::NAN,
    f64::INFINITY,
];

/// Builds `settings` changed by `edit`, and returns the error.
fn refused(edit: impl FnOnce(&mut TrackerSettings)) -> Option<TrackerError> {
    let mut s = settings();
    edit(&mut s);
    s.build().err()
}

fn improvements(s: &mut TrackerSettings) -> &mut Improvements {
    s.improvements.get_or_insert(Improvements::DEFAULT)
}

#[test]
fn the_shipped_settings_build() {
    let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).unwrap();
    assert!(TrackerSettings::paper_trial(camera).build().is_ok());
    let paper = TrackerSettings::paper_method(camera).build().unwrap();
    assert_eq!(paper.follow_miss_frames(), u32::MAX);
    assert_eq!(paper.acquisition(), None);
    assert_eq!(paper.ilos().kappa_mps(), 0.0);
    let improved = settings().build().unwrap();
    assert_eq!(improved.follow_miss_frames(), 20);
    assert_eq!(improved.waypoint_distance_m(), 12.0);
    assert_eq!(
        improved.acquisition(),
        Some(Improvements::DEFAULT_ACQUISITION)
    );
}

#[test]
fn waypoint_distance_must_be_finite_and_positive() {
    for bad in NOT_POSITIVE {
        assert_eq!(
            refused(|s| s.guidance.waypoint_distance_m = bad),
            Some(TrackerError::InvalidConfig(Field::WaypointDistance)),
            "{bad}"
        );
    }
    let mut s = settings();
    s.guidance.waypoint_distance_m = 6.0;
    assert_eq!(s.build().map(|c| c.waypoint_distance_m()), Ok(6.0));
}

#[test]
fn envelope_step_must_be_finite_and_positive() {
    for bad in NOT_POSITIVE {
        assert_eq!(
            refused(|s| s.envelope_step_m = bad),
            Some(TrackerError::InvalidConfig(Field::EnvelopeStep)),
            "{bad}"
        );
    }
    assert_eq!(refused(|s| s.envelope_step_m = 0.5), None);
}

#[test]
fn guidance_settings_name_their_field() {
    let deg = f64::to_radians;
    let zigzag = |min: f64, max: f64| {
        refused(|s| {
            s.guidance.zigzag.beta_min_rad = min;
            s.guidance.zigzag.beta_max_rad = max;
        })
    };
    let field = |f| Some(TrackerError::InvalidConfig(f));
    assert_eq!(zigzag(0.0, deg(50.0)), field(Field::BetaMin));
    assert_eq!(zigzag(f64::NAN, deg(30.0)), field(Field::BetaMin));
    assert_eq!(zigzag(deg(30.0), deg(90.0)), field(Field::BetaMax));
    assert_eq!(zigzag(deg(30.0), f64::NAN), field(Field::BetaMax));
    // Out of order: beta_min exceeds beta_max.
    assert_eq!(zigzag(deg(50.0), deg(30.0)), field(Field::BetaMin));
    assert_eq!(zigzag(deg(20.0), deg(40.0)), None);
    for bad in NOT_NON_NEGATIVE {
        assert_eq!(
            refused(|s| s.guidance.ret.threshold_m = bad),
            field(Field::ReturnThreshold),
            "{bad}"
        );
        assert_eq!(
            refused(|s| s.guidance.los.kappa_mps = bad),
            field(Field::IlosGain),
            "{bad}"
        );
    }
    for bad in NOT_POSITIVE {
        assert_eq!(
            refused(|s| s.guidance.ret.tangent_baseline_m = bad),
            field(Field::TangentBaseline),
            "{bad}"
        );
        assert_eq!(
            refused(|s| s.guidance.los.lookahead_m = bad),
            field(Field::LosLookahead),
            "{bad}"
        );
    }
    assert_eq!(refused(|s| s.guidance.ret.threshold_m = 0.0), None);
    assert_eq!(refused(|s| s.guidance.los.kappa_mps = 0.0), None);
}

#[test]
fn improvements_name_their_field() {
    let field = |f| Some(TrackerError::InvalidConfig(f));
    for bad in [0.0, -1.0, f64::NAN, f64::NEG_INFINITY] {
        assert_eq!(
            refused(|s| improvements(s).route_bearing_sigma_rad = bad),
            field(Field::RouteBearingSigma),
            "{bad}"
        );
    }
    // Infinity is the paper's rule: the observed bearing alone.
    assert_eq!(
        refused(|s| improvements(s).route_bearing_sigma_rad = f64::INFINITY),
        None
    );
    for bad in NOT_NON_NEGATIVE {
        assert_eq!(
            refused(|s| improvements(s).local_search_m = bad),
            field(Field::LocalSearch),
            "{bad}"
        );
    }
    assert_eq!(
        refused(|s| improvements(s).follow_miss_frames = 0),
        field(Field::FollowMissFrames)
    );
    assert_eq!(refused(|s| improvements(s).follow_miss_frames = 1), None);
}

#[test]
fn acquisition_angle_must_lie_in_the_open_quarter_turn() {
    for bad in NOT_IN_QUARTER_TURN {
        assert_eq!(
            refused(|s| {
                improvements(s).acquisition = Some(Acquisition {
                    beta_rad: bad,
                    legs: 2,
                });
            }),
            Some(TrackerError::InvalidConfig(Field::AcquisitionAngle)),
            "{bad}"
        );
    }
    let mut s = settings();
    improvements(&mut s).acquisition = None;
    assert_eq!(s.build().map(|c| c.acquisition()), Ok(None));
    let sweep = Acquisition {
        beta_rad: 1.0,
        legs: 3,
    };
    improvements(&mut s).acquisition = Some(sweep);
    assert_eq!(s.build().map(|c| c.acquisition()), Ok(Some(sweep)));
}

#[test]
fn route_map_settings_are_refused_with_the_route_maps_field() {
    assert_eq!(
        refused(|s| s.route.n_obs = 1),
        Some(TrackerError::Route(RouteError::InvalidConfig(
            ConfigField::NObs
        )))
    );
    assert_eq!(
        refused(|s| s.route.observation_sigma_m = f64::NAN),
        Some(TrackerError::Route(RouteError::InvalidConfig(
            ConfigField::ObservationSigma
        )))
    );
}

#[test]
fn every_error_names_its_field_in_its_message() {
    let message = refused(|s| s.guidance.waypoint_distance_m = -1.0)
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(
        message.contains("guidance.waypoint_distance_m"),
        "{message}"
    );
    let message = refused(|s| s.route.d_obs_m = 0.0)
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(message.contains("d_obs"), "{message}");
}
