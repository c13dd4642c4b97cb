//! `lateral_runs`: the tracker ends a run after more than `Improvements::RUN_GAP_FRAMES`
//! classified frames in a row without a line, so lines one frame beyond the limit apart never
//! make a run; with the switch off the paper's distance test alone decides, and lines a few
//! decimetres apart make a run whatever lies between them.

mod common;

use cable_detect_tiles::TileGrid;
use cable_frame::Pose2;
use cable_search::{FrameResult, Improvement, ImprovementSet, Improvements, StepInput};
use common::paper_tracker::{PaperBuffers, paper_tracker_with};

const DT_S: f64 = 0.5;

/// A vehicle holding still over the prior with a frame every step and a line under it in
/// every `every`-th frame: whether a run was accepted within 200 frames.
fn accepts(improvements: ImprovementSet, every: usize) -> bool {
    let mut buffers = Box::new(PaperBuffers::new());
    let mut tracker = paper_tracker_with(&mut buffers, improvements);
    let line = TileGrid::<3>::from_tiles(&[(0, 1), (1, 1), (2, 1)]).unwrap();
    let pose = Pose2::try_new(40.0, 7.5, 0.0).unwrap();
    (0..200).any(|k| {
        let tiles = if k % every == 0 {
            line
        } else {
            TileGrid::<3>::empty()
        };
        let input = StepInput::new(k as f64 * DT_S, pose, Some(FrameResult::new(pose, tiles)));
        let report = tracker.step(&input).unwrap();
        report.filter.is_some_and(|f| f.is_accepted())
    })
}

#[test]
#[cfg_attr(miri, ignore)] // hundreds of steps
fn a_run_reaches_across_at_most_the_frame_limit() {
    let most = usize::try_from(Improvements::RUN_GAP_FRAMES).unwrap();
    // The spans and the bearings checks do not apply to a vehicle holding still: only the
    // frame count differs between these cases.
    let on = ImprovementSet::DEFAULT.without(Improvement::RunSpan);
    assert!(
        accepts(on, most + 1),
        "{most} frames without a line between lines"
    );
    assert!(!accepts(on, most + 2), "{} frames without a line", most + 1);
    let off = on.without(Improvement::LateralRuns);
    assert!(accepts(off, most + 2));
}
