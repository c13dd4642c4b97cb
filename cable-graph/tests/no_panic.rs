//! Calls every entry point that carries `#[no_panic]` (the solver, and `RouteMap`'s
//! `add_observation`, `add_observation_with_sigma_m`, `end_run`, `solve`, `solve_full`, `lateral_m`, `sigma_m`, `lateral_and_sigma_m`, `start_follow_up` and
//! `continue_follow_up`), so
//! that a release build with the `no-panic` feature links them and fails if the compiler cannot
//! prove one panic-free.
//!
//! ```text
//! CARGO_PROFILE_RELEASE_LTO=fat CARGO_PROFILE_RELEASE_CODEGEN_UNITS=1 \
//!     cargo test --release -p cable-graph --features no-panic --test no_panic
//! ```

use cable_catenary::{CableParams, Envelope, SigmaLimits};
use cable_frame::CablePoint;
use cable_graph::{RouteBuffers, RouteMap, RouteMapConfig};
use std::hint::black_box;

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn route_map_entry_points_link_without_panics() {
    let prior: Vec<CablePoint> = (0..40)
        .map(|i| CablePoint::new(1.2 * i as f64, 7.5))
        .collect();
    let envelope =
        Envelope::<256>::try_new(CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.5).unwrap();
    let mut buffers = Box::new(RouteBuffers::<40, 32>::new());
    let mut map = RouteMap::try_new(
        RouteMapConfig::paper_trial(),
        envelope,
        &prior,
        buffers.storage(),
    )
    .unwrap();
    for i in 0..4 {
        let seen = CablePoint::new(black_box(20.0 + 0.9 * i as f64), black_box(0.0));
        map.add_observation(seen, i as f64).unwrap();
    }
    let seen = CablePoint::new(black_box(23.6), black_box(0.0));
    map.add_observation_with_sigma_m(seen, 4.0, black_box(5.0))
        .unwrap();
    map.end_run();
    map.solve().unwrap();
    map.solve_full().unwrap();
    let lateral = map.lateral_m(black_box(21.0)).unwrap();
    let sigma = map.sigma_m(black_box(30.0));
    assert!(lateral.abs() < 3.0 && (3.0..=14.14).contains(&sigma));
    let both = map.lateral_and_sigma_m(black_box(30.0)).unwrap();
    assert_eq!(both, (map.lateral_m(30.0).unwrap(), sigma));
    map.start_follow_up().unwrap();
    map.continue_follow_up().unwrap();
}

/// The solver's two entry points on their own (the route map reaches only the decoupled one).
#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn solver_entry_points_link_without_panics() {
    use cable_graph::{Between, ChainProblem, Kernel, NodeScratch, Solver, SolverConfig, Unary};
    use cable_graph::{Workspace, marginal_covariances};
    use nalgebra::{Matrix2, Vector2};
    let between = [Between::isotropic(black_box(Vector2::new(1.0, 0.0)), 0.1); 4];
    let unary = [
        Unary::isotropic(0, Vector2::zeros(), 0.01),
        Unary::isotropic(4, black_box(Vector2::new(4.0, 1.0)), 0.1)
            .with_kernel(Kernel::Cauchy { c: 1.0 }),
    ];
    let problem = ChainProblem::try_new(5, &between, &unary).unwrap();
    let solver = Solver::try_new(SolverConfig::default()).unwrap();
    let mut storage = [NodeScratch::ZERO; 5];
    let mut general = [Vector2::zeros(); 5];
    let mut decoupled = general;
    let a = solver
        .solve(&problem, &mut general, &mut Workspace::new(&mut storage))
        .unwrap();
    let b = solver
        .solve_decoupled(&problem, &mut decoupled, &mut Workspace::new(&mut storage))
        .unwrap();
    assert_eq!(a, b);
    assert_eq!(general, decoupled);
    let mut covariance = [Matrix2::zeros(); 5];
    marginal_covariances(
        &problem,
        &general,
        &mut Workspace::new(&mut storage),
        &mut covariance,
    )
    .unwrap();
    assert!(covariance.iter().all(|c| c.m11 > 0.0));
}

/// The solver's entry points on a bent problem (bend factors: the block-pentadiagonal passes,
/// general and diagonal blocks) and its marginals.
#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn bent_solver_entry_points_link_without_panics() {
    use cable_graph::{Bend, BendScratch, Between, ChainProblem, Kernel, NodeScratch, Solver};
    use cable_graph::{SolverConfig, Unary, Workspace, marginal_covariances};
    use nalgebra::{Matrix2, Vector2};
    let between = [Between::isotropic(black_box(Vector2::new(1.0, 0.0)), 0.1); 4];
    let unary = [
        Unary::isotropic(0, Vector2::zeros(), 0.01),
        Unary::isotropic(4, black_box(Vector2::new(4.0, 1.0)), 0.1)
            .with_kernel(Kernel::Cauchy { c: 1.0 }),
    ];
    let diagonal = [Bend::isotropic(black_box(Vector2::new(0.0, 0.01)), 0.05); 3];
    let tilted = [Bend::new(
        Vector2::zeros(),
        black_box(Matrix2::new(4.0, 1.0, 1.0, 2.0)),
    ); 3];
    let solver = Solver::try_new(SolverConfig::default()).unwrap();
    let mut storage = [NodeScratch::ZERO; 5];
    let mut bend_storage = [BendScratch::ZERO; 5];
    let mut covariance = [Matrix2::zeros(); 5];
    for bend in [&diagonal, &tilted] {
        let problem = ChainProblem::try_new_bent(5, &between, bend, &unary).unwrap();
        let mut nodes = [Vector2::zeros(); 5];
        let mut workspace = Workspace::with_bend(&mut storage, &mut bend_storage);
        let report = solver.solve(&problem, &mut nodes, &mut workspace).unwrap();
        assert!(report.termination.is_converged());
        let mut decoupled = [Vector2::zeros(); 5];
        let b = solver.solve_decoupled(&problem, &mut decoupled, &mut workspace);
        assert_eq!(b.is_ok(), problem.is_diagonal());
        marginal_covariances(&problem, &nodes, &mut workspace, &mut covariance).unwrap();
        assert!(covariance.iter().all(|c| c.m11 > 0.0));
    }
}
