//! A tracker step allocates nothing, in every mode and with re-solves, with a counting global
//! allocator (per thread) and a positive control.

mod common;

use cable_detect_tiles::TileGrid;
use cable_frame::Pose2;
use cable_graph_alloc_counter::{Counting, allocations_during};
use cable_search::{FrameResult, Mode, StepInput};
use common::paper_tracker::{PaperBuffers, paper_tracker};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn positive_control_counts_allocations() {
    let n = allocations_during(|| {
        std::hint::black_box(vec![1u8; 16]);
    });
    assert!(n >= 1);
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn steps_never_allocate() {
    let mut buffers = Box::new(PaperBuffers::new());
    let mut tracker = paper_tracker(&mut buffers);
    let line = TileGrid::<3>::from_tiles(&[(0, 1), (1, 1), (2, 1)]).unwrap();
    // Search, four detections (an accepted run, re-solves), follow, search again, return,
    // the end of the survey, Done, follow-up.
    let script: Vec<(f64, f64, bool)> = vec![
        (10.0, 7.5, false),
        (20.0, 0.0, true),
        (20.9, 0.0, true),
        (21.8, 0.0, true),
        (22.7, 0.0, true),
        (25.0, 0.0, false),
        (40.0, 0.0, false),
        (45.0, 0.0, false),
        (50.0, 40.0, false),
        (50.0, 1.0, false),
        (120.0, 0.0, false),
        (120.0, 0.0, true),
    ];
    let mut modes = Vec::with_capacity(script.len() + 1);
    let count = allocations_during(|| {
        for (i, (x, y, seen)) in script.iter().enumerate() {
            let pose = Pose2::try_new(*x, *y, 0.0).unwrap();
            // The script moves the vehicle by hand: each step says so.
            let input = StepInput {
                nav_reset: true,
                time_s: i as f64,
                pose,
                frame: seen.then_some(FrameResult {
                    nav_covariance_m2: None,
                    image_time_s: None,
                    pose_at_image: pose,
                    tiles: line,
                }),
            };
            modes.push(tracker.step(&input).unwrap().command.mode);
        }
        tracker.start_follow_up().unwrap();
        let pose = Pose2::try_new(120.0, 0.0, 0.0).unwrap();
        let input = StepInput {
            nav_reset: false,
            time_s: 100.0,
            pose,
            frame: None,
        };
        modes.push(tracker.step(&input).unwrap().command.mode);
    });
    assert_eq!(count, 0);
    for mode in [Mode::Search, Mode::Follow, Mode::Return, Mode::Done] {
        assert!(modes.contains(&mode), "{mode:?} not reached: {modes:?}");
    }
    assert!(tracker.route().accepted_count() >= 3);
}
