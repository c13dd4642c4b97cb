//! The O(n) solver and marginals against an independent dense computation.

mod common;

use cable_graph::bench_problem::Variant;
use cable_graph::{
    BendScratch, Criterion, Method, NodeScratch, RobustHessian, SolverConfig, Termination,
    Workspace, marginal_covariances,
};
use common::{
    Chain, bench_chain, bent_chain, chain, dense, dense_linear_solution, diagonalised, max_diff,
};
use nalgebra::{Matrix2, Vector2};
use proptest::prelude::*;

fn scale_of(chain: &Chain) -> f64 {
    chain
        .nodes
        .iter()
        .chain(chain.unary.iter().map(|u| &u.target))
        .map(|v| v.abs().max())
        .fold(1.0, f64::max)
}

fn dense_marginals(chain: &Chain, x: &[Vector2<f64>]) -> Vec<Matrix2<f64>> {
    let (_, _, h) = dense(chain, x);
    let inv = h.try_inverse().unwrap();
    (0..x.len())
        .map(|i| inv.fixed_view::<2, 2>(2 * i, 2 * i).into_owned())
        .collect()
}

fn marginals(chain: &Chain, x: &[Vector2<f64>]) -> Vec<Matrix2<f64>> {
    let mut storage = vec![NodeScratch::ZERO; x.len()];
    let mut bend = vec![BendScratch::ZERO; x.len()];
    let mut out = vec![Matrix2::zeros(); x.len()];
    marginal_covariances(
        &chain.problem(),
        x,
        &mut Workspace::with_bend(&mut storage, &mut bend),
        &mut out,
    )
    .unwrap();
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(miri) { 1 } else { 256 }))]

    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn linear_solution_equals_dense_solution(chain in chain(12, false)) {
        let (x, report) = chain.solve(SolverConfig::default());
        let reference = dense_linear_solution(&chain);
        let tol = 1e-9 * scale_of(&chain);
        prop_assert!(max_diff(&x, &reference) < tol, "diff {}", max_diff(&x, &reference));
        prop_assert!(report.termination.is_converged(), "{report:?}");
        prop_assert!(report.iterations <= 2, "{report:?}");
        let (cost, _, _) = dense(&chain, &x);
        prop_assert!((cost - report.final_cost).abs() <= 1e-9 * cost.max(1.0));
    }

    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn gauss_newton_equals_dense_solution(chain in chain(12, false)) {
        let config = SolverConfig { method: Method::GaussNewton, ..SolverConfig::default() };
        let (x, _) = chain.solve(config);
        let reference = dense_linear_solution(&chain);
        prop_assert!(max_diff(&x, &reference) < 1e-9 * scale_of(&chain));
    }

    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn marginals_equal_dense_inverse(chain in chain(12, true)) {
        let (x, _) = chain.solve(SolverConfig::default());
        let reference = dense_marginals(&chain, &x);
        let fast = marginals(&chain, &x);
        for (i, (a, b)) in fast.iter().zip(&reference).enumerate() {
            let tol = 1e-9 * b.abs().max().max(1e-3);
            prop_assert!((a - b).abs().max() < tol, "node {i}: {a} vs {b}");
            prop_assert_eq!(a.m12, a.m21);
        }
    }

    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn robust_solution_has_zero_gradient(chain in chain(10, true)) {
        for hessian in [RobustHessian::Newton, RobustHessian::Irls] {
            let config = SolverConfig {
                robust_hessian: hessian,
                max_iterations: 500,
                ..SolverConfig::default()
            };
            let (x, report) = chain.solve(config);
            // IRLS converges only linearly: on a badly conditioned chain it can still be
            // creeping at the iteration limit with a gradient of ~1e-8 (found by proptest);
            // Newton must converge, and both must be at a stationary point (checked below).
            let creeping = matches!(hessian, RobustHessian::Irls)
                && report.termination == Termination::IterationLimit
                && report.max_gradient < 1e-6;
            prop_assert!(report.termination.is_converged() || creeping, "{report:?}");
            let (cost, g, _) = dense(&chain, &x);
            prop_assert!((cost - report.final_cost).abs() <= 1e-9 * cost.max(1.0));
            if report.termination == Termination::Converged(Criterion::Gradient) {
                prop_assert!(g.amax() < 1e-8, "gradient {}", g.amax());
            } else {
                // Converged on step size: the gradient is small relative to the curvature.
                prop_assert!(g.amax() < 1e-6, "gradient {} ({report:?})", g.amax());
            }
            // Central finite differences of the independent dense cost agree.
            let h = 1e-6;
            for i in 0..x.len() {
                for axis in 0..2 {
                    let mut plus = x.clone();
                    let mut minus = x.clone();
                    plus[i][axis] += h;
                    minus[i][axis] -= h;
                    let fd = (dense(&chain, &plus).0 - dense(&chain, &minus).0) / (2.0 * h);
                    prop_assert!(fd.abs() < 1e-5 * cost.max(1.0), "fd gradient {fd} at {i},{axis}");
                }
            }
        }
    }
}

