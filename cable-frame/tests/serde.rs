//! The `serde` feature: round trips, and a bad file refused with the constructor's error.
#![cfg(feature = "serde")]

use cable_frame::{BodyOffset, CablePoint, CablePose, Pose2, SurveyInterval};

#[test]
fn validated_types_round_trip() {
    let pose = Pose2::try_new(12.5, -3.25, 0.75).unwrap();
    let text = serde_json::to_string(&pose).unwrap();
    assert_eq!(text, r#"{"x_m":12.5,"y_m":-3.25,"heading_rad":0.75}"#);
    assert_eq!(serde_json::from_str::<Pose2>(&text).unwrap(), pose);

    let offset = BodyOffset::try_new(0.5, -0.25).unwrap();
    let text = serde_json::to_string(&offset).unwrap();
    assert_eq!(serde_json::from_str::<BodyOffset>(&text).unwrap(), offset);

    let interval = SurveyInterval::try_new(-60.0, 60.0).unwrap();
    let text = serde_json::to_string(&interval).unwrap();
    assert_eq!(text, r#"{"start_m":-60.0,"end_m":60.0}"#);
    assert_eq!(
        serde_json::from_str::<SurveyInterval>(&text).unwrap(),
        interval
    );

    let pose = CablePose {
        position: CablePoint::new(1.0, 2.0),
        heading_rad: -0.5,
    };
    let text = serde_json::to_string(&pose).unwrap();
    assert_eq!(serde_json::from_str::<CablePose>(&text).unwrap(), pose);
}

#[test]
fn a_bad_file_gives_the_constructors_error() {
    let empty = serde_json::from_str::<SurveyInterval>(r#"{"start_m":5.0,"end_m":5.0}"#);
    let message = empty.unwrap_err().to_string();
    let expected = SurveyInterval::try_new(5.0, 5.0).unwrap_err().to_string();
    assert!(message.starts_with(&expected), "{message} vs {expected}");

    // JSON has no NaN; an out-of-range literal overflows to infinity in some readers, and
    // serde_json refuses it itself. A missing or unknown field is refused by name.
    let missing = serde_json::from_str::<Pose2>(r#"{"x_m":1.0,"y_m":2.0}"#).unwrap_err();
    assert!(missing.to_string().contains("heading_rad"), "{missing}");
    let unknown =
        serde_json::from_str::<BodyOffset>(r#"{"forward_m":1.0,"starboard_m":0.0,"up_m":0.0}"#)
            .unwrap_err();
    assert!(unknown.to_string().contains("up_m"), "{unknown}");
}

#[test]
fn a_non_finite_value_in_a_toml_file_is_refused_as_non_finite() {
    let text = "x_m = 1.0\ny_m = nan\nheading_rad = 0.0\n";
    let message = toml::from_str::<Pose2>(text).unwrap_err().to_string();
    let expected = cable_frame::Error::NonFinite.to_string();
    assert!(message.contains(&expected), "{message}");
    let text = "forward_m = inf\nstarboard_m = 0.0\n";
    assert!(toml::from_str::<BodyOffset>(text).is_err());
}
