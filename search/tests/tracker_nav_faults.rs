//! Navigation faults through the public API: a single bad fix is held and never ends a
//! survey, a reported reset is trusted at once, an unreported jump once the navigation
//! confirms it, the end needs the done distance, and a survey can be resumed.

mod common;

use cable_detect_tiles::{Camera, SurveyDirection};
use cable_frame::{CableFrame, CablePoint, Pose2, SurveyInterval};
use cable_graph::RouteBuffers;
use cable_search::{
    Mode, NavigationSettings, PoseCheck, StepInput, StepReport, Tracker, TrackerError,
    TrackerSettings,
};
use common::paper_tracker::{PaperBuffers, paper_tracker};
use nalgebra::Point2;

const DT_S: f64 = 0.2;

fn at(t: f64, x: f64) -> StepInput<3> {
    StepInput::new(t, Pose2::try_new(x, 7.5, 0.0).unwrap(), None)
}

/// Flies along the prior at 1 m/s from `x0` to `x1`, from time `t`; returns the time after.
fn fly(tracker: &mut Tracker<'_, 3, 2048>, t: &mut f64, x0: f64, x1: f64) -> StepReport {
    let mut x = x0;
    let mut last = None;
    while x <= x1 {
        let report = tracker.step(&at(*t, x)).unwrap();
        assert_eq!(report.pose, PoseCheck::Trusted, "{x}");
        last = Some(report);
        *t += DT_S;
        x += DT_S;
    }
    last.unwrap()
}

#[test]
fn an_outlier_past_the_end_is_held_and_the_survey_goes_on() {
    let mut buffers = Box::new(PaperBuffers::new());
    let mut tracker = paper_tracker(&mut buffers);
    let mut t = 0.0;
    let before = fly(&mut tracker, &mut t, 0.0, 30.0);
    for far in [150.0, 1e7] {
        let held = tracker.step(&at(t, far)).unwrap();
        assert_eq!(held.pose, PoseCheck::Held { poses: 1 });
        assert_eq!(held.command.mode, tracker.mode());
        assert_ne!(tracker.mode(), Mode::Done);
        assert_eq!(held.command.heading_rad, before.command.heading_rad);
        assert!(held.command.heading_rad.is_finite());
        t += DT_S;
    }
    let after = tracker.step(&at(t, 30.4)).unwrap();
    assert_eq!(after.pose, PoseCheck::Trusted);
    assert_ne!(tracker.mode(), Mode::Done);
}

#[test]
fn a_held_step_changes_nothing_but_the_check() {
    let mut a_buf = Box::new(PaperBuffers::new());
    let mut b_buf = Box::new(PaperBuffers::new());
    let mut a = paper_tracker(&mut a_buf);
    let mut b = paper_tracker(&mut b_buf);
    let (mut ta, mut tb) = (0.0, 0.0);
    fly(&mut a, &mut ta, 0.0, 20.0);
    fly(&mut b, &mut tb, 0.0, 20.0);
    // b sees an outlier at the time a sees nothing; both then go on alike.
    assert!(!b.step(&at(tb, 200.0)).unwrap().pose.is_trusted());
    // No later step may come before the held one (after the last trusted step, though).
    assert_eq!(
        b.step(&at(tb - 0.5 * DT_S, 20.2)),
        Err(TrackerError::TimeReversed)
    );
    let ra = a.step(&at(ta + DT_S, 20.4)).unwrap();
    let rb = b.step(&at(tb + DT_S, 20.4)).unwrap();
    assert_eq!(ra, rb);
    assert_eq!(a.mode(), b.mode());
    assert_eq!(a.segment(), b.segment());
}

#[test]
fn a_reported_reset_is_trusted_at_once_and_an_unreported_jump_once_confirmed() {
    let mut buffers = Box::new(PaperBuffers::new());
    let mut tracker = paper_tracker(&mut buffers);
    let mut t = 0.0;
    fly(&mut tracker, &mut t, 0.0, 10.0);
    let reset = tracker.step(&at(t, 60.0).with_nav_reset(true)).unwrap();
    assert_eq!(reset.pose, PoseCheck::Reset);
    t += DT_S;
    let confirm = NavigationSettings::DEFAULT_CONFIRM_POSES;
    for k in 1..confirm {
        let r = tracker.step(&at(t, 30.0)).unwrap();
        assert_eq!(r.pose, PoseCheck::Held { poses: k });
        t += DT_S;
    }
    assert_eq!(
        tracker.step(&at(t, 30.0)).unwrap().pose,
        PoseCheck::Confirmed
    );
    t += DT_S;
    assert_eq!(tracker.step(&at(t, 30.2)).unwrap().pose, PoseCheck::Trusted);
}

