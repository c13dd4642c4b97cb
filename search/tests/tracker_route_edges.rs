//! `Tracker::from_route_prior` and the route-frame tracker's step on bad input: every
//! refusal is an error value, the caller's storage and the tracker are left as they were.

mod route_common;

use cable_detect_tiles::{SurveyDirection, TileGrid};
use cable_frame::{CablePoint, Pose2, RouteFrame, RouteVertex};
use cable_graph::{RouteBuffers, RouteError};
use cable_search::{FrameResult, StepInput, Tracker, TrackerError, TrackerSettings};
use nalgebra::Point2;
use route_common::{Buffers, E, N, camera, polyline};

fn l_prior() -> Vec<Point2<f64>> {
    polyline(Point2::new(500.0, -200.0), &[(60.0, 30.0), (60.0, 120.0)])
}

fn build<'a>(
    prior: &[Point2<f64>],
    vertices: &'a mut [RouteVertex],
    nodes: usize,
    buffers: &'a mut Buffers,
) -> Result<Tracker<'a, N, E, RouteFrame<'a>>, TrackerError> {
    let mut nodes = vec![CablePoint::default(); nodes];
    Tracker::from_route_prior(
        TrackerSettings::paper_trial(camera()).build().unwrap(),
        prior,
        vertices,
        &mut nodes,
        SurveyDirection::Increasing,
        buffers.storage(),
    )
}

fn frame_error(e: cable_frame::Error) -> TrackerError {
    TrackerError::Frame(e)
}

#[test]
fn a_route_vertex_takes_72_bytes() {
    // The figure the constructor's docs give for sizing `vertices`.
    assert_eq!(core::mem::size_of::<RouteVertex>(), 72);
}

#[test]
fn too_small_vertex_storage_is_refused_and_left_untouched() {
    let prior = l_prior();
    let mut vertices = [RouteVertex::default(); 2];
    let mut buffers = Box::new(Buffers::new());
    let err = build(&prior, &mut vertices, 101, &mut buffers).unwrap_err();
    assert_eq!(
        err,
        frame_error(cable_frame::Error::CapacityExceeded {
            requested: 3,
            capacity: 2
        })
    );
    assert_eq!(vertices, [RouteVertex::default(); 2]);
}

#[test]
#[cfg_attr(miri, ignore)] // builds trackers: over 3 ms natively
fn degenerate_priors_are_refused() {
    let p = Point2::new(3.0, 4.0);
    let cases: [(Vec<Point2<f64>>, cable_frame::Error); 5] = [
        (vec![], cable_frame::Error::TooFewPoints),
        (vec![p], cable_frame::Error::TooFewPoints),
        (vec![p, p, p], cable_frame::Error::CoincidentPoints),
        (
            vec![p, Point2::new(f64::NAN, 0.0)],
            cable_frame::Error::NonFinite,
        ),
        // Straight back on itself at the second point.
        (
            vec![p, Point2::new(13.0, 4.0), Point2::new(3.0, 4.0)],
            cable_frame::Error::Reversal { index: 1 },
        ),
    ];
    for (prior, expected) in cases {
        let mut vertices = [RouteVertex::default(); 4];
        let mut buffers = Box::new(Buffers::new());
        let err = build(&prior, &mut vertices, 50, &mut buffers).unwrap_err();
        assert_eq!(err, frame_error(expected), "{prior:?}");
        assert_eq!(vertices, [RouteVertex::default(); 4]);
    }
    // Too few nodes, and more nodes than the route storage holds.
    let prior = l_prior();
    let mut vertices = [RouteVertex::default(); 3];
    let mut buffers = Box::new(Buffers::new());
    let err = build(&prior, &mut vertices, 1, &mut buffers).unwrap_err();
    assert_eq!(err, frame_error(cable_frame::Error::TooFewNodes));
    let mut vertices = [RouteVertex::default(); 3];
    let mut small = Box::new(RouteBuffers::<8, 8>::new());
    let mut nodes = vec![CablePoint::default(); 9];
    let err = Tracker::<N, E, RouteFrame<'_>>::from_route_prior(
        TrackerSettings::paper_trial(camera()).build().unwrap(),
        &prior,
        &mut vertices,
        &mut nodes,
        SurveyDirection::Increasing,
        small.storage(),
    )
    .unwrap_err();
    assert!(
        matches!(err, TrackerError::Route(RouteError::StorageTooSmall { .. })),
        "{err:?}"
    );
}

