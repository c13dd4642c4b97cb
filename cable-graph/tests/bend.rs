//! Bend (curvature) factors: construction, errors that leave the caller's state intact, the
//! smallest chains, and the limits of a vanishing or the benchmark's bend information.

mod common;

use cable_graph::bench_problem::Variant;
use cable_graph::{
    Bend, BendScratch, Between, ChainProblem, Criterion, Error, Input, Kernel, NodeScratch, Solver,
    SolverConfig, Termination, Unary, Workspace, marginal_covariances,
};
use common::{Chain, bench_bent_chain, bench_chain, dense, dense_linear_solution, max_diff};
use nalgebra::{Matrix2, Vector2};

fn valid(n: usize) -> Chain {
    let nodes = (0..n)
        .map(|i| Vector2::new(i as f64, 0.5 * i as f64))
        .collect();
    let between = vec![Between::isotropic(Vector2::new(1.0, 0.0), 0.5); n - 1];
    let bend = (0..n.saturating_sub(2))
        .map(|i| Bend::isotropic(Vector2::new(0.0, 0.01 * i as f64), 0.1))
        .collect();
    let unary = (0..n)
        .map(|i| Unary::isotropic(i, Vector2::new(i as f64, 1.0), 3.0))
        .collect();
    Chain {
        nodes,
        between,
        bend,
        unary,
    }
}

fn solver() -> Solver {
    Solver::try_new(SolverConfig::default()).unwrap()
}

fn bits(nodes: &[Vector2<f64>]) -> Vec<(u64, u64)> {
    nodes
        .iter()
        .map(|v| (v.x.to_bits(), v.y.to_bits()))
        .collect()
}

fn construction_error(chain: &Chain) -> Error {
    ChainProblem::try_new_bent(chain.nodes.len(), &chain.between, &chain.bend, &chain.unary)
        .unwrap_err()
}

#[test]
fn two_nodes_with_an_empty_bend_slice_are_the_unbent_problem() {
    let chain = valid(2);
    assert!(chain.bend.is_empty());
    let bent = chain.problem();
    assert!(!bent.is_bent());
    let plain = ChainProblem::try_new(2, &chain.between, &chain.unary).unwrap();
    let mut storage = [NodeScratch::ZERO; 2];
    let (mut a, mut b) = (chain.nodes.clone(), chain.nodes.clone());
    let ra = solver()
        .solve(&bent, &mut a, &mut Workspace::new(&mut storage))
        .unwrap();
    let rb = solver()
        .solve(&plain, &mut b, &mut Workspace::new(&mut storage))
        .unwrap();
    assert_eq!(ra, rb);
    assert_eq!(bits(&a), bits(&b));
}

#[test]
fn three_nodes_with_one_bend_match_the_dense_solution_in_one_step() {
    let mut chain = valid(3);
    chain.bend = vec![Bend::new(
        Vector2::new(0.2, -0.3),
        Matrix2::new(4.0, 1.0, 1.0, 2.0),
    )];
    assert!(chain.problem().is_bent());
    let (x, report) = chain.solve(SolverConfig::default());
    assert_eq!(report.iterations, 1);
    assert_eq!(
        report.termination,
        Termination::Converged(Criterion::Gradient)
    );
    assert!(max_diff(&x, &dense_linear_solution(&chain)) < 1e-12);
    let (cost, g, _) = dense(&chain, &x);
    assert!(g.amax() < 1e-9);
    assert!((cost - report.final_cost).abs() < 1e-12 * cost);
    assert!((chain.problem().cost(&x).unwrap() - cost).abs() < 1e-12 * cost);
}

#[test]
fn wrong_bend_lengths_are_rejected() {
    for (n, len) in [(5, 1), (5, 2), (5, 4), (2, 1), (3, 2)] {
        let mut chain = valid(n);
        chain.bend = vec![Bend::isotropic(Vector2::zeros(), 1.0); len];
        assert_eq!(
            construction_error(&chain),
            Error::LengthMismatch {
                input: Input::Bend,
                expected: n - 2,
                found: len,
            }
        );
    }
}

#[test]
fn non_finite_or_not_positive_definite_bends_are_rejected_by_index() {
    let non_finite = |index| Error::NonFinite {
        input: Input::Bend,
        index,
    };
    let not_pd = |index| Error::NotPositiveDefinite {
        input: Input::Bend,
        index,
    };
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut chain = valid(6);
        chain.bend[2].kappa.y = bad;
        assert_eq!(construction_error(&chain), non_finite(2));
        let mut chain = valid(6);
        chain.bend[3].information.m12 = bad;
        assert_eq!(construction_error(&chain), non_finite(3));
    }
    let bad_informations = [
        Matrix2::zeros(),
        Matrix2::new(-1.0, 0.0, 0.0, 1.0),
        Matrix2::new(1.0, 2.0, 2.0, 1.0), // indefinite
        Matrix2::new(1.0, 0.5, 0.4, 1.0), // asymmetric
    ];
    for information in bad_informations {
        let mut chain = valid(6);
        chain.bend[1].information = information;
        assert_eq!(construction_error(&chain), not_pd(1));
    }
    // σ = 0 gives an infinite information.
    let mut chain = valid(6);
    chain.bend[0] = Bend::isotropic(Vector2::zeros(), 0.0);
    assert_eq!(construction_error(&chain), non_finite(0));
}

#[test]
fn bent_problems_need_sorted_unary_factors() {
    let mut chain = valid(5);
    chain.unary.swap(1, 3);
    assert_eq!(
        construction_error(&chain),
        Error::UnsortedUnary { index: 2 }
    );
    // Without bend factors the same factors are accepted.
    assert!(ChainProblem::try_new(5, &chain.between, &chain.unary).is_ok());
}