fn tracker_with(settings: TrackerSettings, buffers: &mut PaperBuffers) -> Tracker<'_, 3, 2048> {
    let frame = CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), 0.0).unwrap();
    let prior: Vec<CablePoint> = (0..100)
        .map(|i| CablePoint::new(1.2 * i as f64, 7.5))
        .collect();
    Tracker::try_new(
        settings.build().unwrap(),
        frame,
        SurveyInterval::try_new(0.0, 118.8).unwrap(),
        SurveyDirection::Increasing,
        &prior,
        buffers.storage(),
    )
    .unwrap()
}

#[test]
fn done_needs_the_done_distance_past_the_end_and_a_survey_can_be_resumed() {
    let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).unwrap();
    let mut settings = TrackerSettings::paper_trial(camera);
    settings.navigation.done_distance_m = 1.0;
    let mut buffers = Box::new(RouteBuffers::<100, 256>::new());
    let mut tracker = tracker_with(settings, &mut buffers);
    assert_eq!(tracker.resume(), Err(TrackerError::NotDone));
    let mut t = 0.0;
    // A reset puts the vehicle 0.2 m past the end: not yet done.
    tracker.step(&at(t, 100.0)).unwrap();
    t += DT_S;
    let r = tracker.step(&at(t, 119.0).with_nav_reset(true)).unwrap();
    assert_ne!(r.command.mode, Mode::Done);
    t += DT_S;
    let r = fly(&mut tracker, &mut t, 119.2, 119.6);
    assert_ne!(r.command.mode, Mode::Done);
    let r = fly(&mut tracker, &mut t, 119.8, 121.0);
    assert_eq!(r.command.mode, Mode::Done);
    // Resumed: the same survey, in the same direction, from wherever the vehicle is.
    tracker.resume().unwrap();
    assert_eq!(tracker.mode(), Mode::Search);
    assert_eq!(tracker.direction(), SurveyDirection::Increasing);
    let r = tracker.step(&at(t, 100.0).with_nav_reset(true)).unwrap();
    assert_ne!(r.command.mode, Mode::Done);
    assert!(r.command.heading_rad.is_finite());
    t += DT_S;
    let r = fly(&mut tracker, &mut t, 100.2, 110.0);
    assert_ne!(r.command.mode, Mode::Done);
}

#[test]
fn navigation_settings_out_of_range_are_named() {
    use cable_search::Field;
    let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).unwrap();
    type Spoil = fn(&mut NavigationSettings);
    let cases: [(Spoil, Field); 4] = [
        (|n| n.max_speed_mps = f64::INFINITY, Field::MaxSpeed),
        (|n| n.jump_margin_m = -1.0, Field::JumpMargin),
        (|n| n.confirm_poses = 0, Field::ConfirmPoses),
        (|n| n.done_distance_m = f64::NAN, Field::DoneDistance),
    ];
    for (spoil, field) in cases {
        let mut settings = TrackerSettings::paper_trial(camera);
        spoil(&mut settings.navigation);
        assert_eq!(settings.build(), Err(TrackerError::InvalidConfig(field)));
    }
}

fn line() -> cable_detect_tiles::TileGrid<3> {
    cable_detect_tiles::TileGrid::<3>::from_tiles(&[(0, 1), (1, 1), (2, 1)]).unwrap()
}

fn seen(t: f64, x: f64, y: f64, image: (f64, f64, Option<f64>)) -> StepInput<3> {
    let frame =
        cable_search::FrameResult::new(Pose2::try_new(image.0, image.1, 0.0).unwrap(), line());
    let frame = match image.2 {
        Some(time_s) => frame.with_image_time_s(time_s),
        None => frame,
    };
    StepInput::new(t, Pose2::try_new(x, y, 0.0).unwrap(), Some(frame))
}

