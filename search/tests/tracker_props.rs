//! Tracker invariants under arbitrary finite input, and its error behaviour.

use cable_detect_tiles::{Camera, SurveyDirection, TileGrid};
use cable_frame::{CableFrame, CablePoint, Pose2, SurveyInterval};
use cable_graph::RouteBuffers;
use cable_search::{
    Command, FrameResult, Mode, StepInput, StepReport, Tracker, TrackerError, TrackerSettings,
};
use nalgebra::Point2;
use proptest::prelude::*;

const N: usize = 3;
const E: usize = 2048;
type Buffers = RouteBuffers<100, 256>;

fn camera() -> Camera {
    Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).unwrap()
}

/// A route along a frame heading 30 degrees east of north, away from the origin, with a
/// gently curved prior: nothing lines up with the world axes.
fn setup(buffers: &mut Buffers) -> Tracker<'_, N, E> {
    let frame =
        CableFrame::try_from_origin_heading(Point2::new(1000.0, -500.0), 30f64.to_radians())
            .unwrap();
    let prior: Vec<CablePoint> = (0..100)
        .map(|i| {
            let x = 1.2 * i as f64;
            CablePoint::new(x, 7.5 + 2.0 * (x / 30.0).sin())
        })
        .collect();
    Tracker::try_new(
        TrackerSettings::paper_trial(camera()).build().unwrap(),
        frame,
        SurveyInterval::try_new(0.0, 118.8).unwrap(),
        SurveyDirection::Increasing,
        &prior,
        buffers.storage(),
    )
    .unwrap()
}

fn world(tracker: &Tracker<'_, N, E>, along: f64, normal: f64, heading: f64) -> Pose2 {
    let p = tracker
        .frame()
        .cable_to_world(&CablePoint::new(along, normal));
    Pose2::try_new(p.x, p.y, tracker.frame().heading_to_world_rad(heading)).unwrap()
}

fn finite(c: &Command) -> bool {
    c.heading_rad.is_finite()
        && c.heading_rad.abs() <= core::f64::consts::PI + 1e-12
        && c.segment_start.is_finite()
        && c.target.is_finite()
        && c.cross_track_m.is_finite()
}

/// One step of a random sequence: time increment, pose in the cable frame, and an optional
/// frame (taken at a pose shortly before, with random tiles).
#[derive(Clone, Debug)]
struct Step {
    dt: f64,
    along: f64,
    normal: f64,
    heading: f64,
    frame: Option<(f64, f64, [[bool; N]; N])>,
}

fn step_strategy() -> impl Strategy<Value = Step> {
    (
        0.0f64..3.0,
        -20.0f64..130.0,
        -30.0f64..45.0,
        -3.2f64..3.2,
        proptest::option::weighted(
            0.5,
            (
                -1.0f64..1.0,
                -1.0f64..1.0,
                proptest::array::uniform3(proptest::array::uniform3(any::<bool>())),
            ),
        ),
    )
        .prop_map(|(dt, along, normal, heading, frame)| Step {
            dt,
            along,
            normal,
            heading,
            frame,
        })
}

