//! Projection into the cable frame, the survey-direction choice and the waypoint.
mod common;
use cable_detect_tiles::{
    BodyObservation, CableObservation, Detection, DetectorConfig, Error, FitQuality,
    SurveyDirection, TileGrid,
};
use cable_frame::{CableFrame, CablePoint, Pose2};
use common::*;
use nalgebra::Point2;
use proptest::prelude::*;

fn obs_from(b: [[bool; 3]; 3]) -> Option<BodyObservation> {
    let camera = paper_camera();
    match DetectorConfig::try_new(2, 1e9, 1.0)
        .unwrap()
        .detect(&camera, &TileGrid::from_bools(b))
    {
        Detection::Line(o) => Some(o),
        _ => None,
    }
}

fn quality() -> FitQuality {
    FitQuality {
        tiles: 3,
        rms_residual_m: 0.0,
        eigen_ratio: 0.0,
    }
}

fn direction() -> impl Strategy<Value = SurveyDirection> {
    prop_oneof![
        Just(SurveyDirection::Increasing),
        Just(SurveyDirection::Decreasing)
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(miri) { 1 } else { 1000 }))]

    /// Against explicit trigonometry, written without cable-frame's transforms.
    #[test]
    fn projection_agrees_with_independent_geometry(
        b in any::<[[bool; 3]; 3]>(),
        x in -1e5f64..1e5, y in -1e5f64..1e5, heading in -10.0f64..10.0,
        ox in -1e5f64..1e5, oy in -1e5f64..1e5, frame_heading in -4.0f64..4.0,
        dir in direction(),
    ) {
        let Some(obs) = obs_from(b) else { return Ok(()) };
        let frame = CableFrame::try_from_origin_heading(Point2::new(ox, oy), frame_heading).unwrap();
        let pose = Pose2::try_new(x, y, heading).unwrap();
        let c = obs.to_cable(&frame, &pose, dir);
        let (f, s) = (f64::from(obs.position().forward_m), f64::from(obs.position().starboard_m));
        // Body -> world (NED: forward at heading, starboard at heading + 90 deg).
        let wn = x + f * heading.cos() - s * heading.sin();
        let we = y + f * heading.sin() + s * heading.cos();
        // World -> cable: components along x_c = (cos, sin) and y_c = (-sin, cos).
        let (dn, de) = (wn - ox, we - oy);
        let along = dn * frame_heading.cos() + de * frame_heading.sin();
        let normal = -dn * frame_heading.sin() + de * frame_heading.cos();
        prop_assert!((c.position().along_m - along).abs() < 1e-6);
        prop_assert!((c.position().normal_m - normal).abs() < 1e-6);
        // The bearing is the cable's world direction seen from the cable frame.
        let world_dir = heading + f64::from(obs.bearing_rad());
        let (cn, ce) = (world_dir.cos(), world_dir.sin());
        let cable_dir = (-cn * frame_heading.sin() + ce * frame_heading.cos())
            .atan2(cn * frame_heading.cos() + ce * frame_heading.sin());
        prop_assert!(line_angle_error_rad(c.bearing_rad(), cable_dir) < 1e-9);
        prop_assert_eq!(c.quality(), obs.quality());
        prop_assert_eq!(c.direction(), dir);
    }

    /// The chosen direction always has a non-negative component along the survey, and the
    /// two survey directions give opposite vectors along the same line.
    #[test]
    fn ambiguity_resolves_towards_the_survey(
        b in any::<[[bool; 3]; 3]>(),
        heading in -10.0f64..10.0, frame_heading in -4.0f64..4.0,
    ) {
        let Some(obs) = obs_from(b) else { return Ok(()) };
        let frame = CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), frame_heading).unwrap();
        let pose = Pose2::try_new(1.0, 2.0, heading).unwrap();
        let inc = obs.to_cable(&frame, &pose, SurveyDirection::Increasing);
        let dec = obs.to_cable(&frame, &pose, SurveyDirection::Decreasing);
        prop_assert!(inc.bearing_rad().cos() >= -1e-12);
        prop_assert!(dec.bearing_rad().cos() <= 1e-12);
        prop_assert!(inc.bearing_rad().abs() <= core::f64::consts::PI);
        prop_assert!(dec.bearing_rad().abs() <= core::f64::consts::PI);
        prop_assert!(line_angle_error_rad(inc.bearing_rad(), dec.bearing_rad()) < 1e-12);
        for c in [inc, dec] {
            let dev = c.deviation_from_survey_rad();
            prop_assert!(dev > -core::f64::consts::FRAC_PI_2 - 1e-12 && dev <= core::f64::consts::FRAC_PI_2 + 1e-12);
        }
        prop_assert_eq!(inc.position(), dec.position());
    }

    #[test]
    fn waypoint_is_look_ahead_along_the_bearing(
        along in -1e5f64..1e5, normal in -1e3f64..1e3, bearing in -10.0f64..10.0,
        dir in direction(), look_ahead in 1e-3f64..100.0,
    ) {
        let obs = CableObservation::try_new(CablePoint::new(along, normal), bearing, dir, quality()).unwrap();
        let wp = obs.waypoint(look_ahead).unwrap();
        let (dx, dy) = (wp.along_m - along, wp.normal_m - normal);
        // The offset is computed in f32: within 3e-7 L_wp (the waypoint's docs).
        let tolerance = 1e-9 * (1.0 + along.abs()) + 3e-7 * look_ahead;
        prop_assert!(((dx * dx + dy * dy).sqrt() - look_ahead).abs() < tolerance);
        // Ahead along the survey.
        prop_assert!(dx * dir.sign() >= -tolerance);
        // Along the cable's line (both bearings of the line).
        prop_assert!((dy * bearing.cos() - dx * bearing.sin()).abs() < tolerance);
    }
}