#[test]
fn a_redelivered_frame_is_ignored_and_counted() {
    use cable_search::FrameRefusal;
    let mut buffers = Box::new(PaperBuffers::new());
    let mut tracker = paper_tracker(&mut buffers);
    let mut t = 0.0;
    fly(&mut tracker, &mut t, 0.0, 20.0);
    let first = tracker
        .step(&seen(t, 20.2, 7.5, (20.0, 7.5, Some(t - DT_S))))
        .unwrap();
    assert!(first.observation.is_some());
    assert_eq!(first.frame_refused, None);
    let again = tracker
        .step(&seen(t + DT_S, 20.4, 7.5, (20.0, 7.5, Some(t - DT_S))))
        .unwrap();
    assert_eq!(again.frame_refused, Some(FrameRefusal::Duplicate));
    assert_eq!((again.observation, again.filter), (None, None));
    assert_eq!(tracker.frame_counts().duplicates, 1);
}

#[test]
fn a_frame_taken_where_the_vehicle_was_not_is_refused_with_a_reason() {
    use cable_search::FrameRefusal;
    for image_time in [Some(19.8), None] {
        let mut buffers = Box::new(PaperBuffers::new());
        let mut tracker = paper_tracker(&mut buffers);
        let mut t = 0.0;
        fly(&mut tracker, &mut t, 0.0, 20.0);
        let mode = tracker.mode();
        // 40 m to the side of where the vehicle was (the latency fault), and 1e6 m.
        for (k, aside) in [40.0, 1e6].into_iter().enumerate() {
            let time = image_time.map(|i| i + DT_S * k as f64);
            let r = tracker
                .step(&seen(t, 20.2, 7.5, (20.0, 7.5 + aside, time)))
                .unwrap();
            assert_eq!(r.frame_refused, Some(FrameRefusal::ImagePoseFar), "{aside}");
            assert_eq!((r.observation, r.filter), (None, None));
            assert_eq!(tracker.mode(), mode);
            t += DT_S;
        }
        assert_eq!(tracker.frame_counts().far_image_poses, 2);
        assert_eq!(tracker.route().accepted_count(), 0);
    }
}

#[test]
fn a_line_beyond_the_envelope_never_steers_in_search() {
    let mut buffers = Box::new(PaperBuffers::new());
    let mut tracker = paper_tracker(&mut buffers);
    // Far out (37 m east: the prior is at 7.5 m, sigma_max 14.14 m, the threshold 10 m):
    // Return; then back inside the envelope at 2.5 m/s: Search.
    let mut t = 0.0;
    let mut y = 37.0;
    assert_eq!(
        tracker.step(&at_y(t, 50.0, y)).unwrap().command.mode,
        Mode::Return
    );
    while y > 20.0 {
        t += DT_S;
        y -= 0.5;
        tracker.step(&at_y(t, 50.0, y)).unwrap();
    }
    assert_eq!(tracker.mode(), Mode::Search);
    // The image taken at the start, out there, arrives now: the line is seen 37 m east,
    // beyond the envelope by more than the threshold, where the cable cannot be.
    let r = tracker
        .step(&seen(t + DT_S, 50.0, y, (50.0, 37.0, Some(0.0))))
        .unwrap();
    assert_eq!(r.frame_refused, None);
    assert!(r.observation.is_some() && r.filter.is_some());
    assert_eq!(r.command.mode, Mode::Search);
    // The control: a line seen where the vehicle is now steers.
    let r = tracker
        .step(&seen(t + 2.0 * DT_S, 50.0, y, (50.0, y, Some(t + DT_S))))
        .unwrap();
    assert_eq!(r.command.mode, Mode::Follow);
}

fn at_y(t: f64, x: f64, y: f64) -> StepInput<3> {
    StepInput::new(t, Pose2::try_new(x, y, 0.0).unwrap(), None)
}