fn run(tracker: &mut Tracker<'_, N, E>, t: &mut f64, s: &Step) -> StepReport {
    *t += s.dt;
    let pose = world(tracker, s.along, s.normal, s.heading);
    let frame = s.frame.map(|(da, dn, tiles)| FrameResult {
        nav_covariance_m2: None,
        image_time_s: None,
        pose_at_image: world(tracker, s.along + da, s.normal + dn, s.heading),
        tiles: TileGrid::from_bools(tiles),
    });
    // Each step puts the vehicle anywhere: it says the navigation was reset, so that the
    // mode machine sees every pose.
    tracker
        .step(&StepInput {
            nav_reset: true,
            time_s: *t,
            pose,
            frame,
        })
        .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(miri) { 1 } else { 48 }))]

    /// Finite input never errors and never gives a non-finite command; Search targets lie
    /// inside the envelope about the estimated route.
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn finite_input_gives_finite_commands_and_targets_inside_the_envelope(
        steps in proptest::collection::vec(step_strategy(), 1..80),
    ) {
        let mut buffers = Box::new(Buffers::new());
        let mut tracker = setup(&mut buffers);
        let mut t = 0.0;
        for s in &steps {
            let report = run(&mut tracker, &mut t, s);
            let c = report.command;
            prop_assert!(finite(&c), "{:?}", c);
            prop_assert_eq!(c.mode, tracker.mode());
            if c.mode == Mode::Search {
                let route = tracker.route();
                let along = c.target.along_m;
                let centre = route.lateral_m(along);
                prop_assert!(centre.is_some(), "target {:?} off the route", c.target);
                let offset = (c.target.normal_m - centre.unwrap_or(0.0)).abs();
                prop_assert!(offset <= route.sigma_m(along) + 1e-6,
                    "target {:?}: {} beyond sigma {}", c.target, offset, route.sigma_m(along));
            }
        }
    }

    /// Done is absorbing: whatever comes after it, the tracker holds, until a follow-up is
    /// requested; a follow-up outside Done is refused.
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn done_is_absorbing_until_a_follow_up(
        before in proptest::collection::vec(step_strategy(), 0..20),
        after in proptest::collection::vec(step_strategy(), 1..30),
    ) {
        let mut buffers = Box::new(Buffers::new());
        let mut tracker = setup(&mut buffers);
        let mut t = 0.0;
        for s in &before {
            run(&mut tracker, &mut t, s);
            if tracker.mode() != Mode::Done {
                prop_assert_eq!(tracker.start_follow_up(), Err(TrackerError::NotDone));
            }
        }
        // Past the end of the interval.
        let end = Step { dt: 1.0, along: 120.0, normal: 7.5, heading: 0.0, frame: None };
        let report = run(&mut tracker, &mut t, &end);
        prop_assert_eq!(report.command.mode, Mode::Done);
        let accepted = tracker.route().accepted_count();
        for s in &after {
            let report = run(&mut tracker, &mut t, s);
            prop_assert_eq!(report.command.mode, Mode::Done);
            prop_assert_eq!(report.command.target, report.command.segment_start);
            prop_assert!(!report.route_updated);
            prop_assert_eq!(tracker.route().accepted_count(), accepted);
        }
        tracker.start_follow_up().unwrap();
        prop_assert_eq!(tracker.mode(), Mode::Search);
        prop_assert_eq!(tracker.direction(), SurveyDirection::Decreasing);
        let report = run(&mut tracker, &mut t, &end);
        prop_assert!(report.command.mode != Mode::Done);
    }

    /// Bad input (NaN or infinite time, time going backwards) is an error and changes
    /// nothing: a tracker that saw it behaves exactly like one that did not.
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn bad_input_changes_nothing(
        steps in proptest::collection::vec(step_strategy(), 2..40),
        bad_at in 0usize..40,
    ) {
        let mut a_buf = Box::new(Buffers::new());
        let mut b_buf = Box::new(Buffers::new());
        let mut a = setup(&mut a_buf);
        let mut b = setup(&mut b_buf);
        let (mut ta, mut tb) = (0.0, 0.0);
        for (i, s) in steps.iter().enumerate() {
            if i == bad_at % steps.len() && i > 0 {
                let pose = world(&b, s.along, s.normal, s.heading);
                for time_s in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, tb - 0.5] {
                    let r = b.step(&StepInput { time_s, pose, frame: None , nav_reset: false });
                    let expected = if time_s.is_finite() { TrackerError::TimeReversed } else { TrackerError::NonFinite };
                    prop_assert_eq!(r, Err(expected));
                }
                if b.mode() != Mode::Done {
                    prop_assert_eq!(b.start_follow_up(), Err(TrackerError::NotDone));
                }
            }
            let ra = run(&mut a, &mut ta, s);
            let rb = run(&mut b, &mut tb, s);
            prop_assert_eq!(ra, rb);
        }
        let na: Vec<_> = a.route().nodes().collect();
        let nb: Vec<_> = b.route().nodes().collect();
        prop_assert_eq!(na, nb);
    }
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn construction_errors() {
    let frame = CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), 0.0).unwrap();
    let prior: Vec<CablePoint> = (0..100)
        .map(|i| CablePoint::new(1.2 * i as f64, 0.0))
        .collect();
    let config = TrackerSettings::paper_trial(camera()).build().unwrap();
    let mut buffers = Box::new(Buffers::new());
    let too_long = SurveyInterval::try_new(-1.0, 118.8).unwrap();
    let r = Tracker::<N, E>::try_new(
        config,
        frame,
        too_long,
        SurveyDirection::Increasing,
        &prior,
        buffers.storage(),
    );
    assert!(matches!(r, Err(TrackerError::IntervalOutsideRoute)));
    let r = Tracker::<N, E>::try_new(
        config,
        frame,
        SurveyInterval::try_new(0.0, 100.0).unwrap(),
        SurveyDirection::Increasing,
        &prior[..1],
        buffers.storage(),
    );
    assert!(matches!(r, Err(TrackerError::Route(_))));
    // Bad settings are refused when built, before any tracker exists.
    let mut settings = *config.settings();
    settings.guidance.waypoint_distance_m = f64::NAN;
    assert!(settings.build().is_err());
    let mut settings = *config.settings();
    settings.guidance.waypoint_distance_m = 6.0;
    settings.guidance.zigzag.beta_min_rad = 0.4;
    settings.guidance.zigzag.beta_max_rad = 0.8;
    settings.guidance.ret.threshold_m = 5.0;
    settings.guidance.los.lookahead_m = 2.0;
    settings.guidance.los.kappa_mps = 0.05;
    let ok = settings.build().unwrap();
    assert_eq!(ok.waypoint_distance_m(), 6.0);
    assert_eq!(ok.ret().threshold_m(), 5.0);
    assert_eq!(ok.ilos().kappa_mps(), 0.05);
    assert_eq!(ok.zigzag().beta_max_rad(), 0.8);
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn a_line_detection_switches_to_follow_along_the_observed_cable() {
    let mut buffers = Box::new(Buffers::new());
    let mut tracker = setup(&mut buffers);
    // Over the prior at x_c = 40, heading along x_c; the cable straight ahead in the image.
    let pose = world(&tracker, 40.0, 7.5 + 2.0 * (40.0f64 / 30.0).sin(), 0.0);
    let tiles = TileGrid::from_tiles(&[(0, 1), (1, 1), (2, 1)]).unwrap();
    let report = tracker
        .step(&StepInput {
            nav_reset: false,
            time_s: 0.0,
            pose,
            frame: Some(FrameResult {
                nav_covariance_m2: None,
                image_time_s: None,
                pose_at_image: pose,
                tiles,
            }),
        })
        .unwrap();
    let c = report.command;
    assert_eq!(c.mode, Mode::Follow);
    let obs = report.observation.unwrap();
    // The segment runs from the observation L_wp = 12 m along its bearing (about x_c; the
    // waypoint's offset is computed in f32, within 3e-7 L_wp).
    assert_eq!(c.segment_start, obs.position());
    let dx = c.target.along_m - c.segment_start.along_m;
    let dy = c.target.normal_m - c.segment_start.normal_m;
    assert!((dx.hypot(dy) - 12.0).abs() < 3e-7 * 12.0);
    // The followed bearing is the observed one fused with the route's direction: it lies
    // between the two (the route's slope at x_c = 40, from an independent derivative of the
    // prior 7.5 + 2 sin(x / 30)).
    let route_rad = ((2.0 / 30.0) * (40.0f64 / 30.0).cos()).atan();
    let followed = dy.atan2(dx);
    let (lo, hi) = (
        obs.bearing_rad().min(route_rad),
        obs.bearing_rad().max(route_rad),
    );
    assert!(
        followed >= lo - 1e-3 && followed <= hi + 1e-3,
        "{followed} not in [{lo}, {hi}]"
    );
    assert!(obs.bearing_rad().abs() < 1e-4);
    // Steers along the cable: the world heading is the frame's (within the route's slope).
    assert!((c.heading_rad - tracker.frame().heading_rad()).abs() < 2e-2);
    // Pending in the filter, not yet accepted.
    assert!(!report.route_updated);
}