#[test]
fn projection_uses_the_pose_at_the_image() {
    // A vehicle heading north along the frame at 1 m/s; the image was taken at x = 10, the
    // result arrives at x = 14.5. The cable 1 m to starboard, running ahead.
    let frame = CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), 0.0).unwrap();
    let obs = obs_from([
        [false, false, true],
        [false, false, true],
        [false, false, true],
    ])
    .unwrap();
    let at_image = Pose2::try_new(10.0, 0.0, 0.0).unwrap();
    let c = obs.to_cable(&frame, &at_image, SurveyDirection::Increasing);
    let w = f64::from(paper_camera().width_m());
    assert!((c.position().along_m - 10.0).abs() < 1e-6);
    assert!((c.position().normal_m - w / 3.0).abs() < 1e-6);
    assert!(c.bearing_rad().abs() < 1e-9);
    // A vehicle heading south sees the same cable on its port side; surveying back.
    let back = Pose2::try_new(10.0, w / 3.0 * 2.0, core::f64::consts::PI).unwrap();
    let c = obs.to_cable(&frame, &back, SurveyDirection::Decreasing);
    assert!((c.position().normal_m - w / 3.0).abs() < 1e-6);
    assert!((c.bearing_rad().abs() - core::f64::consts::PI).abs() < 1e-6);
    let wp = c.waypoint(6.0).unwrap();
    assert!((wp.along_m - 4.0).abs() < 1e-6);
}

#[test]
fn perpendicular_cable_tie() {
    // A cable across the route: cos(beta) = 0, both directions qualify; the result is
    // +pi/2 from the survey direction.
    let inc = CableObservation::try_new(
        CablePoint::new(0.0, 0.0),
        -core::f64::consts::FRAC_PI_2,
        SurveyDirection::Increasing,
        quality(),
    )
    .unwrap();
    assert!((inc.bearing_rad() - core::f64::consts::FRAC_PI_2).abs() < 1e-12);
    let dec = CableObservation::try_new(
        CablePoint::new(0.0, 0.0),
        core::f64::consts::FRAC_PI_2,
        SurveyDirection::Decreasing,
        quality(),
    )
    .unwrap();
    assert!((dec.deviation_from_survey_rad() - core::f64::consts::FRAC_PI_2).abs() < 1e-12);
}

#[test]
fn bad_look_ahead_and_observation_values() {
    let obs = CableObservation::try_new(
        CablePoint::new(1.0, 2.0),
        0.3,
        SurveyDirection::Increasing,
        quality(),
    )
    .unwrap();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(obs.waypoint(bad), Err(Error::NonFinite));
        assert_eq!(
            CableObservation::try_new(
                CablePoint::new(bad, 0.0),
                0.0,
                SurveyDirection::Increasing,
                quality()
            ),
            Err(Error::NonFinite)
        );
        assert_eq!(
            CableObservation::try_new(
                CablePoint::new(0.0, 0.0),
                bad,
                SurveyDirection::Increasing,
                quality()
            ),
            Err(Error::NonFinite)
        );
    }
    for bad in [0.0, -0.0, -1.0] {
        assert_eq!(obs.waypoint(bad), Err(Error::NonPositiveLookAhead));
    }
    // Overflow is an error, not an infinite waypoint.
    let far = CableObservation::try_new(
        CablePoint::new(f64::MAX, 0.0),
        0.0,
        SurveyDirection::Increasing,
        quality(),
    )
    .unwrap();
    assert_eq!(far.waypoint(f64::MAX), Err(Error::NonFinite));
    assert_eq!(
        SurveyDirection::Increasing.reversed(),
        SurveyDirection::Decreasing
    );
}

#[test]
fn waypoint_in_single_precision_is_within_its_bound() {
    let look_ahead_m = 6.0;
    let start = CablePoint::new(1.0e5, -250.0);
    let mut worst = 0.0_f64;
    for k in 0..=200_000 {
        // Bearings over two turns, so that wrapping is exercised too.
        let bearing = -2.0 * core::f64::consts::TAU
            + f64::from(k) * (4.0 * core::f64::consts::TAU / 200_000.0);
        let wp = cable_detect_tiles::waypoint(start, bearing, look_ahead_m).unwrap();
        let exact = (
            start.along_m + look_ahead_m * bearing.cos(),
            start.normal_m + look_ahead_m * bearing.sin(),
        );
        worst = worst.max((wp.along_m - exact.0).hypot(wp.normal_m - exact.1));
    }
    assert!(worst < 3e-7 * look_ahead_m, "worst {worst:e} m");
}
