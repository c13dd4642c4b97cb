//! Calls every entry point that carries `#[no_panic]` (`Tracker::step`, over borrowed and
//! over owned storage: the embedded program's instance), so that a release build with the
//! `no-panic` feature links it and fails if the compiler cannot prove it panic-free.
//!
//! ```text
//! CARGO_PROFILE_RELEASE_LTO=fat CARGO_PROFILE_RELEASE_CODEGEN_UNITS=1 \
//!     cargo test --release -p search --features no-panic --test no_panic
//! ```

mod common;

use cable_detect_tiles::TileGrid;
use cable_frame::Pose2;
use cable_search::{FrameResult, Mode, StepInput};
use common::paper_tracker::{PaperBuffers, paper_tracker};
use std::hint::black_box;

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn tracker_step_links_without_panics() {
    let mut buffers = Box::new(PaperBuffers::new());
    let mut tracker = paper_tracker(&mut buffers);
    let line = TileGrid::<3>::from_tiles(&[(0, 1), (1, 1), (2, 1)]).unwrap();
    // Search, detections (an accepted run and re-solves), follow, and the end of the survey.
    let mut modes = Vec::new();
    for (i, (x, seen)) in [
        (10.0, false),
        (20.0, true),
        (20.9, true),
        (21.8, true),
        (120.0, false),
    ]
    .into_iter()
    .enumerate()
    {
        let pose = Pose2::try_new(black_box(x), black_box(0.0), black_box(0.0)).unwrap();
        // The script moves the vehicle by hand: each step says so.
        let input = StepInput {
            nav_reset: black_box(true),
            time_s: black_box(i as f64),
            pose,
            frame: black_box(seen).then_some(FrameResult {
                nav_covariance_m2: None,
                image_time_s: None,
                pose_at_image: pose,
                tiles: black_box(line),
            }),
        };
        modes.push(tracker.step(&input).unwrap().command.mode);
    }
    assert_eq!(modes.first(), Some(&Mode::Search));
    assert!(modes.contains(&Mode::Follow), "{modes:?}");
    assert_eq!(modes.last(), Some(&Mode::Done));
    assert!(tracker.route().accepted_count() >= 3);
}

/// The owned tracker's step, started in place (the embedded program's tracker).
#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn owned_tracker_step_links_without_panics() {
    use cable_detect_tiles::{Camera, SurveyDirection};
    use cable_frame::{CableFrame, CablePoint, SurveyInterval};
    use cable_graph::RouteBuffers;
    use cable_search::{OwnedTracker, TrackerSettings};
    let mut tracker = Box::new(OwnedTracker::<3, 320, 100, 256>::idle(RouteBuffers::new()));
    let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).unwrap();
    let mut settings = TrackerSettings::paper_trial(camera);
    settings.envelope_step_m = 0.5;
    let prior: Vec<CablePoint> = (0..100)
        .map(|i| CablePoint::new(1.2 * i as f64, 7.5))
        .collect();
    tracker
        .restart(
            settings.build().unwrap(),
            CableFrame::IDENTITY,
            SurveyInterval::try_new(0.0, 118.8).unwrap(),
            SurveyDirection::Increasing,
            &prior,
        )
        .unwrap();
    let line = TileGrid::<3>::from_tiles(&[(0, 1), (1, 1), (2, 1)]).unwrap();
    let mut modes = Vec::new();
    for (i, (x, seen)) in [
        (10.0, false),
        (20.0, true),
        (20.9, true),
        (21.8, true),
        (119.0, false),
    ]
    .into_iter()
    .enumerate()
    {
        let pose = Pose2::try_new(black_box(x), black_box(0.0), black_box(0.0)).unwrap();
        // The script moves the vehicle by hand: each step says so.
        let input = StepInput {
            nav_reset: black_box(true),
            time_s: black_box(i as f64),
            pose,
            frame: black_box(seen).then_some(FrameResult {
                nav_covariance_m2: None,
                image_time_s: None,
                pose_at_image: pose,
                tiles: black_box(line),
            }),
        };
        modes.push(tracker.step(&input).unwrap().command.mode);
    }
    assert_eq!(modes.last(), Some(&Mode::Done));
    assert!(tracker.route().accepted_count() >= 3);
}
