//! A classifier result that arrives after a newer one is ignored with its reason and counted;
//! it never reaches the route map and never steers.

mod common;

use cable_frame::Pose2;
use cable_search::{FrameRefusal, FrameResult, StepInput, StepReport};
use common::paper_tracker::{PaperBuffers, paper_tracker};

const DT_S: f64 = 0.2;

fn line() -> cable_detect_tiles::TileGrid<3> {
    cable_detect_tiles::TileGrid::<3>::from_tiles(&[(0, 1), (1, 1), (2, 1)]).unwrap()
}

/// The vehicle at `x` on a pass 2 m west of the prior at time `t`, with the result of the
/// image taken at `image_t` (where it was then), if any.
fn at(t: f64, image_t: Option<f64>) -> StepInput<3> {
    let pose = |t: f64| Pose2::try_new(t, 5.5, 0.0).unwrap();
    let frame = image_t.map(|i| FrameResult::new(pose(i), line()).with_image_time_s(i));
    StepInput::new(t, pose(t), frame)
}

#[test]
fn an_out_of_order_frame_is_refused_counted_and_never_steers() {
    let mut a = Box::new(PaperBuffers::new());
    let mut b = Box::new(PaperBuffers::new());
    let (mut tracker, mut twin) = (paper_tracker(&mut a), paper_tracker(&mut b));
    let mut t = 0.0;
    let mut fly = |input: StepInput<3>, twin_input: StepInput<3>| -> (StepReport, StepReport) {
        (
            tracker_step(&mut tracker, &input),
            tracker_step(&mut twin, &twin_input),
        )
    };
    fn tracker_step(
        tracker: &mut cable_search::Tracker<'_, 3, 2048>,
        input: &StepInput<3>,
    ) -> StepReport {
        tracker.step(input).unwrap()
    }
    // A pass with a frame every fifth step; the twin gets the same.
    for k in 0..100 {
        let image = (k > 0 && k % 5 == 0).then_some(t - DT_S);
        fly(at(t, image), at(t, image));
        t += DT_S;
    }
    // The result of an image taken 3 s ago, after the newer ones: refused, and the step is
    // the twin's step without a frame.
    let (late, none) = fly(at(t, Some(t - 3.0)), at(t, None));
    assert_eq!(late.frame_refused, Some(FrameRefusal::OutOfOrder));
    assert_eq!(
        (late.observation, late.filter, late.route_error),
        (None, None, None)
    );
    assert_eq!(late.command, none.command);
    assert!(late.command.heading_rad.is_finite());
    t += DT_S;
    // Its re-delivery after a newer one is out of order again; the newer one is used.
    let (newer, _) = fly(at(t, Some(t - DT_S)), at(t, Some(t - DT_S)));
    assert_eq!(newer.frame_refused, None);
    assert!(newer.observation.is_some());
    t += DT_S;
    let (again, none) = fly(at(t, Some(t - 3.2)), at(t, None));
    assert_eq!(again.frame_refused, Some(FrameRefusal::OutOfOrder));
    assert_eq!(again.command, none.command);
    assert_eq!(tracker.frame_counts().out_of_order, 2);
    assert_eq!(twin.frame_counts().out_of_order, 0);
    assert_eq!(
        tracker.route().accepted_count(),
        twin.route().accepted_count()
    );
    let nodes = |t: &cable_search::Tracker<'_, 3, 2048>| t.route().nodes().collect::<Vec<_>>();
    assert_eq!(nodes(&tracker), nodes(&twin));
}