#[test]
fn the_command_asks_to_slow_in_a_follow_without_results_and_to_hold_at_done() {
    use cable_search::{SpeedRequest, SpeedSettings};
    let mut buffers = Box::new(PaperBuffers::new());
    let mut tracker = paper_tracker(&mut buffers);
    let mut t = 0.0;
    assert_eq!(
        fly(&mut tracker, &mut t, 0.0, 20.0).command.speed,
        SpeedRequest::Cruise
    );
    let r = tracker
        .step(&seen(t, 20.2, 7.5, (20.2, 7.5, Some(t))))
        .unwrap();
    assert_eq!(
        (r.command.mode, r.command.speed),
        (Mode::Follow, SpeedRequest::Cruise)
    );
    let since = t;
    let mut x = 20.2;
    let mut last = r;
    while t - since < SpeedSettings::DEFAULT_SLOW_AFTER_S {
        t += DT_S;
        x += 0.05;
        last = tracker.step(&at(t, x)).unwrap();
        assert_eq!(last.command.mode, Mode::Follow);
        let slow = t - since >= SpeedSettings::DEFAULT_SLOW_AFTER_S;
        assert_eq!(last.command.speed == SpeedRequest::Slow, slow, "{t}");
    }
    assert_eq!(last.command.speed, SpeedRequest::Slow);
    // A result again: cruise.
    t += DT_S;
    let r = tracker
        .step(&seen(t, x, 7.5, (20.0, 7.5, Some(t - 1.0))))
        .unwrap();
    assert_eq!(r.command.speed, SpeedRequest::Cruise);
    t += DT_S;
    let done = tracker.step(&at(t, 120.0).with_nav_reset(true)).unwrap();
    assert_eq!(
        (done.command.mode, done.command.speed),
        (Mode::Done, SpeedRequest::Hold)
    );
}

#[test]
fn const_parameter_mismatches_are_refused_at_construction_by_name() {
    let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).unwrap();
    let frame = CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), 0.0).unwrap();
    let prior: Vec<CablePoint> = (0..100)
        .map(|i| CablePoint::new(1.2 * i as f64, 7.5))
        .collect();
    let interval = SurveyInterval::try_new(0.0, 118.8).unwrap();
    let inc = SurveyDirection::Increasing;
    let trial = TrackerSettings::paper_trial(camera);
    // Thresholds for a 3 x 3 detector in a 5 x 5 tracker.
    let mut buffers = Box::new(RouteBuffers::<100, 256>::new());
    let five = Tracker::<5, 2048>::try_new(
        trial.build().unwrap(),
        frame,
        interval,
        inc,
        &prior,
        buffers.storage(),
    );
    assert_eq!(
        five.err(),
        Some(TrackerError::DetectorGridMismatch {
            configured: 3,
            grid: 5
        })
    );
    let mut buffers = Box::new(RouteBuffers::<100, 256>::new());
    let five = Tracker::<5, 2048>::try_new(
        trial.for_grid::<5>().build().unwrap(),
        frame,
        interval,
        inc,
        &prior,
        buffers.storage(),
    );
    assert!(five.is_ok());
    // Four envelope entries at 0.1 m cannot reach sigma_max = 14.14 m.
    let mut buffers = Box::new(RouteBuffers::<100, 256>::new());
    let small = Tracker::<3, 4>::try_new(
        trial.build().unwrap(),
        frame,
        interval,
        inc,
        &prior,
        buffers.storage(),
    );
    assert_eq!(small.err(), Some(TrackerError::EnvelopeTableTooSmall));
    let shown = format!(
        "{}",
        TrackerError::DetectorGridMismatch {
            configured: 3,
            grid: 5
        }
    );
    assert!(
        shown.contains("3 x 3") && shown.contains("5 x 5"),
        "{shown}"
    );
}

#[test]
fn a_finite_pose_beyond_the_range_is_out_of_range_not_non_finite() {
    let mut buffers = Box::new(PaperBuffers::new());
    let mut tracker = paper_tracker(&mut buffers);
    tracker.step(&at(0.0, 0.0)).unwrap();
    let far = StepInput::new(0.2, Pose2::try_new(1e9, 7.5, 0.0).unwrap(), None);
    assert_eq!(tracker.step(&far), Err(TrackerError::OutOfRange));
}

#[test]
fn a_non_finite_image_time_is_refused_and_changes_nothing() {
    let mut buffers = Box::new(PaperBuffers::new());
    let mut tracker = paper_tracker(&mut buffers);
    let mut t = 0.0;
    fly(&mut tracker, &mut t, 0.0, 5.0);
    let before = format!("{tracker:?}");
    for bad in [f64::NAN, f64::INFINITY] {
        let r = tracker.step(&seen(t, 5.2, 7.5, (5.2, 7.5, Some(bad))));
        assert_eq!(r, Err(TrackerError::NonFinite));
        assert_eq!(format!("{tracker:?}"), before);
    }
}
