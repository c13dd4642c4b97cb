//! Calls `Tracker::step` of the route-frame tracker (`Tracker<_, _, _, RouteFrame>`, its
//! own instance of the generic step with the route frame's lookups and hints), so that a
//! release build with the `no-panic` feature links it and fails if the compiler cannot
//! prove it panic-free.
//!
//! ```text
//! CARGO_PROFILE_RELEASE_LTO=fat CARGO_PROFILE_RELEASE_CODEGEN_UNITS=1 \
//!     cargo test --release -p cable-search --features no-panic --test route_tracker_no_panic
//! ```

use cable_detect_tiles::{Camera, SurveyDirection, TileGrid};
use cable_frame::{CablePoint, Pose2, RouteFrame, RouteVertex};
use cable_graph::RouteBuffers;
use cable_search::{FrameResult, Mode, StepInput, Tracker, TrackerSettings};
use nalgebra::Point2;
use std::hint::black_box;

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn route_tracker_step_links_without_panics() {
    let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).unwrap();
    // North 60 m, then east 60 m.
    let prior = black_box([
        Point2::new(0.0, 0.0),
        Point2::new(60.0, 0.0),
        Point2::new(60.0, 60.0),
    ]);
    let mut vertices = [RouteVertex::default(); 3];
    let mut nodes = [CablePoint::default(); 101];
    let mut buffers = Box::new(RouteBuffers::<101, 256>::new());
    let mut tracker = Tracker::<3, 2048, RouteFrame<'_>>::from_route_prior(
        TrackerSettings::paper_trial(camera).build().unwrap(),
        &prior,
        &mut vertices,
        &mut nodes,
        SurveyDirection::Increasing,
        buffers.storage(),
    )
    .unwrap();
    let line = TileGrid::<3>::from_tiles(&[(0, 1), (1, 1), (2, 1)]).unwrap();
    // Search, detections (an accepted run and re-solves), follow, round the alter course,
    // and past the end of the route.
    let mut modes = Vec::new();
    for (i, (x, y, heading, seen)) in [
        (10.0, 0.0, 0.0, false),
        (20.0, 0.0, 0.0, true),
        (20.9, 0.0, 0.0, true),
        (21.8, 0.0, 0.0, true),
        (59.0, 1.0, 0.7, false),
        (60.0, 30.0, 1.57, false),
        (60.0, 61.0, 1.57, false),
    ]
    .into_iter()
    .enumerate()
    {
        let pose = Pose2::try_new(black_box(x), black_box(y), black_box(heading)).unwrap();
        let input = StepInput {
            nav_reset: false,
            time_s: black_box(10.0 * i as f64),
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
