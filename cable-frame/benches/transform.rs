//! Timing of the per-observation transforms and of the once-per-survey fit and resampling.

use std::hint::black_box;

use cable_frame::{BodyOffset, CableFrame, CablePoint, Pose2, SurveyInterval};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Point2;

/// A meandering route of `m` points, 2 m apart, at UTM-like coordinates, heading 0.7 rad.
fn route(m: usize) -> Vec<Point2<f64>> {
    let (s, c) = 0.7_f64.sin_cos();
    (0..m)
        .map(|i| {
            let a = 2.0 * i as f64;
            let n = 1.5 * (0.05 * a).sin();
            Point2::new(5.0e6 + a * c - n * s, 5.0e5 + a * s + n * c)
        })
        .collect()
}

fn transforms(c: &mut Criterion) {
    let prior = route(100);
    let frame = CableFrame::fit(&prior).expect("valid route");
    let point = Point2::new(5.0e6 + 30.0, 5.0e5 + 40.0);
    let pose = Pose2::try_new(5.0e6 + 30.0, 5.0e5 + 40.0, 0.9).expect("finite");
    let offset = BodyOffset::from_range_bearing(3.0, 0.4).expect("valid");

    c.bench_function("world_to_cable", |b| {
        b.iter(|| black_box(&frame).world_to_cable(black_box(&point)));
    });
    c.bench_function("project_detection", |b| {
        b.iter(|| black_box(&frame).project_detection(black_box(&pose), black_box(&offset)));
    });
    c.bench_function("fit_100_points", |b| {
        b.iter(|| CableFrame::fit(black_box(&prior)));
    });
}

fn resampling(c: &mut Criterion) {
    let prior = route(1_000);
    let frame = CableFrame::fit(&prior).expect("valid route");
    let span = frame.prior_interval(&prior).expect("valid route");
    let interval = SurveyInterval::try_new(span.start_m(), span.end_m()).expect("valid");
    for n in [100, 10_000] {
        let mut storage = vec![CablePoint::default(); n];
        c.bench_function(&format!("resample_{n}_nodes_from_1000_points"), |b| {
            b.iter(|| {
                frame
                    .resample_into(black_box(&prior), interval, n, &mut storage)
                    .map(|nodes| nodes.len())
            });
        });
    }
}

criterion_group!(benches, transforms, resampling);
criterion_main!(benches);
