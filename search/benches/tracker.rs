//! One tracker step without a re-solve (following a segment, no frame) and with one (a frame
//! whose observation continues an accepted run), on 100-node and 10,000-node routes.

use std::hint::black_box;
use std::time::{Duration, Instant};

use cable_detect_tiles::{Camera, SurveyDirection, TileGrid};
use cable_frame::{CableFrame, CablePoint, Pose2, SurveyInterval};
use cable_graph::route::{BETWEEN_ZERO, UNARY_ZERO};
use cable_graph::{
    Between, FactorSlot, NodeScratch, NodeSlot, ObservationSlot, RouteSlices, RouteStorage, Unary,
};
use cable_search::{FrameResult, Mode, StepInput, Tracker, TrackerSettings};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Matrix2, Point2, Vector2};

struct Host {
    nodes: Vec<NodeSlot>,
    estimate: Vec<Vector2<f64>>,
    covariance: Vec<Matrix2<f64>>,
    between: Vec<Between>,
    factors: Vec<FactorSlot>,
    unary: Vec<Unary>,
    workspace: Vec<NodeScratch>,
    observations: Vec<ObservationSlot>,
}

impl Host {
    fn new(n: usize) -> Self {
        Self {
            nodes: vec![NodeSlot::ZERO; n],
            estimate: vec![Vector2::zeros(); n],
            covariance: vec![Matrix2::zeros(); n],
            between: vec![BETWEEN_ZERO; n],
            factors: vec![FactorSlot::ZERO; n],
            unary: vec![UNARY_ZERO; 2 * n],
            workspace: vec![NodeScratch::ZERO; n],
            observations: vec![ObservationSlot::ZERO; 1024],
        }
    }

    fn storage(&mut self) -> RouteStorage<'_> {
        RouteStorage::try_new(RouteSlices {
            nodes: &mut self.nodes,
            estimate: &mut self.estimate,
            covariance: &mut self.covariance,
            between: &mut self.between,
            factors: &mut self.factors,
            unary: &mut self.unary,
            workspace: &mut self.workspace,
            observations: &mut self.observations,
        })
        .expect("storage")
    }
}

const N: usize = 3;
const E: usize = 2048;

fn tracker<'a>(n: usize, host: &'a mut Host) -> (Tracker<'a, N, E>, Pose2) {
    let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).expect("camera");
    let frame = CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), 0.0).expect("frame");
    let prior: Vec<CablePoint> = (0..n)
        .map(|i| CablePoint::new(1.2 * i as f64, 7.5))
        .collect();
    let last = 1.2 * (n - 1) as f64;
    let tracker = Tracker::try_new(
        TrackerSettings::paper_trial(camera).build().unwrap(),
        frame,
        SurveyInterval::try_new(0.0, last).expect("interval"),
        SurveyDirection::Increasing,
        &prior,
        host.storage(),
    )
    .expect("tracker");
    // Over the (prior) route, a third of the way along, heading along it.
    let pose = Pose2::try_new(last / 3.0, 7.5, 0.0).expect("pose");
    (tracker, pose)
}

/// A cable straight ahead in the image: the middle column.
fn line() -> TileGrid<N> {
    TileGrid::from_tiles(&[(0, 1), (1, 1), (2, 1)]).expect("tiles")
}

fn input(t: f64, pose: Pose2, seen: bool) -> StepInput<N> {
    StepInput {
        nav_reset: false,
        time_s: t,
        pose,
        frame: seen.then_some(FrameResult {
            nav_covariance_m2: None,
            image_time_s: None,
            pose_at_image: pose,
            tiles: line(),
        }),
    }
}

fn bench(c: &mut Criterion) {
    for n in [100, 10_000] {
        let mut host = Host::new(n);
        {
            let (mut tracker, pose) = tracker(n, &mut host);
            // One detection: Follow, on a segment the vehicle stays on.
            tracker.step(&input(0.0, pose, true)).expect("step");
            assert_eq!(tracker.mode(), Mode::Follow);
            c.bench_function(&format!("tracker_step_follow_{n}_nodes"), |b| {
                b.iter(|| tracker.step(black_box(&input(1.0, pose, false))))
            });
        }
        c.bench_function(&format!("tracker_step_resolve_{n}_nodes"), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let (mut tracker, pose) = tracker(n, &mut host);
                    // NewRun, Pending, Accepted: the run is accepted.
                    for t in 0..3 {
                        tracker
                            .step(&input(f64::from(t), pose, true))
                            .expect("step");
                    }
                    let next = input(3.0, pose, true);
                    let start = Instant::now();
                    let report = tracker.step(black_box(&next)).expect("step");
                    total += start.elapsed();
                    assert!(report.route_updated);
                }
                total
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
