//! The `serde` feature: round trips, and a bad file refused with the constructor's error.
#![cfg(feature = "serde")]

use cable_detect_tiles::{CableObservation, Camera, DetectorConfig, FitQuality, SurveyDirection};
use cable_frame::CablePoint;

#[test]
fn configuration_and_observation_round_trip() {
    let config = DetectorConfig::try_new(2, 0.35, 0.2).unwrap();
    let text = serde_json::to_string(&config).unwrap();
    assert_eq!(
        text,
        r#"{"min_tiles":2,"max_rms_residual_m":0.35,"max_eigen_ratio":0.2,"line_checks":true}"#
    );
    assert_eq!(
        serde_json::from_str::<DetectorConfig>(&text).unwrap(),
        config
    );
    // Without the field, the line checks are on (files written before it keep their
    // meaning); the paper's rule round-trips.
    let old = r#"{"min_tiles":2,"max_rms_residual_m":0.35,"max_eigen_ratio":0.2}"#;
    assert_eq!(serde_json::from_str::<DetectorConfig>(old).unwrap(), config);
    let paper = config.with_line_checks(false);
    let text = serde_json::to_string(&paper).unwrap();
    assert_eq!(
        serde_json::from_str::<DetectorConfig>(&text).unwrap(),
        paper
    );

    let quality = FitQuality {
        tiles: 3,
        rms_residual_m: 0.0,
        eigen_ratio: 0.0,
    };
    let observation = CableObservation::try_new(
        CablePoint::new(4.0, -1.5),
        0.3,
        SurveyDirection::Decreasing,
        quality,
    )
    .unwrap();
    let text = serde_json::to_string(&observation).unwrap();
    assert!(text.contains(r#""direction":"Decreasing""#), "{text}");
    assert_eq!(
        serde_json::from_str::<CableObservation>(&text).unwrap(),
        observation
    );
}

#[test]
fn a_bad_file_gives_the_constructors_error() {
    let bad = r#"{"min_tiles":1,"max_rms_residual_m":0.35,"max_eigen_ratio":0.2}"#;
    let message = serde_json::from_str::<DetectorConfig>(bad)
        .unwrap_err()
        .to_string();
    let expected = DetectorConfig::try_new(1, 0.35, 0.2)
        .unwrap_err()
        .to_string();
    assert!(message.contains(&expected), "{message} vs {expected}");
    let bad = r#"{"min_tiles":2,"max_rms_residual_m":0.35,"max_eigen_ratio":1.5}"#;
    let message = serde_json::from_str::<DetectorConfig>(bad)
        .unwrap_err()
        .to_string();
    let expected = DetectorConfig::try_new(2, 0.35, 1.5)
        .unwrap_err()
        .to_string();
    assert!(message.contains(&expected), "{message} vs {expected}");
}

#[test]
fn the_camera_is_written_as_its_construction_arguments() {
    let camera = Camera::try_new(1.0, 0.75, 2.0)
        .unwrap()
        .with_mount_offset(0.5, -0.25)
        .unwrap();
    let text = serde_json::to_string(&camera).unwrap();
    assert_eq!(
        text,
        r#"{"hfov_rad":1.0,"vfov_rad":0.75,"altitude_m":2.0,"mount":{"forward_m":0.5,"starboard_m":-0.25}}"#
    );
    let back = serde_json::from_str::<Camera>(&text).unwrap();
    assert_eq!(back, camera);
    assert_eq!(back.width_m(), camera.width_m());
}

#[test]
fn a_bad_camera_gives_the_constructors_error() {
    let bad = r#"{"hfov_rad":1.0,"vfov_rad":0.75,"altitude_m":-2.0,"mount":{"forward_m":0.0,"starboard_m":0.0}}"#;
    let message = serde_json::from_str::<Camera>(bad).unwrap_err().to_string();
    let expected = Camera::try_new(1.0, 0.75, -2.0).unwrap_err().to_string();
    assert!(message.contains(&expected), "{message} vs {expected}");
    let bad = r#"{"hfov_rad":4.0,"vfov_rad":0.75,"altitude_m":2.0,"mount":{"forward_m":0.0,"starboard_m":0.0}}"#;
    let message = serde_json::from_str::<Camera>(bad).unwrap_err().to_string();
    let expected = Camera::try_new(4.0, 0.75, 2.0).unwrap_err().to_string();
    assert!(message.contains(&expected), "{message} vs {expected}");
}