#[test]
fn far_outside_the_envelope_it_returns_normal_to_the_route() {
    let mut buffers = Box::new(Buffers::new());
    let mut tracker = setup(&mut buffers);
    // 7.5 + ~0.9 prior, sigma_max 14.14, threshold 10: 40 m is far out.
    let pose = world(&tracker, 60.0, 40.0, 0.0);
    let r = tracker
        .step(&StepInput {
            nav_reset: false,
            time_s: 0.0,
            pose,
            frame: None,
        })
        .unwrap();
    assert_eq!(r.command.mode, Mode::Return);
    // Heading back towards -y_c, within the route's local slope.
    let cable_heading = tracker.frame().heading_to_cable_rad(r.command.heading_rad);
    assert!(
        (cable_heading + core::f64::consts::FRAC_PI_2).abs() < 0.1,
        "{cable_heading}"
    );
    // Inside again: searching.
    let pose = world(&tracker, 60.0, 8.0, 0.0);
    let r = tracker
        .step(&StepInput {
            nav_reset: false,
            time_s: 10.0,
            pose,
            frame: None,
        })
        .unwrap();
    assert_eq!(r.command.mode, Mode::Search);
}

#[test]
fn a_two_tile_diagonal_bearing_is_mostly_replaced_by_the_route_direction() {
    let mut buffers = Box::new(Buffers::new());
    let mut tracker = setup(&mut buffers);
    let pose = world(&tracker, 40.0, 7.5 + 2.0 * (40.0f64 / 30.0).sin(), 0.0);
    // Two diagonal neighbours: a line about 36 to 54 degrees off the vehicle's heading.
    let tiles = TileGrid::from_tiles(&[(1, 1), (0, 2)]).unwrap();
    let report = tracker
        .step(&StepInput {
            nav_reset: false,
            time_s: 0.0,
            pose,
            frame: Some(FrameResult {
                nav_covariance_m2: None,
                image_time_s: None,
                pose_at_image: pose,
                tiles,
            }),
        })
        .unwrap();
    let c = report.command;
    assert_eq!(c.mode, Mode::Follow);
    let obs = report.observation.unwrap();
    assert!(
        obs.bearing_rad().abs() > 30f64.to_radians(),
        "{}",
        obs.bearing_rad()
    );
    let followed = (c.target.normal_m - c.segment_start.normal_m)
        .atan2(c.target.along_m - c.segment_start.along_m);
    let route_rad = ((2.0 / 30.0) * (40.0f64 / 30.0).cos()).atan();
    // Two diagonal tiles 0.96 m apart (tiles 0.77 x 0.57 m): lambda_1 = 2 (0.48)^2, the
    // centre sd 0.478 / sqrt(3) = 0.276 m, so sigma_o = 0.276 / 0.68 = 0.41 rad against the
    // route's 8 deg = 0.14 rad: weight 0.14^2 / (0.14^2 + 0.41^2) = 0.10.
    let weight = (followed - route_rad) / (obs.bearing_rad() - route_rad);
    assert!(
        (0.05..0.2).contains(&weight),
        "followed {followed}, observed {}",
        obs.bearing_rad()
    );
}

