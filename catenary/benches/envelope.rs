//! Building an envelope and looking sigma up.

use cable_catenary::{CableParams, Envelope, SigmaLimits};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn build(c: &mut Criterion) {
    c.bench_function(
        "envelope build, paper cable, 0.1 m step (1286 nodes)",
        |b| {
            b.iter(|| {
                Envelope::<2048>::try_new(
                    black_box(CableParams::PAPER_TRIAL),
                    SigmaLimits::PAPER_TRIAL,
                    black_box(0.1),
                )
            })
        },
    );
    c.bench_function("envelope build, paper cable, 0.5 m step (258 nodes)", |b| {
        b.iter(|| {
            Envelope::<512>::try_new(
                black_box(CableParams::PAPER_TRIAL),
                SigmaLimits::PAPER_TRIAL,
                black_box(0.5),
            )
        })
    });
}

fn lookup(c: &mut Criterion) {
    let envelope =
        Envelope::<2048>::try_new(CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.1)
            .unwrap_or_else(|e| panic!("{e}"));
    let mut d = 0.0;
    c.bench_function("sigma(d) lookup", |b| {
        b.iter(|| {
            d = (d + 7.31) % 150.0;
            envelope.sigma_m(black_box(d))
        })
    });
    c.bench_function("segment allowance lookup", |b| {
        b.iter(|| {
            d = (d + 7.31) % 150.0;
            envelope.segment_allowance_m(black_box(d), 1.2)
        })
    });
}

criterion_group!(benches, build, lookup);
criterion_main!(benches);