/// A robust solve of `chain` with `hessian` is at a stationary point of the dense cost, with
/// the dense cost in its report (the checks of `robust_solution_has_zero_gradient`).
fn check_stationary(
    chain: &Chain,
    hessian: RobustHessian,
    decoupled: bool,
) -> Result<(), TestCaseError> {
    let config = SolverConfig {
        robust_hessian: hessian,
        max_iterations: 500,
        ..SolverConfig::default()
    };
    let (x, report) = chain.solve_with(config, decoupled);
    let creeping = matches!(hessian, RobustHessian::Irls)
        && report.termination == Termination::IterationLimit
        && report.max_gradient < 1e-6;
    prop_assert!(report.termination.is_converged() || creeping, "{report:?}");
    let (cost, g, _) = dense(chain, &x);
    prop_assert!((cost - report.final_cost).abs() <= 1e-9 * cost.max(1.0));
    if report.termination == Termination::Converged(Criterion::Gradient) {
        prop_assert!(g.amax() < 1e-8, "gradient {}", g.amax());
    } else {
        prop_assert!(g.amax() < 1e-6, "gradient {} ({report:?})", g.amax());
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(miri) { 1 } else { 256 }))]

    /// Bend factors: the pentadiagonal elimination (general 2×2 blocks, and the decoupled
    /// lanes of the diagonalised chain) against the dense solve.
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn bent_linear_solution_equals_dense_solution(chain in bent_chain(12, false)) {
        for (chain, decoupled) in [(chain.clone(), false), (diagonalised(chain), true)] {
            let (x, report) = chain.solve_with(SolverConfig::default(), decoupled);
            let reference = dense_linear_solution(&chain);
            let tol = 1e-9 * scale_of(&chain);
            prop_assert!(max_diff(&x, &reference) < tol, "diff {}", max_diff(&x, &reference));
            prop_assert!(report.termination.is_converged(), "{report:?}");
            prop_assert!(report.iterations <= 2, "{report:?}");
            let (cost, _, _) = dense(&chain, &x);
            prop_assert!((cost - report.final_cost).abs() <= 1e-9 * cost.max(1.0));
        }
    }

    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn bent_marginals_equal_dense_inverse(chain in bent_chain(12, true)) {
        for chain in [chain.clone(), diagonalised(chain)] {
            let (x, _) = chain.solve(SolverConfig::default());
            let reference = dense_marginals(&chain, &x);
            let fast = marginals(&chain, &x);
            for (i, (a, b)) in fast.iter().zip(&reference).enumerate() {
                let tol = 1e-9 * b.abs().max().max(1e-3);
                prop_assert!((a - b).abs().max() < tol, "node {i}: {a} vs {b}");
                prop_assert_eq!(a.m12, a.m21);
            }
        }
    }

    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn bent_robust_solution_has_zero_gradient(chain in bent_chain(10, true)) {
        for hessian in [RobustHessian::Newton, RobustHessian::Irls] {
            check_stationary(&chain, hessian, false)?;
            check_stationary(&diagonalised(chain.clone()), hessian, true)?;
        }
    }
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn bench_linear_matches_dense_at_n_100() {
    let chain = bench_chain(100, Variant::Linear);
    let (x, report) = chain.solve(SolverConfig::default());
    let reference = dense_linear_solution(&chain);
    assert!(max_diff(&x, &reference) < 1e-9);
    assert_eq!(report.iterations, 1);
    assert_eq!(
        report.termination,
        Termination::Converged(Criterion::Gradient)
    );
    let (cost, g, _) = dense(&chain, &x);
    assert!(g.amax() < 1e-9);
    assert!((cost - report.final_cost).abs() < 1e-10 * cost);
    let m = marginals(&chain, &x);
    let reference = dense_marginals(&chain, &x);
    for (a, b) in m.iter().zip(&reference) {
        assert!((a - b).abs().max() < 1e-10 * b.abs().max());
    }
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn bench_robust_converges_fast_and_rejects_outliers() {
    for n in [100, 1000] {
        let chain = bench_chain(n, Variant::Robust);
        let (x, report) = chain.solve(SolverConfig::default());
        assert_eq!(
            report.termination,
            Termination::Converged(Criterion::Gradient)
        );
        assert!(report.iterations <= 5, "{report:?}");
        assert_eq!(report.lambda, 0.0);
        let (_, g, _) = dense(&chain, &x);
        assert!(g.amax() < 1e-9, "gradient {}", g.amax());
        // Cauchy's influence redescends: the 27.5 m outlier observation on node 50 (j = 5)
        // pulls the route less than the 7.5 m inliers on nodes 40 and 60 do. (With c = 1 on a
        // 3 m sigma, even the inliers are 2.5 sigma from the prior and mostly down-weighted:
        // the route moves only about 1.2 m towards them.)
        let shift = |k: usize| x[k].y - cable_graph::bench_problem::prior_position(k).y;
        assert!(shift(50) < shift(40) && shift(50) < shift(60));
        for k in [40, 45, 50, 60] {
            assert!(shift(k) > 0.5 && shift(k) < 3.0, "shift {k}: {}", shift(k));
        }
        // The IRLS variant reaches the same minimum, more slowly.
        let (x_irls, r_irls) = chain.solve(SolverConfig {
            robust_hessian: RobustHessian::Irls,
            ..SolverConfig::default()
        });
        assert!(r_irls.termination.is_converged());
        assert!(r_irls.iterations > report.iterations);
        assert!(max_diff(&x, &x_irls) < 1e-7);
    }
}
