//! Criterion benches of the standard chain problem (defined in `cable_graph::bench_problem`), linear
//! and robust, unbent and bent (a bend factor on every interior node), n = 100 … 100,000. Graph building is outside the timed region; each iteration
//! resets x = x0 (a copy, timed but small next to a solve) and solves.
//!
//! Sample counts and measurement times are kept small for large n: the machines are 2-core
//! and shared. `cargo bench -p cable-graph -- --warm-up-time 1 --measurement-time 2` is a
//! reasonable quick run.

use std::time::Duration;

use cable_graph::bench_problem::{self, Variant};
use cable_graph::{
    Bend, BendScratch, Between, ChainProblem, NodeScratch, Solver, SolverConfig, Unary, Workspace,
};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::Vector2;

fn chain(c: &mut Criterion) {
    let solver = Solver::try_new(SolverConfig::default()).unwrap();
    for (variant, bent) in [
        (Variant::Linear, false),
        (Variant::Robust, false),
        (Variant::Linear, true),
        (Variant::Robust, true),
    ] {
        let name = format!(
            "chain_{}{}",
            variant.name(),
            if bent { "_bent" } else { "" }
        );
        let mut group = c.benchmark_group(name);
        for n in [100usize, 1_000, 10_000, 100_000] {
            let mut x0 = vec![Vector2::zeros(); n];
            let mut between = vec![Between::isotropic(Vector2::zeros(), 1.0); n - 1];
            let mut unary =
                vec![Unary::isotropic(0, Vector2::zeros(), 1.0); bench_problem::unary_len(n)];
            bench_problem::build(variant, &mut x0, &mut between, &mut unary).unwrap();
            let mut bend = Vec::new();
            if bent {
                bend = vec![Bend::isotropic(Vector2::zeros(), 1.0); bench_problem::bend_len(n)];
                bench_problem::build_bend(&x0, &mut bend).unwrap();
            }
            let problem = ChainProblem::try_new_bent(n, &between, &bend, &unary).unwrap();
            let mut storage = vec![NodeScratch::ZERO; n];
            let mut bend_storage = vec![BendScratch::ZERO; if bent { n } else { 0 }];
            let mut nodes = x0.clone();
            if n >= 10_000 {
                group.sample_size(10);
                group.measurement_time(Duration::from_secs(2));
            } else {
                group.sample_size(30);
                group.measurement_time(Duration::from_secs(1));
            }
            group.warm_up_time(Duration::from_millis(500));
            group.throughput(Throughput::Elements(n as u64));
            group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
                b.iter(|| {
                    nodes.copy_from_slice(&x0);
                    let mut ws = Workspace::with_bend(&mut storage, &mut bend_storage);
                    solver.solve(&problem, &mut nodes, &mut ws).unwrap()
                })
            });
        }
        group.finish();
    }
}

criterion_group!(benches, chain);
criterion_main!(benches);
