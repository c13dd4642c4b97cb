//! One LOS step, one ILOS step, and one zig-zag leg on a 100-node corridor.

use std::hint::black_box;

use cable_detect_tiles::SurveyDirection;
use cable_frame::CablePoint;
use cable_search::{Ilos, IlosConfig, Los, PathSegment, SampledCorridor, ZigZag, ZigZagConfig};
use criterion::{Criterion, criterion_group, criterion_main};

fn guidance(c: &mut Criterion) {
    let segment = PathSegment::try_new(CablePoint::new(0.0, 0.0), CablePoint::new(12.0, 3.0))
        .expect("segment");
    let los = Los::try_new(4.0).expect("los");
    let mut ilos = Ilos::new(IlosConfig::try_new(4.0, 0.05).expect("ilos"));
    let position = CablePoint::new(5.0, 2.5);

    c.bench_function("los_step", |b| {
        b.iter(|| los.steer(black_box(&segment), black_box(position)))
    });
    c.bench_function("ilos_step", |b| {
        b.iter(|| ilos.steer(black_box(&segment), black_box(position), black_box(0.1)))
    });

    // The paper's trial route: 100 nodes over 120 m, a gently curving prior and an
    // envelope growing from sigma_min to sigma_max away from an observation at x_c = 20 m.
    let nodes: Vec<CablePoint> = (0..100)
        .map(|i| {
            let x = 120.0 * f64::from(i) / 99.0;
            CablePoint::new(x, 2.0 * (x / 40.0).sin())
        })
        .collect();
    let sigma: Vec<f64> = nodes
        .iter()
        .map(|p| (3.0 + 0.25 * (p.along_m - 20.0).abs()).min(14.14))
        .collect();
    let corridor = SampledCorridor::try_new(&nodes, &sigma).expect("corridor");
    let planner = ZigZag::new(ZigZagConfig::paper_trial());
    c.bench_function("zigzag_leg_100_nodes", |b| {
        b.iter(|| {
            let mut zz = planner;
            zz.next_leg(
                black_box(&corridor),
                cable_catenary::SigmaLimits::PAPER_TRIAL,
                black_box(CablePoint::new(20.0, 0.5)),
                SurveyDirection::Increasing,
            )
        })
    });
}

criterion_group!(benches, guidance);
criterion_main!(benches);