#[test]
fn solve_errors_leave_the_nodes_unchanged() {
    let chain = valid(6);
    let problem = chain.problem();
    let mut storage = vec![NodeScratch::ZERO; 6];
    let mut bend = vec![BendScratch::ZERO; 6];
    let start = chain.nodes.clone();
    let check = |nodes: &mut Vec<Vector2<f64>>, workspace: &mut Workspace<'_>, e: Error| {
        let before = bits(nodes);
        assert_eq!(solver().solve(&problem, nodes, workspace).unwrap_err(), e);
        assert_eq!(bits(nodes), before);
    };
    // No bend storage, or too little.
    let mut nodes = start.clone();
    let too_small = Error::StorageTooSmall {
        required: 6,
        provided: 0,
    };
    check(&mut nodes, &mut Workspace::new(&mut storage), too_small);
    let too_small = Error::StorageTooSmall {
        required: 6,
        provided: 5,
    };
    let mut short = Workspace::with_bend(&mut storage, &mut bend[..5]);
    check(&mut nodes, &mut short, too_small);
    // A NaN node.
    let mut nodes = start.clone();
    nodes[4].x = f64::NAN;
    let nan = Error::NonFinite {
        input: Input::Node,
        index: 4,
    };
    check(
        &mut nodes,
        &mut Workspace::with_bend(&mut storage, &mut bend),
        nan,
    );
    // The decoupled entry refuses a non-diagonal bent problem.
    let mut tilted = valid(6);
    tilted.bend[2].information = Matrix2::new(2.0, 0.5, 0.5, 1.0);
    let problem = tilted.problem();
    assert!(!problem.is_diagonal());
    let mut nodes = start.clone();
    let mut workspace = Workspace::with_bend(&mut storage, &mut bend);
    let err = solver()
        .solve_decoupled(&problem, &mut nodes, &mut workspace)
        .unwrap_err();
    assert_eq!(err, Error::NotDecoupled);
    assert_eq!(bits(&nodes), bits(&start));
    // The marginals without bend storage: out untouched.
    let mut out = vec![Matrix2::identity(); 6];
    let err = marginal_covariances(
        &chain.problem(),
        &start,
        &mut Workspace::new(&mut storage),
        &mut out,
    )
    .unwrap_err();
    assert_eq!(
        err,
        Error::StorageTooSmall {
            required: 6,
            provided: 0
        }
    );
    assert!(out.iter().all(|m| *m == Matrix2::identity()));
}

/// A bend information of 10⁻¹² (σ = 10⁶ m) changes the solution of the benchmark chain by
/// less than 10⁻⁸ m, linear and robust, though it takes the pentadiagonal path.
#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn a_vanishing_bend_information_reproduces_the_unbent_solution() {
    for variant in [Variant::Linear, Variant::Robust] {
        let plain = bench_chain(100, variant);
        let mut bent = bench_bent_chain(100, variant);
        for f in &mut bent.bend {
            f.information = Matrix2::identity() * 1e-12;
        }
        assert!(bent.problem().is_bent());
        let (x, r) = plain.solve(SolverConfig::default());
        let (y, s) = bent.solve(SolverConfig::default());
        assert!(r.termination.is_converged() && s.termination.is_converged());
        assert!(max_diff(&x, &y) < 1e-8, "{variant:?}: {}", max_diff(&x, &y));
        assert!((r.final_cost - s.final_cost).abs() < 1e-8 * r.final_cost);
    }
}

/// The bent benchmark chain: linear in one step, at the dense solution; the bends hold the
/// prior's shape, so the route moves towards the observations more rigidly than without them.
#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn the_bent_benchmark_chain() {
    let chain = bench_bent_chain(100, Variant::Linear);
    let (x, report) = chain.solve(SolverConfig::default());
    assert_eq!(report.iterations, 1);
    assert_eq!(
        report.termination,
        Termination::Converged(Criterion::Gradient)
    );
    assert!(max_diff(&x, &dense_linear_solution(&chain)) < 1e-9);
    let (cost, g, _) = dense(&chain, &x);
    assert!(g.amax() < 1e-9);
    assert!((cost - report.final_cost).abs() < 1e-10 * cost);
    // Second differences of the lateral shift: small with the bends, not without.
    let (plain, _) = bench_chain(100, Variant::Linear).solve(SolverConfig::default());
    let roughness = |x: &[Vector2<f64>]| {
        let shift: Vec<f64> = x
            .iter()
            .enumerate()
            .map(|(k, p)| p.y - cable_graph::bench_problem::prior_position(k).y)
            .collect();
        shift
            .windows(3)
            .map(|w| (w[2] - 2.0 * w[1] + w[0]).abs())
            .fold(0.0, f64::max)
    };
    assert!(roughness(&x) < 0.1 * roughness(&plain));

    let robust = bench_bent_chain(100, Variant::Robust);
    let (x, report) = robust.solve(SolverConfig::default());
    assert_eq!(
        report.termination,
        Termination::Converged(Criterion::Gradient)
    );
    assert_eq!(report.lambda, 0.0);
    let (_, g, _) = dense(&robust, &x);
    assert!(g.amax() < 1e-8, "gradient {}", g.amax());
}

/// A robust bent problem solved through both entries: the same result.
#[test]
fn both_entries_agree_on_a_diagonal_bent_problem() {
    let mut chain = valid(7);
    chain.unary[3] = chain.unary[3].with_kernel(Kernel::Cauchy { c: 1.0 });
    chain.unary[3].target.y += 20.0;
    let (a, ra) = chain.solve_with(SolverConfig::default(), false);
    let (b, rb) = chain.solve_with(SolverConfig::default(), true);
    assert!(ra.termination.is_converged());
    assert_eq!(ra, rb);
    assert_eq!(bits(&a), bits(&b));
}
