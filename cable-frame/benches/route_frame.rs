//! Timing of the route frame's per-observation lookups: world -> (KP, DCC) without and with
//! a KP hint, and the inverse, on routes of 100 and 10,000 alter-course points.

use std::hint::black_box;

use cable_frame::{CablePoint, KpHint, RouteFrame, RouteVertex};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Point2, Vector2};

/// A route of `m` points, 50 m legs alternating 20 degrees to starboard and 15 to port, at
/// UTM-like coordinates.
fn route(m: usize) -> Vec<Point2<f64>> {
    let mut points = vec![Point2::new(5.0e6, 5.0e5)];
    let mut heading = 0.7_f64;
    for i in 1..m {
        heading += if i % 2 == 0 { 0.35 } else { -0.26 };
        let last = points[i - 1];
        points.push(last + 50.0 * Vector2::new(heading.cos(), heading.sin()));
    }
    points
}

fn lookups(c: &mut Criterion) {
    for m in [100, 10_000] {
        let prior = route(m);
        let mut storage = vec![RouteVertex::default(); m];
        let frame = RouteFrame::build(&prior, &mut storage).expect("valid route");
        // A point 3 m off the route two thirds of the way along.
        let kp = 2.0 * frame.length_m() / 3.0;
        let on_route = CablePoint::new(kp, 3.0);
        let point = frame.to_world(&on_route).expect("finite");
        let hint = KpHint::try_new(kp - 2.0, 25.0).expect("finite");

        c.bench_function(&format!("to_route_{m}_points_no_hint"), |b| {
            b.iter(|| black_box(&frame).to_route(black_box(&point), None));
        });
        c.bench_function(&format!("to_route_{m}_points_hint_25_m"), |b| {
            b.iter(|| black_box(&frame).to_route(black_box(&point), Some(black_box(hint))));
        });
        c.bench_function(&format!("to_world_{m}_points"), |b| {
            b.iter(|| black_box(&frame).to_world(black_box(&on_route)));
        });
    }
}

criterion_group!(benches, lookups);
criterion_main!(benches);
