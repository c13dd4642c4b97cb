//! The `serde` feature: the tracker's settings round trip, and a bad file is refused with
//! the library's own error.
#![cfg(feature = "serde")]

use cable_detect_tiles::Camera;
use cable_search::{Field, Mode, TrackerConfig, TrackerError, TrackerSettings};

fn camera() -> Camera {
    Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).unwrap()
}

#[test]
fn settings_and_configuration_round_trip_in_toml_and_json() {
    let settings = TrackerSettings::paper_trial(camera());
    let text = toml::to_string(&settings).unwrap();
    assert_eq!(toml::from_str::<TrackerSettings>(&text).unwrap(), settings);
    let config = settings.build().unwrap();
    assert_eq!(toml::to_string(&config).unwrap(), text);
    assert_eq!(toml::from_str::<TrackerConfig>(&text).unwrap(), config);
    let json = serde_json::to_string(&config).unwrap();
    assert_eq!(
        serde_json::from_str::<TrackerConfig>(&json).unwrap(),
        config
    );
    // The paper's method has no improvements; TOML writes none.
    let paper = TrackerSettings::paper_method(camera());
    let text = toml::to_string(&paper).unwrap();
    assert!(!text.contains("improvements"), "{text}");
    assert_eq!(toml::from_str::<TrackerSettings>(&text).unwrap(), paper);
    assert_eq!(
        serde_json::from_str::<Mode>(&serde_json::to_string(&Mode::Follow).unwrap()).unwrap(),
        Mode::Follow
    );
}

#[test]
fn a_bad_setting_names_the_field() {
    let mut settings = TrackerSettings::paper_trial(camera());
    settings.guidance.waypoint_distance_m = 0.0;
    let text = toml::to_string(&settings).unwrap();
    let message = toml::from_str::<TrackerConfig>(&text)
        .unwrap_err()
        .to_string();
    let expected = TrackerError::InvalidConfig(Field::WaypointDistance).to_string();
    assert!(message.contains(&expected), "{message} vs {expected}");
}

#[test]
fn a_bad_camera_or_cable_gives_its_crates_error() {
    let text = toml::to_string(&TrackerSettings::paper_trial(camera())).unwrap();
    let bad = text.replace("altitude_m = 2.0", "altitude_m = -1.0");
    assert_ne!(bad, text);
    let message = toml::from_str::<TrackerSettings>(&bad)
        .unwrap_err()
        .to_string();
    let expected = Camera::try_new(1.0, 1.0, -1.0).unwrap_err().to_string();
    assert!(message.contains(&expected), "{message} vs {expected}");
    let bad = text.replace("[limits]\nmin_m = 3.0", "[limits]\nmin_m = 30.0");
    assert_ne!(bad, text);
    let message = toml::from_str::<TrackerConfig>(&bad)
        .unwrap_err()
        .to_string();
    let expected = cable_catenary::SigmaLimits::try_new(
        30.0,
        cable_catenary::SigmaLimits::PAPER_TRIAL.max_m(),
    )
    .unwrap_err()
    .to_string();
    assert!(message.contains(&expected), "{message} vs {expected}");
}

#[test]
fn improvements_are_written_and_read_by_name() {
    use cable_search::{Improvement, ImprovementSet};
    let set = ImprovementSet::DEFAULT.without(Improvement::LocalSearch);
    let settings = TrackerSettings::paper_trial(camera()).with_improvements(set);
    let text = toml::to_string(&settings).unwrap();
    assert!(
        text.contains("\"bearing_fusion\"") && !text.contains("\"local_search\""),
        "{text}"
    );
    let back = toml::from_str::<TrackerSettings>(&text).unwrap();
    assert_eq!(back, settings);
    assert_eq!(back.build().unwrap().improvements(), set);
    // Absent, every improvement is on (files written before the switches keep their meaning).
    let all = TrackerSettings::paper_trial(camera());
    let text = toml::to_string(&all).unwrap();
    let start = text.find("enabled = [").unwrap();
    let end = start + text[start..].find(']').unwrap() + 1;
    let without = format!("{}{}", &text[..start], &text[end..]);
    assert_eq!(toml::from_str::<TrackerSettings>(&without).unwrap(), all);
    let bad = text.replace("\"bearing_fusion\"", "\"bearing\"");
    let message = toml::from_str::<TrackerSettings>(&bad)
        .unwrap_err()
        .to_string();
    assert!(
        message.contains("bearing") && message.contains("bearing_fusion"),
        "{message}"
    );
}
