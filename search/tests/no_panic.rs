//! Calls every entry point that carries `#[no_panic]` (`Tracker::step`), so that a release
//! build with the `no-panic` feature links it and fails if the compiler cannot prove it
//! panic-free.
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
