//! The tracker that owns its storage ([`OwnedTracker`]) and building a tracker in place:
//! [`Tracker::idle`] and [`Tracker::restart`] fly the survey that [`Tracker::try_new`]
//! flies, step for step, and a refused restart leaves the tracker as it was.

mod common;

use cable_detect_tiles::{SurveyDirection, TileGrid};
use cable_frame::{CableFrame, CablePoint, Pose2, SurveyInterval};
use cable_graph::{RouteBuffers, RouteError, RouteStore};
use cable_search::{
    FrameResult, Mode, OwnedTracker, StepInput, StepReport, Tracker, TrackerConfig, TrackerError,
};
use common::paper_tracker::{PaperBuffers, paper_tracker};

type Owned = OwnedTracker<3, 2048, 100, 256>;

fn config() -> TrackerConfig {
    let camera =
        cable_detect_tiles::Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).unwrap();
    cable_search::TrackerSettings::paper_trial(camera)
        .build()
        .unwrap()
}

fn prior() -> Vec<CablePoint> {
    (0..100)
        .map(|i| CablePoint::new(1.2 * i as f64, 7.5))
        .collect()
}

fn interval() -> SurveyInterval {
    SurveyInterval::try_new(0.0, 118.8).unwrap()
}

/// `steps` closed-loop steps from `*t`: 1 m/s along the commanded heading, an image every
/// second whose tiles show the cable (at east 0) when the vehicle is within a metre of it.
fn fly<S: RouteStore>(
    tracker: &mut Tracker<'_, 3, 2048, CableFrame, S>,
    pose: &mut Pose2,
    t: &mut f64,
    steps: usize,
) -> Vec<Result<StepReport, TrackerError>> {
    let line = TileGrid::<3>::from_tiles(&[(0, 1), (1, 1), (2, 1)]).unwrap();
    let mut reports = Vec::new();
    for k in 0..steps {
        let frame = (k % 4 == 0).then(|| FrameResult {
            nav_covariance_m2: None,
            pose_at_image: *pose,
            image_time_s: None,
            tiles: if pose.y_m().abs() < 1.0 {
                line
            } else {
                TileGrid::empty()
            },
        });
        let report = tracker.step(&StepInput {
            nav_reset: false,
            time_s: *t,
            pose: *pose,
            frame,
        });
        if let Ok(r) = report {
            let h = r.command.heading_rad;
            *pose = Pose2::try_new(pose.x_m() + 0.25 * h.cos(), pose.y_m() + 0.25 * h.sin(), h)
                .unwrap();
        }
        reports.push(report);
        *t += 0.25;
    }
    reports
}

fn start() -> Pose2 {
    Pose2::try_new(-2.0, 7.5, 0.0).unwrap()
}

#[test]
fn an_idle_tracker_refuses_to_step_until_restarted() {
    let mut tracker: Box<Owned> = Box::new(OwnedTracker::idle(RouteBuffers::new()));
    assert_eq!(tracker.mode(), Mode::Done);
    assert!(tracker.route().is_empty());
    let input = StepInput::new(0.0, start(), None);
    assert_eq!(tracker.step(&input), Err(TrackerError::NoRoute));
    assert_eq!(
        tracker.start_follow_up(),
        Err(TrackerError::Route(RouteError::TooFewNodes))
    );
    tracker
        .restart(
            config(),
            CableFrame::IDENTITY,
            interval(),
            SurveyDirection::Increasing,
            &prior(),
        )
        .unwrap();
    assert_eq!(tracker.mode(), Mode::Search);
    assert!(tracker.step(&input).is_ok());
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn a_restarted_owned_tracker_flies_the_borrowed_trackers_survey() {
    let mut buffers = Box::new(PaperBuffers::new());
    let mut borrowed = paper_tracker(&mut buffers);
    let mut owned: Box<Owned> = Box::new(OwnedTracker::idle(RouteBuffers::new()));
    let restart = |owned: &mut Owned| {
        owned
            .restart(
                config(),
                CableFrame::IDENTITY,
                interval(),
                SurveyDirection::Increasing,
                &prior(),
            )
            .unwrap();
    };
    restart(owned.as_mut());
    let (mut pose_a, mut t_a, mut pose_b, mut t_b) = (start(), 0.0, start(), 0.0);
    let a = fly(&mut borrowed, &mut pose_a, &mut t_a, 800);
    let b = fly(owned.as_mut(), &mut pose_b, &mut t_b, 800);
    assert_eq!(a, b);
    assert!(borrowed.route().accepted_count() > 0);
    assert!(
        a.iter()
            .any(|r| r.is_ok_and(|r| r.command.mode == Mode::Follow))
    );

    // A restart in the middle of that survey starts it again from scratch: the same survey
    // as a fresh tracker's.
    restart(owned.as_mut());
    assert_eq!(owned.route().accepted_count(), 0);
    let mut buffers = Box::new(PaperBuffers::new());
    let mut fresh = paper_tracker(&mut buffers);
    let (mut pose_a, mut t_a, mut pose_b, mut t_b) = (start(), 0.0, start(), 0.0);
    assert_eq!(
        fly(&mut fresh, &mut pose_a, &mut t_a, 800),
        fly(owned.as_mut(), &mut pose_b, &mut t_b, 800)
    );
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn a_refused_restart_leaves_the_tracker_as_it_was() {
    let mut buffers = Box::new(PaperBuffers::new());
    let mut reference = paper_tracker(&mut buffers);
    let mut owned: Box<Owned> = Box::new(OwnedTracker::idle(RouteBuffers::new()));
    owned
        .restart(
            config(),
            CableFrame::IDENTITY,
            interval(),
            SurveyDirection::Increasing,
            &prior(),
        )
        .unwrap();
    let (mut pose_a, mut t_a, mut pose_b, mut t_b) = (start(), 0.0, start(), 0.0);
    fly(&mut reference, &mut pose_a, &mut t_a, 300);
    fly(owned.as_mut(), &mut pose_b, &mut t_b, 300);
    let mut nan = prior();
    nan[3].along_m = f64::NAN;
    let long: Vec<CablePoint> = (0..101)
        .map(|i| CablePoint::new(1.2 * i as f64, 0.0))
        .collect();
    let cases = [
        (
            SurveyInterval::try_new(0.0, 130.0).unwrap(),
            prior(),
            TrackerError::IntervalOutsideRoute,
        ),
        (
            interval(),
            nan,
            TrackerError::Route(RouteError::NonFinitePrior { index: 3 }),
        ),
        (
            interval(),
            long,
            TrackerError::Route(RouteError::StorageTooSmall {
                what: cable_graph::route::Capacity::Nodes,
                required: 101,
                provided: 100,
            }),
        ),
        (
            interval(),
            prior()[..1].to_vec(),
            TrackerError::Route(RouteError::TooFewNodes),
        ),
    ];
    for (interval, prior, expected) in cases {
        let refused = owned.restart(
            config(),
            CableFrame::IDENTITY,
            interval,
            SurveyDirection::Decreasing,
            &prior,
        );
        assert_eq!(refused, Err(expected));
    }
    assert_eq!(owned.mode(), reference.mode());
    assert_eq!(owned.direction(), SurveyDirection::Increasing);
    assert_eq!(
        fly(&mut reference, &mut pose_a, &mut t_a, 500),
        fly(owned.as_mut(), &mut pose_b, &mut t_b, 500)
    );
}
