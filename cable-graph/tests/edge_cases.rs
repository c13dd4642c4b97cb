//! Invalid inputs: each gives its error, and the caller's nodes are left exactly as they were.

use cable_graph::{
    Between, ChainProblem, Error, FixedWorkspace, Input, Kernel, Method, NodeScratch, Solver,
    SolverConfig, Termination, Unary, Workspace, marginal_covariances,
};
use nalgebra::{Matrix2, Vector2};

fn valid(n: usize) -> (Vec<Vector2<f64>>, Vec<Between>, Vec<Unary>) {
    let nodes: Vec<_> = (0..n)
        .map(|i| Vector2::new(i as f64, 0.5 * i as f64))
        .collect();
    let between = vec![Between::isotropic(Vector2::new(1.0, 0.0), 0.5); n - 1];
    let unary = (0..n)
        .map(|i| Unary::isotropic(i, Vector2::new(i as f64, 1.0), 3.0))
        .collect();
    (nodes, between, unary)
}

fn solver() -> Solver {
    Solver::try_new(SolverConfig::default()).unwrap()
}

/// Build the problem from (possibly corrupted) factors; expect `expected` from construction.
fn expect_problem_error(between: &[Between], unary: &[Unary], n: usize, expected: Error) {
    assert_eq!(
        ChainProblem::try_new(n, between, unary).unwrap_err(),
        expected
    );
}

/// Solve with (possibly corrupted) nodes or storage; expect `expected` and untouched nodes.
fn expect_solve_error(nodes: &mut [Vector2<f64>], storage: usize, expected: Error) {
    let (_, between, unary) = valid(5);
    let problem = ChainProblem::try_new(5, &between, &unary).unwrap();
    let before: Vec<_> = nodes.to_vec();
    let mut store = vec![NodeScratch::ZERO; storage];
    let err = solver()
        .solve(&problem, nodes, &mut Workspace::new(&mut store))
        .unwrap_err();
    assert_eq!(err, expected);
    // Bit-for-bit unchanged (NaN included).
    for (a, b) in nodes.iter().zip(&before) {
        assert_eq!(a.x.to_bits(), b.x.to_bits());
        assert_eq!(a.y.to_bits(), b.y.to_bits());
    }
}

#[test]
fn nan_and_infinity_in_nodes() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (mut nodes, _, _) = valid(5);
        nodes[3].y = bad;
        expect_solve_error(
            &mut nodes,
            5,
            Error::NonFinite {
                input: Input::Node,
                index: 3,
            },
        );
    }
}

#[test]
fn nan_and_infinity_in_factors() {
    let (_, between, unary) = valid(5);
    for bad in [f64::NAN, f64::INFINITY] {
        let mut b = between.clone();
        b[2].delta.x = bad;
        expect_problem_error(
            &b,
            &unary,
            5,
            Error::NonFinite {
                input: Input::Between,
                index: 2,
            },
        );
        let mut b = between.clone();
        b[1].information.m22 = bad;
        expect_problem_error(
            &b,
            &unary,
            5,
            Error::NonFinite {
                input: Input::Between,
                index: 1,
            },
        );
        let mut u = unary.clone();
        u[4].target.y = bad;
        expect_problem_error(
            &between,
            &u,
            5,
            Error::NonFinite {
                input: Input::Unary,
                index: 4,
            },
        );
        let mut u = unary.clone();
        u[0].information.m12 = bad;
        expect_problem_error(
            &between,
            &u,
            5,
            Error::NonFinite {
                input: Input::Unary,
                index: 0,
            },
        );
    }
}

