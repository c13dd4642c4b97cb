//! Closed loop: a kinematic vehicle, a straight cable 7.5 m from the prior, a perfect
//! detector (a tile is marked exactly when the cable crosses its footprint), no noise.

use cable_detect_tiles::{Camera, SurveyDirection, TileGrid};
use cable_frame::{CableFrame, CablePoint, Pose2, SurveyInterval, wrap_angle_rad};
use cable_graph::RouteBuffers;
use cable_search::{FrameResult, Mode, StepInput, Tracker, TrackerSettings};
use nalgebra::{Point2, Vector2};

const N: usize = 3;

fn camera() -> Camera {
    Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).unwrap()
}

/// The tiles of an `N x N` grid whose footprint the cable `y = cable_y` (world east, for
/// `x` in `[x0, x1]`) crosses, seen from `pose`: a tile is crossed when its four corners do
/// not all lie strictly on one side of the line.
fn perfect_tiles(pose: &Pose2, cable_y: f64, x0: f64, x1: f64) -> TileGrid<N> {
    let cam = camera();
    let (a, b) = cam.tile_size_m::<N>();
    let (a, b) = (f64::from(a), f64::from(b));
    let mut grid = TileGrid::<N>::empty();
    for row in 0..N {
        for col in 0..N {
            let c = cam.tile_centre::<N>(row, col).unwrap();
            let (f, s) = (f64::from(c.forward_m), f64::from(c.starboard_m));
            let corners = [(-0.5, -0.5), (-0.5, 0.5), (0.5, -0.5), (0.5, 0.5)]
                .map(|(i, j)| pose.h_ib() * Point2::new(f + i * a, s + j * b));
            let above = corners.iter().filter(|p| p.y > cable_y).count();
            let below = corners.iter().filter(|p| p.y < cable_y).count();
            let within = corners.iter().any(|p| p.x >= x0 && p.x <= x1);
            if within && above < 4 && below < 4 {
                grid.set(row, col, true).unwrap();
            }
        }
    }
    grid
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn finds_follows_and_maps_the_cable_then_finishes() {
    // Cable frame = world (north along x_c); prior at y = 7.5, true cable at y = 0.
    let frame = CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), 0.0).unwrap();
    let prior: Vec<CablePoint> = (0..100)
        .map(|i| CablePoint::new(1.2 * i as f64, 7.5))
        .collect();
    let interval = SurveyInterval::try_new(0.0, 118.8).unwrap();
    let mut buffers = Box::new(RouteBuffers::<100, 512>::new());
    let mut tracker = Tracker::<N, 2048>::try_new(
        TrackerSettings::paper_trial(camera()).build().unwrap(),
        frame,
        interval,
        SurveyDirection::Increasing,
        &prior,
        buffers.storage(),
    )
    .unwrap();

    let (speed, dt, max_turn) = (0.5, 0.5, 20f64.to_radians() * 0.5);
    let (image_period, delay) = (2.0, 1.0);
    let mut pose = Pose2::try_new(0.0, 7.5, 0.0).unwrap();
    let mut pending: Option<(f64, FrameResult<N>)> = None;
    let mut next_image = 0.0;
    let mut modes = std::collections::HashSet::new();
    let mut accepted = 0;
    let mut t = 0.0;
    let mut distance = 0.0;
    while t < 3000.0 {
        if t >= next_image {
            let tiles = perfect_tiles(&pose, 0.0, 0.0, 118.8);
            pending = Some((
                t + delay,
                FrameResult {
                    nav_covariance_m2: None,
                    image_time_s: None,
                    pose_at_image: pose,
                    tiles,
                },
            ));
            next_image += image_period;
        }
        let frame = match pending {
            Some((arrival, result)) if arrival <= t => {
                pending = None;
                Some(result)
            }
            _ => None,
        };
        let report = tracker
            .step(&StepInput {
                nav_reset: false,
                time_s: t,
                pose,
                frame,
            })
            .unwrap();
        let cmd = report.command;
        modes.insert(cmd.mode);
        if report.filter.is_some_and(|f| f.is_accepted()) {
            accepted += 1;
        }
        if cmd.mode == Mode::Done {
            break;
        }
        // Kinematic vehicle: turn towards the command at a limited rate, then advance.
        let error = wrap_angle_rad(cmd.heading_rad - pose.heading_rad());
        let heading = pose.heading_rad() + error.clamp(-max_turn, max_turn);
        let step = Vector2::new(heading.cos(), heading.sin()) * speed * dt;
        distance += speed * dt;
        pose = Pose2::try_new(pose.x_m() + step.x, pose.y_m() + step.y, heading).unwrap();
        t += dt;
    }
    eprintln!("t = {t} s, distance = {distance} m, accepted = {accepted}, modes = {modes:?}");
    assert_eq!(tracker.mode(), Mode::Done, "not done after {t} s");
    assert!(
        modes.contains(&Mode::Search) && modes.contains(&Mode::Follow),
        "{modes:?}"
    );
    assert!(accepted >= 3, "{accepted} accepted observations");
    // The route map moved onto the true cable, all along.
    let worst = tracker
        .route()
        .nodes()
        .map(|n| n.estimate.normal_m.abs())
        .fold(0.0, f64::max);
    assert!(worst < 1.0, "worst node {worst} m from the cable");
    // The envelope narrowed where the cable was followed.
    let narrow = tracker
        .route()
        .nodes()
        .filter(|n| n.sigma_m < 3.0 + 1e-9)
        .count();
    assert!(narrow > 20, "{narrow} nodes at sigma_min");
    // Followed the cable most of the way: the distance is not far above the cable length.
    assert!(distance < 2.0 * 118.8, "{distance} m travelled");

    // Done holds until a follow-up is requested; the follow-up runs back.
    let hold = tracker
        .step(&StepInput {
            nav_reset: false,
            time_s: t + 1.0,
            pose,
            frame: None,
        })
        .unwrap();
    assert_eq!(hold.command.mode, Mode::Done);
    let surveyed: Vec<_> = tracker.route().nodes().collect();
    tracker.start_follow_up().unwrap();
    // `kept_evidence` (on by default): the follow-up continues the first survey's graph, so
    // the prior is not moved onto the estimate (the paper's hand-over would put it 7.5 m
    // over) and the estimate stays where the observations put it.
    for (a, b) in surveyed.iter().zip(tracker.route().nodes()) {
        assert_eq!(a.prior, b.prior);
        assert!((a.estimate.normal_m - b.estimate.normal_m).abs() < 1e-6);
    }
    assert_eq!(tracker.direction(), SurveyDirection::Decreasing);
    assert_eq!(tracker.mode(), Mode::Search);
    let next = tracker
        .step(&StepInput {
            nav_reset: false,
            time_s: t + 2.0,
            pose,
            frame: None,
        })
        .unwrap();
    assert_eq!(next.command.mode, Mode::Search);
    // Heading back, roughly south.
    assert!(
        next.command.heading_rad.cos() < 0.0,
        "{}",
        next.command.heading_rad
    );
}
