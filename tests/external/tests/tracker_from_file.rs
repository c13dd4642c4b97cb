//! A new user's first program: read the tracker's configuration from the TOML file this
//! project ships, build a tracker from a prior route and survey a cable with it.

use cable_detect_tiles::{SurveyDirection, TileGrid};
use cable_frame::{BodyOffset, CablePoint, Pose2};
use cable_graph::RouteBuffers;
use cable_search::nalgebra::Point2;
use cable_search::{
    Field, FrameResult, Mode, StepInput, Tracker, TrackerConfig, TrackerError, TrackerSettings,
};

const FILE: &str = include_str!("../tracker.toml");

#[test]
fn the_shipped_file_builds_a_tracker_that_finds_the_cable() {
    let config: TrackerConfig = toml::from_str(FILE).expect("the shipped configuration");
    let camera = config.camera();
    assert_eq!(*config.settings(), TrackerSettings::paper_trial(camera));

    // A prior 7.5 m east of a cable along east = 0, surveyed northwards.
    let prior = [Point2::new(0.0, 7.5), Point2::new(118.8, 7.5)];
    let mut buffers = Box::new(RouteBuffers::<100, 256>::new());
    let mut nodes = [CablePoint::default(); 100];
    let mut tracker = Tracker::<3, 2048>::from_prior(
        config,
        &prior,
        &mut nodes,
        SurveyDirection::Increasing,
        buffers.storage(),
    )
    .expect("a tracker");
    assert_eq!(tracker.mode(), Mode::Search);

    let half_tile_m = f64::from(camera.tile_size_m::<3>().1) / 2.0;
    let mut pose = Pose2::try_new(-2.0, 7.5, 0.0).unwrap();
    let mut followed = 0;
    let mut step = 0;
    while tracker.mode() != Mode::Done && step < 10_000 {
        let mut tiles = TileGrid::<3>::empty();
        for (row, col) in (0..3).flat_map(|r| (0..3).map(move |c| (r, c))) {
            let centre = camera.tile_centre::<3>(row, col).unwrap();
            let offset =
                BodyOffset::try_new(centre.forward_m.into(), centre.starboard_m.into()).unwrap();
            let seen = pose.body_to_world(&offset).y.abs() < half_tile_m;
            tiles.set(row, col, seen).unwrap();
        }
        let frame = (step % 5 == 0).then_some(FrameResult::new(pose, tiles));
        let report = tracker
            .step(&StepInput::new(0.1 * f64::from(step), pose, frame))
            .expect("a step");
        followed += u32::from(report.command.mode == Mode::Follow);
        let h = report.command.heading_rad;
        pose = Pose2::try_new(pose.x_m() + 0.1 * h.cos(), pose.y_m() + 0.1 * h.sin(), h).unwrap();
        step += 1;
    }
    assert_eq!(
        tracker.mode(),
        Mode::Done,
        "the survey ends within {step} steps"
    );
    assert!(followed > 0, "the vehicle followed the cable");
    let mid_m = tracker
        .route()
        .lateral_m(0.0)
        .expect("the route at mid-route");
    let cable_m = -prior[0].y; // where the cable lies, relative to the prior
    println!(
        "external check: {} after {step} steps, {followed} following, {} observations accepted, \
         route at mid-route {mid_m:.2} m off the prior (the cable is at {cable_m:.2} m)",
        tracker.mode(),
        tracker.route().accepted_count()
    );
    // The route map moved from the prior onto the cable, within a metre.
    assert!((mid_m - cable_m).abs() < 1.0, "{mid_m}");
}

#[test]
fn a_bad_value_in_the_file_is_refused_with_the_librarys_error() {
    let bad = FILE.replace("waypoint_distance_m = 12.0", "waypoint_distance_m = -12.0");
    assert_ne!(bad, FILE);
    let message = toml::from_str::<TrackerConfig>(&bad)
        .unwrap_err()
        .to_string();
    let expected = TrackerError::InvalidConfig(Field::WaypointDistance).to_string();
    assert!(message.contains(&expected), "{message}");

    let bad = FILE.replace("altitude_m = 2.0", "altitude_m = 0.0");
    assert_ne!(bad, FILE);
    let message = toml::from_str::<TrackerConfig>(&bad)
        .unwrap_err()
        .to_string();
    let expected = cable_detect_tiles::Camera::try_new(1.0, 1.0, 0.0)
        .unwrap_err()
        .to_string();
    assert!(message.contains(&expected), "{message}");

    let typo = FILE.replace("lookahead_m", "look_ahead_m");
    assert!(toml::from_str::<TrackerConfig>(&typo).is_err());
}