#[test]
#[cfg_attr(miri, ignore)] // builds trackers: over 3 ms natively
fn a_route_that_doubles_back_points_from_the_straight_frame_to_the_route_frame() {
    // Two alter courses to the same side: the straight frame cannot hold it.
    let prior = polyline(
        Point2::new(0.0, 0.0),
        &[(100.0, 0.0), (30.0, 90.0), (100.0, 180.0)],
    );
    let mut buffers = Box::new(Buffers::new());
    let mut nodes = vec![CablePoint::default(); 100];
    let err = Tracker::<N, E>::from_prior(
        TrackerSettings::paper_trial(camera()).build().unwrap(),
        &prior,
        &mut nodes,
        SurveyDirection::Increasing,
        buffers.storage(),
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            TrackerError::Frame(cable_frame::Error::DoublesBack { .. })
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("route frame"), "{err}");
    // The route frame takes it.
    let mut vertices = [RouteVertex::default(); 4];
    let mut buffers = Box::new(Buffers::new());
    assert!(build(&prior, &mut vertices, 193, &mut buffers).is_ok());
}

#[test]
#[cfg_attr(miri, ignore)] // builds trackers: over 3 ms natively
fn bad_steps_are_refused_and_leave_the_tracker_intact() {
    let prior = l_prior();
    let (mut va, mut vb) = ([RouteVertex::default(); 3], [RouteVertex::default(); 3]);
    let (mut ba, mut bb) = (Box::new(Buffers::new()), Box::new(Buffers::new()));
    let mut hit = build(&prior, &mut va, 101, &mut ba).unwrap();
    let mut twin = build(&prior, &mut vb, 101, &mut bb).unwrap();
    let line = TileGrid::<N>::from_tiles(&[(0, 1), (1, 1), (2, 1)]).unwrap();
    let on_route = |t: f64, along: f64| {
        let p = prior[0] + (prior[1] - prior[0]) * (along / 60.0);
        let pose = Pose2::try_new(p.x, p.y, 30f64.to_radians()).unwrap();
        StepInput {
            nav_reset: false,
            time_s: t,
            pose,
            frame: Some(FrameResult {
                nav_covariance_m2: None,
                image_time_s: None,
                pose_at_image: pose,
                tiles: line,
            }),
        }
    };
    let far = |t: f64| StepInput::<N> {
        nav_reset: false,
        time_s: t,
        pose: Pose2::try_new(1.0e9, -3.0e9, 0.0).unwrap(),
        frame: None,
    };
    let far_image = |t: f64| StepInput {
        nav_reset: false,
        frame: Some(FrameResult {
            nav_covariance_m2: None,
            image_time_s: None,
            pose_at_image: Pose2::try_new(f64::MAX, f64::MAX, 0.0).unwrap(),
            tiles: line,
        }),
        ..on_route(t, 10.0)
    };
    for k in 0..40 {
        let t = f64::from(k);
        let input = on_route(t, 5.0 + 0.9 * t);
        // Before each good step the hit tracker gets refused input: a pose far off the
        // route, an image taken at a pose that overflows, a time from before.
        match k % 3 {
            0 => assert_eq!(hit.step(&far(t)).unwrap_err(), TrackerError::OutOfRange),
            1 => assert_eq!(
                hit.step(&far_image(t)).unwrap_err(),
                TrackerError::NonFinite
            ),
            _ if k > 0 => assert_eq!(
                hit.step(&on_route(t - 1.5, 0.0)).unwrap_err(),
                TrackerError::TimeReversed
            ),
            _ => {}
        }
        assert_eq!(
            hit.step(&input).unwrap(),
            twin.step(&input).unwrap(),
            "step {k}"
        );
        assert_eq!(hit.mode(), twin.mode());
    }
    assert!(hit.route().accepted_count() >= 3);
}
