//! `Tracker::from_prior` is the hand-assembled path (fit, interval, resample, `try_new`) in
//! one call, and `RouteStorageLengths` sizes storage that `RouteStorage` accepts.

use cable_detect_tiles::{Camera, SurveyDirection};
use cable_frame::{CableFrame, CablePoint, Pose2};
use cable_graph::route::{BETWEEN_ZERO, Capacity, UNARY_ZERO};
use cable_graph::{
    FactorSlot, NodeScratch, NodeSlot, ObservationSlot, RouteBuffers, RouteError, RouteSlices,
    RouteStorage,
};
use cable_search::nalgebra::{Matrix2, Point2, Vector2};
use cable_search::{RouteStorageLengths, StepInput, Tracker, TrackerError, TrackerSettings};

fn config() -> cable_search::TrackerConfig {
    let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).unwrap();
    TrackerSettings::paper_trial(camera).build().unwrap()
}

const PRIOR: [Point2<f64>; 4] = [
    Point2::new(10.0, 3.0),
    Point2::new(40.0, 9.0),
    Point2::new(80.0, 4.0),
    Point2::new(130.0, 6.0),
];

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn from_prior_steps_as_the_hand_assembled_tracker() {
    let mut a = Box::new(RouteBuffers::<60, 64>::new());
    let mut nodes = [CablePoint::default(); 60];
    let mut short = Tracker::<3, 2048>::from_prior(
        config(),
        &PRIOR,
        &mut nodes,
        SurveyDirection::Increasing,
        a.storage(),
    )
    .unwrap();

    let frame = CableFrame::fit(&PRIOR).unwrap();
    let interval = frame.prior_interval(&PRIOR).unwrap();
    let prior = frame.resample::<60>(&PRIOR, interval, 60).unwrap();
    let mut b = Box::new(RouteBuffers::<60, 64>::new());
    let mut long = Tracker::<3, 2048>::try_new(
        config(),
        frame,
        interval,
        SurveyDirection::Increasing,
        &prior,
        b.storage(),
    )
    .unwrap();

    assert_eq!(short.interval(), long.interval());
    assert_eq!(short.frame(), long.frame());
    assert_eq!(short.route().nodes().count(), 60);
    for k in 0..50 {
        let input = StepInput::<3> {
            nav_reset: false,
            time_s: 0.1 * f64::from(k),
            pose: Pose2::try_new(10.0 + 0.1 * f64::from(k), 3.0, 0.2).unwrap(),
            frame: None,
        };
        assert_eq!(short.step(&input).unwrap(), long.step(&input).unwrap());
    }
}

#[test]
fn a_bad_prior_or_small_storage_is_refused() {
    let mut buffers = Box::new(RouteBuffers::<20, 16>::new());
    let mut nodes = [CablePoint::default(); 20];
    let err = Tracker::<3, 2048>::from_prior(
        config(),
        &PRIOR[..1],
        &mut nodes,
        SurveyDirection::Increasing,
        buffers.storage(),
    )
    .unwrap_err();
    assert_eq!(err, TrackerError::Frame(cable_frame::Error::TooFewPoints));
    let backwards = [PRIOR[0], PRIOR[2], PRIOR[1], PRIOR[3]];
    let err = Tracker::<3, 2048>::from_prior(
        config(),
        &backwards,
        &mut nodes,
        SurveyDirection::Increasing,
        buffers.storage(),
    )
    .unwrap_err();
    assert!(matches!(err, TrackerError::Frame(_)), "{err:?}");
    let mut more_nodes = [CablePoint::default(); 21];
    let err = Tracker::<3, 2048>::from_prior(
        config(),
        &PRIOR,
        &mut more_nodes,
        SurveyDirection::Increasing,
        buffers.storage(),
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            TrackerError::Route(RouteError::StorageTooSmall {
                what: Capacity::Nodes,
                ..
            })
        ),
        "{err:?}"
    );
}

#[test]
fn the_lengths_fit_and_one_fewer_node_does_not() {
    for (n, obs) in [(2, 0), (7, 3), (1000, 50)] {
        let lengths = RouteStorageLengths::for_route(n, obs);
        let mut nodes = vec![NodeSlot::ZERO; lengths.nodes];
        let mut estimate = vec![Vector2::zeros(); lengths.estimate];
        let mut covariance = vec![Matrix2::zeros(); lengths.covariance];
        let mut between = vec![BETWEEN_ZERO; lengths.between];
        let mut factors = vec![FactorSlot::ZERO; lengths.factors];
        let mut unary = vec![UNARY_ZERO; lengths.unary];
        let mut workspace = vec![NodeScratch::ZERO; lengths.workspace];
        let mut observations = vec![ObservationSlot::ZERO; lengths.observations];
        let storage = RouteStorage::try_new(RouteSlices {
            nodes: &mut nodes,
            estimate: &mut estimate,
            covariance: &mut covariance,
            between: &mut between,
            factors: &mut factors,
            unary: &mut unary,
            workspace: &mut workspace,
            observations: &mut observations,
        })
        .unwrap();
        assert_eq!(storage.node_capacity(), n);
        assert_eq!(storage.factor_capacity(n), 2 * n);
        assert_eq!(storage.observation_capacity(), obs);
        let short = RouteStorage::try_new(RouteSlices {
            nodes: &mut nodes[..n - 1],
            estimate: &mut estimate,
            covariance: &mut covariance,
            between: &mut between,
            factors: &mut factors,
            unary: &mut unary,
            workspace: &mut workspace,
            observations: &mut observations,
        });
        assert!(short.map_or(true, |s| s.node_capacity() < n));
    }
}
