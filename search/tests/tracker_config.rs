//! The tracker configuration's refinements refuse bad values, each with its own error.

use catenary::CableParams;
use detect_tiles::Camera;
use search::{Error, TrackerConfig, TrackerError};

fn config() -> TrackerConfig {
    let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).unwrap();
    TrackerConfig::paper_trial(camera)
}

const NOT_POSITIVE: [f64; 5] = [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

#[test]
fn look_ahead_must_be_finite_and_positive() {
    for bad in NOT_POSITIVE {
        assert_eq!(
            config().with_look_ahead_m(bad),
            Err(TrackerError::InvalidLookAhead),
            "{bad}"
        );
    }
    assert_eq!(
        config().with_look_ahead_m(6.0).map(|c| c.look_ahead_m()),
        Ok(6.0)
    );
}

#[test]
fn envelope_step_must_be_finite_and_positive() {
    for bad in NOT_POSITIVE {
        assert_eq!(
            config().with_cable(CableParams::PAPER_TRIAL, bad),
            Err(TrackerError::InvalidEnvelopeStep),
            "{bad}"
        );
    }
    assert!(config().with_cable(CableParams::PAPER_TRIAL, 0.5).is_ok());
}

#[test]
fn guidance_settings_are_checked_by_the_guidance() {
    let deg = f64::to_radians;
    // Zig-zag angles: outside (0, pi/2), out of order, NaN.
    assert_eq!(
        config().with_zigzag_angles(0.0, deg(50.0)),
        Err(TrackerError::Guidance(Error::InvalidAngle))
    );
    assert_eq!(
        config().with_zigzag_angles(deg(30.0), deg(90.0)),
        Err(TrackerError::Guidance(Error::InvalidAngle))
    );
    assert_eq!(
        config().with_zigzag_angles(deg(50.0), deg(30.0)),
        Err(TrackerError::Guidance(Error::AngleOrder))
    );
    assert_eq!(
        config().with_zigzag_angles(f64::NAN, deg(30.0)),
        Err(TrackerError::Guidance(Error::NonFinite))
    );
    // Return threshold: negative, NaN.
    assert_eq!(
        config().with_return_threshold_m(-1.0),
        Err(TrackerError::Guidance(Error::InvalidThreshold))
    );
    assert_eq!(
        config().with_return_threshold_m(f64::NAN),
        Err(TrackerError::Guidance(Error::NonFinite))
    );
    // LOS: lookahead not positive, negative integral gain.
    assert_eq!(
        config().with_los(0.0, 0.0),
        Err(TrackerError::Guidance(Error::InvalidLookahead))
    );
    assert_eq!(
        config().with_los(3.0, -0.1),
        Err(TrackerError::Guidance(Error::InvalidGain))
    );
    // Positive controls.
    assert!(config().with_zigzag_angles(deg(20.0), deg(40.0)).is_ok());
    assert!(config().with_return_threshold_m(5.0).is_ok());
    assert!(config().with_los(3.0, 0.05).is_ok());
}

#[test]
fn acquisition_angle_must_lie_in_the_open_quarter_turn() {
    for bad in [
        0.0,
        -0.5,
        core::f64::consts::FRAC_PI_2,
        2.0,
        f64::NAN,
        f64::INFINITY,
    ] {
        assert_eq!(
            config().with_acquisition(Some(bad), 2),
            Err(TrackerError::Guidance(Error::InvalidAngle)),
            "{bad}"
        );
    }
    assert_eq!(
        config().with_acquisition(None, 0).map(|c| c.acquisition()),
        Ok((None, 0))
    );
    assert_eq!(
        config()
            .with_acquisition(Some(1.0), 3)
            .map(|c| c.acquisition()),
        Ok((Some(1.0), 3))
    );
}
