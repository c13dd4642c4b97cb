//! A pose beyond `MAX_RANGE_M` is refused as out of range (found by fuzzing: at 1e130 m the
//! return command was NaN), and the tracker is unchanged.

mod common;

use cable_frame::Pose2;
use cable_search::{MAX_RANGE_M, StepInput, TrackerError};
use common::paper_tracker::{PaperBuffers, paper_tracker};

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn poses_beyond_the_range_are_refused_and_change_nothing() {
    let mut buffers = Box::new(PaperBuffers::new());
    let mut tracker = paper_tracker(&mut buffers);
    let near = StepInput::<3> {
        nav_reset: false,
        time_s: 1.0,
        pose: Pose2::try_new(0.0, 7.5, 0.0).unwrap(),
        frame: None,
    };
    assert!(tracker.step(&near).is_ok());
    let before = format!("{tracker:?}");
    for far_m in [1e130, -1e20, 2.0 * MAX_RANGE_M] {
        let far = StepInput::<3> {
            nav_reset: false,
            time_s: 2.0,
            pose: Pose2::try_new(far_m, 0.0, 0.0).unwrap(),
            frame: None,
        };
        // Finite, but beyond the documented range: named as such.
        assert_eq!(tracker.step(&far).err(), Some(TrackerError::OutOfRange));
        assert_eq!(format!("{tracker:?}"), before);
    }
    let edge = StepInput::<3> {
        nav_reset: false,
        time_s: 3.0,
        pose: Pose2::try_new(0.5 * MAX_RANGE_M, 0.0, 0.0).unwrap(),
        frame: None,
    };
    let report = tracker.step(&edge).unwrap();
    assert!(report.command.heading_rad.is_finite() && report.command.target.is_finite());
}