#[test]
fn a_follow_ends_after_the_configured_frames_without_a_line() {
    let mut buffers = Box::new(Buffers::new());
    let mut tracker = setup(&mut buffers);
    let pose = world(&tracker, 40.0, 7.5 + 2.0 * (40.0f64 / 30.0).sin(), 0.0);
    let tiles = TileGrid::from_tiles(&[(0, 1), (1, 1), (2, 1)]).unwrap();
    let frame = |tiles| {
        Some(FrameResult {
            nav_covariance_m2: None,
            image_time_s: None,
            pose_at_image: pose,
            tiles,
        })
    };
    let mut t = 0.0;
    let r = tracker
        .step(&StepInput {
            nav_reset: false,
            time_s: t,
            pose,
            frame: frame(tiles),
        })
        .unwrap();
    assert_eq!(r.command.mode, Mode::Follow);
    let k = tracker.config().follow_miss_frames();
    // The vehicle stays at the segment's start: only the empty frames can end the follow.
    for i in 1..k {
        t += 0.1;
        let r = tracker
            .step(&StepInput {
                nav_reset: false,
                time_s: t,
                pose,
                frame: frame(TileGrid::default()),
            })
            .unwrap();
        assert_eq!(r.command.mode, Mode::Follow, "after {i} empty frames");
    }
    t += 0.1;
    let r = tracker
        .step(&StepInput {
            nav_reset: false,
            time_s: t,
            pose,
            frame: frame(TileGrid::default()),
        })
        .unwrap();
    assert_eq!(r.command.mode, Mode::Search);
}