#[test]
fn information_not_positive_definite() {
    let (_, between, unary) = valid(5);
    let bad_matrices = [
        Matrix2::zeros(),
        -Matrix2::identity(),
        Matrix2::new(1.0, 0.0, 0.0, 0.0),   // singular
        Matrix2::new(1.0, 2.0, 2.0, 1.0),   // indefinite
        Matrix2::new(-1.0, 0.0, 0.0, -2.0), // negative definite
        Matrix2::new(1.0, 0.5, 0.0, 1.0),   // asymmetric
    ];
    for m in bad_matrices {
        let mut b = between.clone();
        b[3].information = m;
        expect_problem_error(
            &b,
            &unary,
            5,
            Error::NotPositiveDefinite {
                input: Input::Between,
                index: 3,
            },
        );
        let mut u = unary.clone();
        u[2].information = m;
        expect_problem_error(
            &between,
            &u,
            5,
            Error::NotPositiveDefinite {
                input: Input::Unary,
                index: 2,
            },
        );
    }
    // A zero sigma gives infinite information: rejected as non-finite.
    let mut u = unary.clone();
    u[1] = Unary::isotropic(1, Vector2::zeros(), 0.0);
    expect_problem_error(
        &between,
        &u,
        5,
        Error::NonFinite {
            input: Input::Unary,
            index: 1,
        },
    );
}

#[test]
fn invalid_kernel_scale() {
    let (_, between, unary) = valid(5);
    for kernel in [
        Kernel::Cauchy { c: 0.0 },
        Kernel::Huber { c: -1.0 },
        Kernel::Cauchy { c: f64::NAN },
        Kernel::Huber { c: f64::INFINITY },
    ] {
        let mut u = unary.clone();
        u[2].kernel = kernel;
        expect_problem_error(&between, &u, 5, Error::InvalidKernelScale { index: 2 });
    }
}

#[test]
fn index_out_of_range() {
    let (_, between, mut unary) = valid(5);
    unary[3].node = 5;
    expect_problem_error(
        &between,
        &unary,
        5,
        Error::NodeOutOfRange {
            factor: 3,
            node: 5,
            nodes: 5,
        },
    );
}

#[test]
fn too_few_nodes_and_mismatched_lengths() {
    let (_, between, unary) = valid(5);
    expect_problem_error(&[], &[], 1, Error::TooFewNodes { nodes: 1 });
    expect_problem_error(&[], &[], 0, Error::TooFewNodes { nodes: 0 });
    expect_problem_error(
        &between[..3],
        &unary,
        5,
        Error::LengthMismatch {
            input: Input::Between,
            expected: 4,
            found: 3,
        },
    );
    let (mut nodes, _, _) = valid(6);
    expect_solve_error(
        &mut nodes,
        6,
        Error::LengthMismatch {
            input: Input::Node,
            expected: 5,
            found: 6,
        },
    );
}

#[test]
fn storage_too_small() {
    let (mut nodes, _, _) = valid(5);
    expect_solve_error(
        &mut nodes,
        4,
        Error::StorageTooSmall {
            required: 5,
            provided: 4,
        },
    );
    expect_solve_error(
        &mut nodes,
        0,
        Error::StorageTooSmall {
            required: 5,
            provided: 0,
        },
    );
}

#[test]
fn marginal_errors_leave_output_alone() {
    let (nodes, between, unary) = valid(5);
    let problem = ChainProblem::try_new(5, &between, &unary).unwrap();
    let mut storage = vec![NodeScratch::ZERO; 5];
    let mut out = vec![Matrix2::identity() * 7.0; 4];
    assert_eq!(
        marginal_covariances(
            &problem,
            &nodes,
            &mut Workspace::new(&mut storage),
            &mut out
        ),
        Err(Error::LengthMismatch {
            input: Input::Output,
            expected: 5,
            found: 4
        })
    );
    let mut out = vec![Matrix2::identity() * 7.0; 5];
    let mut small = vec![NodeScratch::ZERO; 3];
    assert_eq!(
        marginal_covariances(&problem, &nodes, &mut Workspace::new(&mut small), &mut out),
        Err(Error::StorageTooSmall {
            required: 5,
            provided: 3
        })
    );
    // No unary factor: H is singular (the chain can translate freely).
    let problem = ChainProblem::try_new(5, &between, &[]).unwrap();
    assert_eq!(
        marginal_covariances(
            &problem,
            &nodes,
            &mut Workspace::new(&mut storage),
            &mut out
        ),
        Err(Error::SingularHessian)
    );
    assert!(out.iter().all(|m| *m == Matrix2::identity() * 7.0));
}

