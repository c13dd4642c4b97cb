//! `Solver::solve_decoupled` is `Solver::solve` on the problems it accepts (diagonal, sorted),
//! and refuses the others without touching the estimate.

use cable_graph::{
    Between, ChainProblem, Error, Kernel, NodeScratch, Solver, SolverConfig, Unary, Workspace,
};
use nalgebra::{Matrix2, Vector2};

fn solve_both(problem: &ChainProblem<'_>, n: usize) -> (Vector2<f64>, Result<(), Error>) {
    let solver = Solver::try_new(SolverConfig::default()).unwrap();
    let mut storage = vec![NodeScratch::ZERO; n];
    let start = vec![Vector2::new(0.5, -0.25); n];
    let (mut general, mut decoupled) = (start.clone(), start.clone());
    let a = solver.solve(problem, &mut general, &mut Workspace::new(&mut storage));
    let b = solver.solve_decoupled(problem, &mut decoupled, &mut Workspace::new(&mut storage));
    match b {
        Ok(b) => {
            assert_eq!(a.unwrap(), b);
            assert_eq!(general, decoupled);
            (decoupled[n - 1], Ok(()))
        }
        Err(e) => {
            assert_eq!(decoupled, start, "a refused solve leaves the estimate");
            (decoupled[n - 1], Err(e))
        }
    }
}

#[test]
fn the_same_solution_as_the_general_entry_on_diagonal_sorted_problems() {
    for robust in [false, true] {
        let n = 50;
        let between: Vec<Between> = (0..n - 1)
            .map(|i| {
                Between::new(
                    Vector2::new(1.0, 0.1 * (i % 3) as f64),
                    Matrix2::new(10.0, 0.0, 0.0, 0.5),
                )
            })
            .collect();
        let mut unary: Vec<Unary> = (0..n)
            .map(|k| Unary::isotropic(k, Vector2::new(k as f64, 0.0), 0.01))
            .collect();
        for k in [10, 11, 12, 30] {
            let u = Unary::isotropic(k, Vector2::new(k as f64, 3.0), 0.1);
            unary.push(if robust {
                u.with_kernel(Kernel::Cauchy { c: 1.0 })
            } else {
                u
            });
        }
        unary.sort_by_key(|u| u.node);
        let problem = ChainProblem::try_new(n, &between, &unary).unwrap();
        assert!(problem.is_diagonal() && problem.is_sorted());
        let (_, result) = solve_both(&problem, n);
        assert_eq!(result, Ok(()));
    }
}

#[test]
fn problems_that_need_the_general_path_are_refused() {
    let full = [Between::new(Vector2::new(1.0, 0.0), Matrix2::new(2.0, 0.5, 0.5, 2.0)); 2];
    let diagonal = [Between::isotropic(Vector2::new(1.0, 0.0), 1.0); 2];
    let sorted = [
        Unary::isotropic(0, Vector2::zeros(), 1.0),
        Unary::isotropic(2, Vector2::zeros(), 1.0),
    ];
    let unsorted = [sorted[1], sorted[0]];
    for (between, unary) in [(&full, &sorted), (&diagonal, &unsorted)] {
        let problem = ChainProblem::try_new(3, between, unary).unwrap();
        let (_, result) = solve_both(&problem, 3);
        assert_eq!(result, Err(Error::NotDecoupled));
    }
}
