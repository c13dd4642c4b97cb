//! Calls every entry point that carries `#[no_panic]`, so that a release build with the
//! `no-panic` feature links them and fails if the compiler cannot prove one panic-free:
//!
//! ```text
//! CARGO_PROFILE_RELEASE_LTO=fat CARGO_PROFILE_RELEASE_CODEGEN_UNITS=1 \
//!     cargo test --release -p detect-tiles --features no-panic --test no_panic
//! ```

use cable_detect_tiles::{Camera, DetectorConfig, SurveyDirection, TileGrid};
use cable_frame::{CableFrame, Pose2};
use nalgebra::Point2;
use std::hint::black_box;

#[test]
fn per_frame_entry_points_link_without_panics() {
    let camera = Camera::try_new(black_box(1.047), black_box(0.803), black_box(2.0)).unwrap();
    let centre = camera.tile_centre::<3>(black_box(1), black_box(2)).unwrap();
    assert!(centre.starboard_m > 0.0);
    let scores = black_box([[0.9_f32, 0.1, 0.1], [0.1, 0.9, 0.1], [0.1, 0.1, 0.9]]);
    let grid = TileGrid::<3>::from_scores(&scores, black_box(0.5)).unwrap();
    let detection = DetectorConfig::for_camera::<3>(&camera).detect(&camera, &grid);
    let body = detection.observation().copied().unwrap();
    let frame = CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), 0.0).unwrap();
    let pose = Pose2::try_new(black_box(1.0), 2.0, black_box(0.5)).unwrap();
    let seen = body.to_cable(&frame, &pose, SurveyDirection::Increasing);
    let waypoint = seen.waypoint(black_box(12.0)).unwrap();
    assert!(waypoint.is_finite());
}
