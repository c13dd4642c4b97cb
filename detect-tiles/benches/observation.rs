//! Tiles to observation (3 x 3 and 7 x 7) and the projection into the cable frame.
use cable_detect_tiles::{Camera, Detection, DetectorConfig, SurveyDirection, TileGrid};
use cable_frame::{CableFrame, Pose2};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Point2;
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).unwrap();
    let config3 = DetectorConfig::for_camera::<3>(&camera);
    let grid3 = TileGrid::<3>::from_tiles(&[(0, 0), (0, 1), (1, 1), (2, 2)]).unwrap();
    c.bench_function("detect_3x3", |b| {
        b.iter(|| config3.detect(black_box(&camera), black_box(&grid3)))
    });
    let config7 = DetectorConfig::for_camera::<7>(&camera);
    let tiles7: Vec<(usize, usize)> = (0..7).flat_map(|i| [(i, i), (i, (i + 1).min(6))]).collect();
    let grid7 = TileGrid::<7>::from_tiles(&tiles7).unwrap();
    c.bench_function("detect_7x7", |b| {
        b.iter(|| config7.detect(black_box(&camera), black_box(&grid7)))
    });
    let Detection::Line(obs) = config3.detect(&camera, &grid3) else {
        panic!("bench grid is a line")
    };
    let frame = CableFrame::try_from_origin_heading(Point2::new(100.0, -50.0), 0.7).unwrap();
    let pose = Pose2::try_new(120.0, -40.0, 1.1).unwrap();
    c.bench_function("to_cable_and_waypoint", |b| {
        b.iter(|| {
            let o = black_box(&obs).to_cable(
                black_box(&frame),
                black_box(&pose),
                SurveyDirection::Increasing,
            );
            o.waypoint(black_box(6.0))
        })
    });
}

criterion_group!(group, benches);
criterion_main!(group);
