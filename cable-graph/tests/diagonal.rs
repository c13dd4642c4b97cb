//! The decoupled x/y path (every information matrix diagonal, unary factors sorted) against
//! the independent dense reference, and the dispatch between it and the general 2×2 path.

mod common;

use cable_graph::bench_problem::Variant;
use cable_graph::{Criterion, RobustHessian, SolverConfig, Termination};
use common::{Chain, bench_chain, dense, dense_linear_solution, diagonal_chain, max_diff};
use proptest::prelude::*;

fn scale_of(chain: &Chain) -> f64 {
    chain
        .nodes
        .iter()
        .chain(chain.unary.iter().map(|u| &u.target))
        .map(|v| v.abs().max())
        .fold(1.0, f64::max)
}

/// Check a robust solve against the dense gradient and cost at its solution.
fn assert_stationary(chain: &Chain, config: SolverConfig) -> Result<(), TestCaseError> {
    let (x, report) = chain.solve(config);
    // IRLS converges only linearly (see dense_reference.rs): it may still be creeping at the
    // iteration limit; the decoupled Newton steps must converge.
    let creeping = config.robust_hessian == RobustHessian::Irls
        && report.termination == Termination::IterationLimit
        && report.max_gradient < 1e-6;
    prop_assert!(report.termination.is_converged() || creeping, "{report:?}");
    let (cost, g, _) = dense(chain, &x);
    prop_assert!(
        (cost - report.final_cost).abs() <= 1e-9 * cost.max(1.0),
        "cost {cost} vs {}",
        report.final_cost
    );
    if report.termination == Termination::Converged(Criterion::Gradient) {
        prop_assert!(g.amax() < 1e-8, "gradient {}", g.amax());
    } else {
        prop_assert!(g.amax() < 1e-6, "gradient {} ({report:?})", g.amax());
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(miri) { 1 } else { 256 }))]

    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri
    fn decoupled_linear_solution_equals_dense_solution(chain in diagonal_chain(12, false)) {
        prop_assert!(chain.problem().is_diagonal() && chain.problem().is_sorted());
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
    #[cfg_attr(miri, ignore)] // slow under Miri
    fn decoupled_robust_solution_has_zero_gradient(chain in diagonal_chain(10, true)) {
        prop_assert!(chain.problem().is_diagonal());
        for hessian in [RobustHessian::Newton, RobustHessian::Irls] {
            let config = SolverConfig {
                robust_hessian: hessian,
                max_iterations: 500,
                ..SolverConfig::default()
            };
            assert_stationary(&chain, config)?;
        }
    }

    /// Unsorted unary factors send a diagonal chain down the general path: both paths must
    /// find the same (unique, linear) solution.
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri
    fn decoupled_and_general_paths_agree(chain in diagonal_chain(12, false)) {
        let mut unsorted = chain.clone();
        unsorted.unary.reverse();
        prop_assume!(!unsorted.problem().is_sorted());
        let (x, _) = chain.solve(SolverConfig::default());
        let (y, _) = unsorted.solve(SolverConfig::default());
        prop_assert!(max_diff(&x, &y) < 1e-9 * scale_of(&chain), "diff {}", max_diff(&x, &y));
    }

    /// One non-diagonal block anywhere (a between or a unary information) takes the general
    /// path, which must still match the dense solution.
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri
    fn one_non_diagonal_block_takes_the_general_path(
        chain in diagonal_chain(12, false),
        pick in any::<prop::sample::Index>(),
        unary_side in any::<bool>(),
        rho in -0.9..0.9f64,
    ) {
        let mut chain = chain;
        let m = if unary_side {
            let i = pick.index(chain.unary.len());
            &mut chain.unary[i].information
        } else {
            let i = pick.index(chain.between.len());
            &mut chain.between[i].information
        };
        // Correlation ρ keeps the block positive definite.
        let off = rho * (m.m11 * m.m22).sqrt();
        prop_assume!(off != 0.0);
        m.m12 = off;
        m.m21 = off;
        prop_assert!(!chain.problem().is_diagonal());
        let (x, report) = chain.solve(SolverConfig::default());
        let reference = dense_linear_solution(&chain);
        prop_assert!(max_diff(&x, &reference) < 1e-9 * scale_of(&chain));
        prop_assert!(report.termination.is_converged(), "{report:?}");
    }
}

#[test]
fn benchmark_chain_is_diagonal() {
    for variant in [Variant::Linear, Variant::Robust] {
        let chain = bench_chain(100, variant);
        let problem = chain.problem();
        assert!(problem.is_diagonal() && problem.is_sorted());
    }
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri
fn decoupled_robust_bench_is_stationary() {
    let chain = bench_chain(300, Variant::Robust);
    let (x, report) = chain.solve(SolverConfig::default());
    assert_eq!(
        report.termination,
        Termination::Converged(Criterion::Gradient)
    );
    let (cost, g, _) = dense(&chain, &x);
    assert!(g.amax() < 1e-9, "gradient {}", g.amax());
    assert!((cost - report.final_cost).abs() <= 1e-10 * cost);
}
