//! What the route-frame tracker tests share: polyline cables, a perfect detector (a tile is
//! marked exactly when the cable crosses its footprint), the camera footprint for the
//! inspection figure, and a closed loop with a kinematic vehicle (no noise).

#![allow(dead_code)]

use cable_detect_tiles::{Camera, SurveyDirection, TileGrid};
use cable_frame::{CablePoint, Pose2, RouteFrame, RouteVertex, TrackFrame, wrap_angle_rad};
use cable_graph::RouteBuffers;
use cable_search::{FrameResult, Mode, StepInput, StepReport, Tracker, TrackerSettings};
use nalgebra::{Point2, Vector2};

pub const N: usize = 3;
pub const E: usize = 2048;

/// Route storage for up to 512 nodes; box it, it is large.
pub type Buffers = RouteBuffers<512, 1024>;

pub fn camera() -> Camera {
    Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).unwrap()
}

/// The polyline from `start` through legs of (length, heading from north in degrees).
pub fn polyline(start: Point2<f64>, legs: &[(f64, f64)]) -> Vec<Point2<f64>> {
    let mut points = vec![start];
    for &(length, heading_deg) in legs {
        let h = heading_deg.to_radians();
        let last = *points.last().unwrap();
        points.push(last + length * Vector2::new(h.cos(), h.sin()));
    }
    points
}

/// The polyline's length.
pub fn length_m(points: &[Point2<f64>]) -> f64 {
    points.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}

/// Nodes at about 1.2 m spacing (the paper's), for a route of `length_m`.
pub fn node_count(length_m: f64) -> usize {
    (length_m / 1.2).round() as usize + 1
}

/// The route-frame tracker over `prior` with the paper-trial settings.
pub fn route_tracker<'a>(
    settings: TrackerSettings,
    prior: &[Point2<f64>],
    vertices: &'a mut [RouteVertex],
    buffers: &'a mut Buffers,
) -> Tracker<'a, N, E, RouteFrame<'a>> {
    let mut nodes = vec![CablePoint::default(); node_count(length_m(prior))];
    Tracker::from_route_prior(
        settings.build().unwrap(),
        prior,
        vertices,
        &mut nodes,
        SurveyDirection::Increasing,
        buffers.storage(),
    )
    .unwrap()
}

