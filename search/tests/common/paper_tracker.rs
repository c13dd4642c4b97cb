//! The tracker that several tests fly: the paper's configuration, a 100-node route along
//! north at 1.2 m spacing with the prior 7.5 m east of the cable, 3 x 3 tiles.

use cable_detect_tiles::{Camera, SurveyDirection};
use cable_frame::{CableFrame, CablePoint, SurveyInterval};
use cable_graph::RouteBuffers;
use cable_search::{ImprovementSet, Tracker, TrackerSettings};
use nalgebra::Point2;

/// Route storage for [`paper_tracker`]; box it, it is large.
pub type PaperBuffers = RouteBuffers<100, 256>;

/// The paper-trial tracker over `buffers`, surveying x_c from 0 to 118.8 m.
pub fn paper_tracker(buffers: &mut PaperBuffers) -> Tracker<'_, 3, 2048> {
    paper_tracker_with(buffers, ImprovementSet::DEFAULT)
}

/// The same with only the given improvements.
pub fn paper_tracker_with(
    buffers: &mut PaperBuffers,
    improvements: ImprovementSet,
) -> Tracker<'_, 3, 2048> {
    let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).unwrap();
    let frame = CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), 0.0).unwrap();
    let prior: Vec<CablePoint> = (0..100)
        .map(|i| CablePoint::new(1.2 * i as f64, 7.5))
        .collect();
    Tracker::try_new(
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
    .unwrap()
}
