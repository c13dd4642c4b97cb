//! Calls every entry point that carries `#[no_panic]`, so that a release build with the
//! `no-panic` feature links them and fails if the compiler cannot prove one panic-free:
//!
//! ```text
//! CARGO_PROFILE_RELEASE_CODEGEN_UNITS=1 cargo test --release -p cable-frame --features no-panic --test no_panic
//! ```
//!
//! Without the feature these are ordinary tests of the same calls.

use cable_frame::{BodyOffset, CableFrame, CablePoint, Pose2, SurveyInterval};
use nalgebra::Point2;
use std::hint::black_box;

#[test]
fn per_frame_entry_points_link_without_panics() {
    let prior = black_box([
        Point2::new(0.0, 0.0),
        Point2::new(60.0, 1.0),
        Point2::new(120.0, 0.0),
    ]);
    let frame = CableFrame::fit(&prior).unwrap();
    let pose = Pose2::try_new(black_box(10.0), 2.0, black_box(0.3)).unwrap();
    let offset = BodyOffset::from_range_bearing(black_box(1.0), black_box(0.2)).unwrap();
    let seen = frame.project_detection(&pose, &offset);
    let back = frame.cable_to_world(&frame.world_to_cable(&pose.body_to_world(&offset)));
    let cable_pose = frame.pose_to_cable(&pose);
    let bearing = frame.body_bearing_to_cable_rad(&pose, black_box(0.1));
    let heading = frame.heading_to_cable_rad(black_box(2.0));
    assert!(seen.is_finite() && back.x.is_finite() && bearing.is_finite() && heading.is_finite());
    assert!(cable_pose.heading_rad.is_finite());
    assert!(frame.check_advances(&prior).is_ok());
    let mut nodes = [CablePoint::default(); 32];
    let interval = SurveyInterval::try_new(-50.0, 50.0).unwrap();
    let filled = frame
        .resample_into(&prior, interval, black_box(32), &mut nodes)
        .unwrap();
    assert_eq!(filled.len(), 32);
    assert!(BodyOffset::try_new(f64::NAN, 0.0).is_err());
}