#[test]
fn invalid_config() {
    let d = SolverConfig::default();
    for bad in [
        SolverConfig {
            max_iterations: 0,
            ..d
        },
        SolverConfig {
            gradient_tolerance: -1.0,
            ..d
        },
        SolverConfig {
            step_tolerance_m: f64::NAN,
            ..d
        },
        SolverConfig {
            lambda_factor: 1.0,
            ..d
        },
        SolverConfig {
            lambda_floor: 0.0,
            ..d
        },
        SolverConfig {
            initial_lambda: -1.0,
            ..d
        },
        SolverConfig {
            lambda_max: f64::INFINITY,
            ..d
        },
    ] {
        assert_eq!(Solver::try_new(bad).unwrap_err(), Error::InvalidConfig);
    }
}

#[test]
fn two_node_chain_closed_form() {
    // Node 0 observed at 0 (info a), node 1 observed at z (info b), between delta d (info w),
    // isotropic: per axis the minimiser solves the 2×2 system
    //   (a + w) x0 − w x1 = −w d,   −w x0 + (b + w) x1 = b z + w d.
    let (a, b, w) = (1.0, 4.0, 2.0);
    let d = Vector2::new(1.0, -2.0);
    let z = Vector2::new(3.0, 5.0);
    let between = [Between::new(d, Matrix2::identity() * w)];
    let unary = [
        Unary::new(0, Vector2::zeros(), Matrix2::identity() * a),
        Unary::new(1, z, Matrix2::identity() * b),
    ];
    let problem = ChainProblem::try_new(2, &between, &unary).unwrap();
    let mut nodes = [Vector2::new(10.0, 10.0), Vector2::new(-3.0, 8.0)];
    let mut fixed = FixedWorkspace::<2>::new();
    let report = solver()
        .solve(&problem, &mut nodes, &mut fixed.workspace())
        .unwrap();
    let det = (a + w) * (b + w) - w * w;
    for axis in 0..2 {
        let r0 = -w * d[axis];
        let r1 = b * z[axis] + w * d[axis];
        let x0 = ((b + w) * r0 + w * r1) / det;
        let x1 = (w * r0 + (a + w) * r1) / det;
        assert!((nodes[0][axis] - x0).abs() < 1e-12);
        assert!((nodes[1][axis] - x1).abs() < 1e-12);
    }
    assert_eq!(report.iterations, 1);
    assert!(report.termination.is_converged());
}

#[test]
fn singular_problem_reports_numerical_failure_not_garbage() {
    // No unary factor: Gauss-Newton cannot factorise H and says so; nodes stay finite and
    // unchanged (no step was accepted).
    let (nodes, between, _) = valid(5);
    let problem = ChainProblem::try_new(5, &between, &[]).unwrap();
    let mut storage = vec![NodeScratch::ZERO; 5];
    let gn = Solver::try_new(SolverConfig {
        method: Method::GaussNewton,
        ..SolverConfig::default()
    })
    .unwrap();
    let mut x = nodes.clone();
    let report = gn
        .solve(&problem, &mut x, &mut Workspace::new(&mut storage))
        .unwrap();
    assert_eq!(report.termination, Termination::NumericalFailure);
    assert_eq!(x, nodes);
    // Levenberg-Marquardt damps its way to the (non-unique) minimum of the shape cost.
    let mut x = nodes.clone();
    let report = solver()
        .solve(&problem, &mut x, &mut Workspace::new(&mut storage))
        .unwrap();
    assert!(
        report.final_cost < 1e-12 * report.initial_cost,
        "{report:?}"
    );
    assert!(x.iter().all(|p| p.x.is_finite() && p.y.is_finite()));
}

#[test]
fn errors_display_and_are_errors() {
    let e: &dyn core::error::Error = &Error::StorageTooSmall {
        required: 5,
        provided: 4,
    };
    assert_eq!(
        e.to_string(),
        "workspace too small: 5 node entries required, 4 provided"
    );
    assert!(
        Error::NodeOutOfRange {
            factor: 1,
            node: 9,
            nodes: 5
        }
        .to_string()
        .contains("node 9")
    );
}
