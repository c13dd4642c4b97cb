//! `solve` and `marginal_covariances` allocate nothing: a counting global allocator (per
//! thread, so the test harness's own threads do not interfere), with a positive control.

use cable_graph::bench_problem::{self, Variant};
use cable_graph::{
    Between, ChainProblem, NodeScratch, Solver, SolverConfig, Unary, Workspace,
    marginal_covariances,
};
use cable_graph_alloc_counter::{Counting, allocations_during};
use nalgebra::{Matrix2, Vector2};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn positive_control_counts_allocations() {
    let n = allocations_during(|| {
        let v: Vec<u64> = std::hint::black_box(vec![1, 2, 3]);
        std::hint::black_box(&v);
    });
    assert!(n >= 1);
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn solve_and_marginals_do_not_allocate_for_10_000_nodes() {
    let n = 10_000;
    for variant in [Variant::Linear, Variant::Robust] {
        // All storage is allocated before counting starts.
        let mut x0 = vec![Vector2::zeros(); n];
        let mut between = vec![Between::isotropic(Vector2::zeros(), 1.0); n - 1];
        let mut unary =
            vec![Unary::isotropic(0, Vector2::zeros(), 1.0); bench_problem::unary_len(n)];
        let mut storage = vec![NodeScratch::ZERO; n];
        let mut covariance = vec![Matrix2::zeros(); n];
        let mut nodes = vec![Vector2::zeros(); n];
        let mut report = None;
        let count = allocations_during(|| {
            bench_problem::build(variant, &mut x0, &mut between, &mut unary).unwrap();
            let problem = ChainProblem::try_new(n, &between, &unary).unwrap();
            let solver = Solver::try_new(SolverConfig::default()).unwrap();
            nodes.copy_from_slice(&x0);
            let mut workspace = Workspace::new(&mut storage);
            report = Some(solver.solve(&problem, &mut nodes, &mut workspace).unwrap());
            marginal_covariances(&problem, &nodes, &mut workspace, &mut covariance).unwrap();
        });
        assert_eq!(count, 0, "{variant:?} allocated");
        let report = report.unwrap();
        assert!(report.termination.is_converged(), "{report:?}");
        assert!(covariance.iter().all(|c| c.m11 > 0.0));
    }
}
