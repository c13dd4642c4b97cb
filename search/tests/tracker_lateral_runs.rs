//! `lateral_runs`: the tracker ends a run after more than `Improvements::RUN_GAP_FRAMES`
//! classified frames in a row without a line, so lines one frame beyond the limit apart never
//! make a run; with the switch off the paper's distance test alone decides, and lines a few
//! decimetres apart make a run whatever lies between them.

use cable_detect_tiles::{Camera, SurveyDirection, TileGrid};
use cable_frame::{CableFrame, CablePoint, Pose2, SurveyInterval};
use cable_graph::RouteBuffers;
use cable_search::{
    FrameResult, Improvement, ImprovementSet, Improvements, StepInput, Tracker, TrackerSettings,
};
use nalgebra::Point2;

const DT_S: f64 = 0.5;

/// A vehicle holding still over the prior with a frame every step and a line under it in
/// every `every`-th frame: whether a run was accepted within 200 frames.
fn accepts(improvements: ImprovementSet, every: usize) -> bool {
    let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).unwrap();
    let frame = CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), 0.0).unwrap();
    let prior: Vec<CablePoint> = (0..100)
        .map(|i| CablePoint::new(1.2 * i as f64, 0.0))
        .collect();
    let mut buffers = Box::new(RouteBuffers::<100, 256>::new());
    let mut tracker = Tracker::<3, 2048>::try_new(
        TrackerSettings::paper_trial(camera)
            .with_improvements(improvements)
            .build()
            .unwrap(),
        frame,
        SurveyInterval::try_new(0.0, 118.8).unwrap(),
        SurveyDirection::Increasing,
        &prior,
        buffers.storage(),
    )
    .unwrap();
    let line = TileGrid::<3>::from_tiles(&[(0, 1), (1, 1), (2, 1)]).unwrap();
    let pose = Pose2::try_new(40.0, 0.0, 0.0).unwrap();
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
    let on = ImprovementSet::ALL.without(Improvement::RunSpan);
    assert!(
        accepts(on, most + 1),
        "{most} frames without a line between lines"
    );
    assert!(!accepts(on, most + 2), "{} frames without a line", most + 1);
    let off = on.without(Improvement::LateralRuns);
    assert!(accepts(off, most + 2));
}
