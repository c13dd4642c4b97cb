//! On a straight prior, the tracker in the route frame (KP, DCC) and the tracker in the
//! straight cable frame give the same commands up to rounding, step for step, under
//! arbitrary poses and tiles. The two frames differ only in their along origin (the route
//! frame's KP 0 is the first prior point, the cable frame's `x_c = 0` the prior's
//! centroid), so frame-coordinate outputs are compared after that shift.

mod route_common;

use cable_detect_tiles::{SurveyDirection, TileGrid};
use cable_frame::{CableFrame, CablePoint, Pose2, RouteFrame, RouteVertex};
use cable_search::{Command, FrameResult, StepInput, Tracker, TrackerSettings};
use nalgebra::{Point2, Vector2};
use proptest::prelude::*;
use route_common::{Buffers, E, N, camera, node_count};

/// A straight prior: `points` collinear points from `origin` along `heading`, at strictly
/// increasing fractions of `length`.
#[derive(Clone, Debug)]
struct Prior {
    origin: Point2<f64>,
    heading: f64,
    length: f64,
    cuts: Vec<f64>,
}

impl Prior {
    fn axis(&self) -> Vector2<f64> {
        Vector2::new(self.heading.cos(), self.heading.sin())
    }

    fn points(&self) -> Vec<Point2<f64>> {
        let mut fractions = vec![0.0];
        fractions.extend(self.cuts.iter().copied());
        fractions.push(1.0);
        fractions
            .iter()
            .map(|f| self.origin + self.axis() * (f * self.length))
            .collect()
    }

    /// The world pose at `along` m from the first point and `normal` m to starboard.
    fn pose(&self, along: f64, normal: f64, heading: f64) -> Pose2 {
        let t = self.axis();
        let n = Vector2::new(-t.y, t.x);
        let p = self.origin + t * along + n * normal;
        Pose2::try_new(p.x, p.y, heading).unwrap()
    }
}

fn prior_strategy() -> impl Strategy<Value = Prior> {
    (
        -1.0e4f64..1.0e4,
        -1.0e4f64..1.0e4,
        -3.1f64..3.1,
        60.0f64..280.0,
        proptest::collection::btree_set(1u32..99, 0..4),
    )
        .prop_map(|(x, y, heading, length, cuts)| Prior {
            origin: Point2::new(x, y),
            heading,
            length,
            cuts: cuts.into_iter().map(|c| f64::from(c) / 100.0).collect(),
        })
}

/// One step: time increment, pose (along the prior from its first point, across it,
/// heading), and an optional frame taken a little way off with the given tiles.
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
        -10.0f64..1.05,
        -25.0f64..25.0,
        -3.1f64..3.1,
        proptest::option::weighted(
            0.6,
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

fn same_heading(a: f64, b: f64) -> bool {
    let d = (a - b).rem_euclid(core::f64::consts::TAU);
    d.min(core::f64::consts::TAU - d) < 1e-7
}

fn same_point(route: CablePoint, cable: CablePoint, shift: f64) -> bool {
    (route.along_m + shift - cable.along_m).abs() < 1e-6
        && (route.normal_m - cable.normal_m).abs() < 1e-6
}

fn same_command(route: &Command, cable: &Command, shift: f64) -> bool {
    route.mode == cable.mode
        && same_heading(route.heading_rad, cable.heading_rad)
        && same_point(route.segment_start, cable.segment_start, shift)
        && same_point(route.target, cable.target, shift)
        && (route.cross_track_m - cable.cross_track_m).abs() < 1e-6
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(miri) { 1 } else { 32 }))]

    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: many tracker steps per case
    fn straight_priors_give_the_cable_frames_commands(
        prior in prior_strategy(),
        steps in proptest::collection::vec(step_strategy(), 1..60),
    ) {
        let points = prior.points();
        let count = node_count(prior.length);
        let config = TrackerSettings::paper_trial(camera()).build().unwrap();

        let mut vertices = vec![RouteVertex::default(); points.len()];
        let mut route_buffers = Box::new(Buffers::new());
        let mut nodes = vec![CablePoint::default(); count];
        let mut route = Tracker::<N, E, RouteFrame<'_>>::from_route_prior(
            config, &points, &mut vertices, &mut nodes, SurveyDirection::Increasing,
            route_buffers.storage(),
        ).unwrap();

        let mut cable_buffers = Box::new(Buffers::new());
        let mut nodes = vec![CablePoint::default(); count];
        let mut cable = Tracker::<N, E, CableFrame>::from_prior(
            config, &points, &mut nodes, SurveyDirection::Increasing, cable_buffers.storage(),
        ).unwrap();
        // x_c of the first prior point: the cable frame's along origin is the centroid.
        let shift = cable.frame().world_to_cable(&points[0]).along_m;

        let mut t = 0.0;
        for (i, s) in steps.iter().enumerate() {
            t += s.dt;
            let along = s.along * prior.length;
            let pose = prior.pose(along, s.normal, s.heading);
            let frame = s.frame.map(|(da, dn, tiles)| FrameResult {
                nav_covariance_m2: None,
                image_time_s: None,
                pose_at_image: prior.pose(along + da, s.normal + dn, s.heading),
                tiles: TileGrid::from_bools(tiles),
            });
            let input = StepInput { time_s: t, pose, frame , nav_reset: false };
            let r = route.step(&input).unwrap();
            let c = cable.step(&input).unwrap();
            prop_assert!(
                same_command(&r.command, &c.command, shift),
                "step {}: route frame {:?}, cable frame {:?} (shift {})",
                i, r.command, c.command, shift
            );
            prop_assert_eq!(r.route_updated, c.route_updated, "step {}", i);
            prop_assert_eq!(route.mode(), cable.mode());
        }
        // The route maps agree too, node by node.
        for (a, b) in route.route().nodes().zip(cable.route().nodes()) {
            prop_assert!(same_point(a.estimate, b.estimate, shift), "{:?} {:?}", a, b);
            prop_assert!((a.sigma_m - b.sigma_m).abs() < 1e-6);
        }
    }
}
