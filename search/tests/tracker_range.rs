//! A pose beyond `MAX_RANGE_M` is refused (found by fuzzing: at 1e130 m the return command
//! was NaN), and the tracker is unchanged.

use cable_frame::{CableFrame, CablePoint, Pose2, SurveyInterval};
use cable_graph::RouteBuffers;
use detect_tiles::{Camera, SurveyDirection};
use nalgebra::Point2;
use search::{MAX_RANGE_M, StepInput, Tracker, TrackerConfig, TrackerError};

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn poses_beyond_the_range_are_refused_and_change_nothing() {
    let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).unwrap();
    let frame = CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), 0.0).unwrap();
    let prior: Vec<CablePoint> = (0..100)
        .map(|i| CablePoint::new(1.2 * i as f64, 7.5))
        .collect();
    let mut buffers = Box::new(RouteBuffers::<100, 256>::new());
    let mut tracker = Tracker::<3, 2048>::try_new(
        TrackerConfig::paper_trial(camera),
        frame,
        SurveyInterval::try_new(0.0, 118.8).unwrap(),
        SurveyDirection::Increasing,
        &prior,
        buffers.storage(),
    )
    .unwrap();
    let near = StepInput::<3> {
        time_s: 1.0,
        pose: Pose2::try_new(0.0, 7.5, 0.0).unwrap(),
        frame: None,
    };
    assert!(tracker.step(&near).is_ok());
    let before = format!("{tracker:?}");
    for far_m in [1e130, -1e20, 2.0 * MAX_RANGE_M] {
        let far = StepInput::<3> {
            time_s: 2.0,
            pose: Pose2::try_new(far_m, 0.0, 0.0).unwrap(),
            frame: None,
        };
        assert_eq!(tracker.step(&far).err(), Some(TrackerError::NonFinite));
        assert_eq!(format!("{tracker:?}"), before);
    }
    let edge = StepInput::<3> {
        time_s: 3.0,
        pose: Pose2::try_new(0.5 * MAX_RANGE_M, 0.0, 0.0).unwrap(),
        frame: None,
    };
    let report = tracker.step(&edge).unwrap();
    assert!(report.command.heading_rad.is_finite() && report.command.target.is_finite());
}