/// Liang-Barsky: whether the segment `p0 -> p1` meets the box `|x| <= hx, |y| <= hy`.
fn segment_meets_box(p0: Vector2<f64>, p1: Vector2<f64>, hx: f64, hy: f64) -> bool {
    let d = p1 - p0;
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [
        (-d.x, p0.x + hx),
        (d.x, hx - p0.x),
        (-d.y, p0.y + hy),
        (d.y, hy - p0.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// The tiles of the grid whose footprint the cable polyline crosses, seen from `pose`.
pub fn perfect_tiles(pose: &Pose2, cable: &[Point2<f64>]) -> TileGrid<N> {
    let cam = camera();
    let (a, b) = cam.tile_size_m::<N>();
    let (a, b) = (f64::from(a), f64::from(b));
    let body: Vec<Vector2<f64>> = cable
        .iter()
        .map(|p| pose.h_ib().inverse_transform_point(p).coords)
        .collect();
    let mut grid = TileGrid::<N>::empty();
    for row in 0..N {
        for col in 0..N {
            let c = cam.tile_centre::<N>(row, col).unwrap();
            let centre = Vector2::new(f64::from(c.forward_m), f64::from(c.starboard_m));
            let crossed = body
                .windows(2)
                .any(|w| segment_meets_box(w[0] - centre, w[1] - centre, 0.5 * a, 0.5 * b));
            if crossed {
                grid.set(row, col, true).unwrap();
            }
        }
    }
    grid
}

/// Whether the world point `p` lies in the camera footprint of a vehicle at `pose`.
pub fn in_footprint(pose: &Pose2, p: &Point2<f64>) -> bool {
    let cam = camera();
    let (a, b) = cam.tile_size_m::<N>();
    let (a, b) = (f64::from(a), f64::from(b));
    let first = cam.tile_centre::<N>(0, 0).unwrap();
    let half_f = f64::from(first.forward_m).abs() + 0.5 * a;
    let half_s = f64::from(first.starboard_m).abs() + 0.5 * b;
    let q = pose.h_ib().inverse_transform_point(p);
    q.x.abs() <= half_f && q.y.abs() <= half_s
}

/// Points every `spacing_m` along the polyline, with their arc length.
pub fn samples(cable: &[Point2<f64>], spacing_m: f64) -> Vec<(f64, Point2<f64>)> {
    let mut out = Vec::new();
    let mut kp = 0.0;
    for w in cable.windows(2) {
        let leg = w[1] - w[0];
        let len = leg.norm();
        let count = (len / spacing_m).floor() as usize;
        for i in 0..count {
            let s = i as f64 * spacing_m;
            out.push((kp + s, w[0] + leg * (s / len)));
        }
        kp += len;
    }
    out.push((kp, *cable.last().unwrap()));
    out
}

/// For each sample of the cable, whether an image of `images` covered it.
pub fn inspected(cable: &[Point2<f64>], images: &[Pose2]) -> Vec<(f64, bool)> {
    samples(cable, 0.1)
        .into_iter()
        .map(|(kp, p)| (kp, images.iter().any(|pose| in_footprint(pose, &p))))
        .collect()
}

/// The fraction of the samples with arc length in `[from, to]` that were inspected.
pub fn fraction(inspected: &[(f64, bool)], from: f64, to: f64) -> f64 {
    let within: Vec<bool> = inspected
        .iter()
        .filter(|(kp, _)| *kp >= from && *kp <= to)
        .map(|(_, seen)| *seen)
        .collect();
    within.iter().filter(|s| **s).count() as f64 / within.len() as f64
}

/// The closed loop's vehicle and camera.
#[derive(Clone, Copy, Debug)]
pub struct Loop {
    pub speed_mps: f64,
    pub dt_s: f64,
    /// `None`: the heading follows the command at once.
    pub max_turn_rate_rad_s: Option<f64>,
    pub image_period_s: f64,
    pub delay_s: f64,
    pub max_time_s: f64,
}

impl Loop {
    /// The paper's field trial: 0.2 m/s, one image every 4.5 s (the CPU classifier), its
    /// result one period later; turning at up to 20 degrees/s.
    pub fn paper() -> Self {
        Self {
            speed_mps: 0.2,
            dt_s: 0.5,
            max_turn_rate_rad_s: Some(20f64.to_radians()),
            image_period_s: 4.5,
            delay_s: 4.5,
            max_time_s: 10_000.0,
        }
    }

    /// 0.5 m/s, 20 degrees/s, one image a second, its result half a second later.
    pub fn standard() -> Self {
        Self {
            speed_mps: 0.5,
            dt_s: 0.25,
            max_turn_rate_rad_s: Some(20f64.to_radians()),
            image_period_s: 1.0,
            delay_s: 0.5,
            max_time_s: 4000.0,
        }
    }
}

/// What one survey (to Done, or the time limit) gave.
#[derive(Debug, Default)]
pub struct Flight {
    pub done: bool,
    pub time_s: f64,
    pub distance_m: f64,
    pub accepted: usize,
    /// The pose of every image taken.
    pub images: Vec<Pose2>,
    /// The pose and mode of every step.
    pub trajectory: Vec<(Pose2, Mode)>,
}

/// Flies one survey from `start`: an image every period, seen by the perfect detector when
/// `cable` is given (else no frame results at all), until Done or the time limit.
/// `check` sees the tracker, the pose and the report after every step.
pub fn fly<F: TrackFrame>(
    tracker: &mut Tracker<'_, N, E, F>,
    cable: Option<&[Point2<f64>]>,
    start: Pose2,
    config: &Loop,
    check: impl FnMut(&Tracker<'_, N, E, F>, &Pose2, &StepReport),
) -> Flight {
    fly_from(tracker, cable, start, 0.0, config, check)
}

/// As [`fly`], from time `start_s` (a follow-up flies on from where the survey ended).
pub fn fly_from<F: TrackFrame>(
    tracker: &mut Tracker<'_, N, E, F>,
    cable: Option<&[Point2<f64>]>,
    start: Pose2,
    start_s: f64,
    config: &Loop,
    mut check: impl FnMut(&Tracker<'_, N, E, F>, &Pose2, &StepReport),
) -> Flight {
    let mut flight = Flight::default();
    let mut pose = start;
    // Results in flight, oldest first: one arrives `delay_s` after its image.
    let mut pending: std::collections::VecDeque<(f64, FrameResult<N>)> = Default::default();
    let mut next_image = start_s;
    let mut t = start_s;
    while t < start_s + config.max_time_s {
        if let Some(cable) = cable
            && t >= next_image
        {
            flight.images.push(pose);
            pending.push_back((
                t + config.delay_s,
                FrameResult {
                    nav_covariance_m2: None,
                    image_time_s: None,
                    pose_at_image: pose,
                    tiles: perfect_tiles(&pose, cable),
                },
            ));
            next_image += config.image_period_s;
        }
        let frame = match pending.front() {
            Some((arrival, _)) if *arrival <= t => pending.pop_front().map(|(_, r)| r),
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
        check(tracker, &pose, &report);
        let cmd = report.command;
        flight.trajectory.push((pose, cmd.mode));
        if report.filter.is_some_and(|f| f.is_accepted()) {
            flight.accepted += 1;
        }
        if cmd.mode == Mode::Done {
            flight.done = true;
            break;
        }
        let error = wrap_angle_rad(cmd.heading_rad - pose.heading_rad());
        let turn = match config.max_turn_rate_rad_s {
            Some(rate) => error.clamp(-rate * config.dt_s, rate * config.dt_s),
            None => error,
        };
        let heading = wrap_angle_rad(pose.heading_rad() + turn);
        let step = Vector2::new(heading.cos(), heading.sin()) * config.speed_mps * config.dt_s;
        flight.distance_m += step.norm();
        pose = Pose2::try_new(pose.x_m() + step.x, pose.y_m() + step.y, heading).unwrap();
        t += config.dt_s;
    }
    flight.time_s = t;
    flight
}
