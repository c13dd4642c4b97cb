//! Shared helpers for the integration tests: random chains and an independent dense reference
//! built with nalgebra's dynamic matrices (which is why `nalgebra` is a dev-dependency with
//! `std`).
#![allow(dead_code)]

use cable_graph::{
    Bend, BendScratch, Between, ChainProblem, Kernel, NodeScratch, Solver, SolverConfig, Unary,
    Workspace,
};
use nalgebra::{DMatrix, DVector, Matrix2, Vector2};
use proptest::prelude::*;

/// A random chain: initial nodes, between factors, bend factors (none, or one per interior
/// node), unary factors.
#[derive(Debug, Clone)]
pub struct Chain {
    pub nodes: Vec<Vector2<f64>>,
    pub between: Vec<Between>,
    pub bend: Vec<Bend>,
    pub unary: Vec<Unary>,
}

impl Chain {
    pub fn problem(&self) -> ChainProblem<'_> {
        ChainProblem::try_new_bent(self.nodes.len(), &self.between, &self.bend, &self.unary)
            .unwrap()
    }

    /// Solve with `config`, returning the solution and the report.
    pub fn solve(&self, config: SolverConfig) -> (Vec<Vector2<f64>>, cable_graph::Report) {
        self.solve_with(config, false)
    }

    /// Solve with `config` by `Solver::solve`, or by `Solver::solve_decoupled` if `decoupled`.
    pub fn solve_with(
        &self,
        config: SolverConfig,
        decoupled: bool,
    ) -> (Vec<Vector2<f64>>, cable_graph::Report) {
        let mut nodes = self.nodes.clone();
        let mut storage = vec![NodeScratch::ZERO; nodes.len()];
        let mut bend = vec![BendScratch::ZERO; nodes.len()];
        let mut workspace = Workspace::with_bend(&mut storage, &mut bend);
        let solver = Solver::try_new(config).unwrap();
        let problem = self.problem();
        let report = if decoupled {
            solver.solve_decoupled(&problem, &mut nodes, &mut workspace)
        } else {
            solver.solve(&problem, &mut nodes, &mut workspace)
        }
        .unwrap();
        (nodes, report)
    }
}

/// A random SPD 2×2 information: eigenvalues in [lo, hi], random orientation.
pub fn spd(lo: f64, hi: f64) -> impl Strategy<Value = Matrix2<f64>> {
    (lo..hi, lo..hi, 0.0..std::f64::consts::PI).prop_map(|(l1, l2, theta)| {
        let (s, c) = theta.sin_cos();
        let r = Matrix2::new(c, -s, s, c);
        let m = r * Matrix2::new(l1, 0.0, 0.0, l2) * r.transpose();
        // Exactly symmetric, as a caller would build it.
        Matrix2::new(m.m11, m.m12, m.m12, m.m22)
    })
}

pub fn vec2(range: f64) -> impl Strategy<Value = Vector2<f64>> {
    (-range..range, -range..range).prop_map(|(x, y)| Vector2::new(x, y))
}

pub fn kernel(robust: bool) -> impl Strategy<Value = Kernel> {
    let quadratic = Just(Kernel::Quadratic).boxed();
    if !robust {
        return quadratic;
    }
    prop_oneof![
        Just(Kernel::Quadratic),
        (0.5..3.0f64).prop_map(|c| Kernel::Huber { c }),
        (0.5..3.0f64).prop_map(|c| Kernel::Cauchy { c }),
    ]
    .boxed()
}

/// A random chain of 2..=max_n nodes with at least one quadratic anchor (so the problem is well
/// posed) and some extra unary factors, optionally robust, sorted by node.
pub fn chain(max_n: usize, robust: bool) -> impl Strategy<Value = Chain> {
    (2..=max_n).prop_flat_map(move |n| {
        (
            prop::collection::vec(vec2(20.0), n),
            prop::collection::vec((vec2(3.0), spd(0.5, 10.0)), n - 1),
            (0..n, vec2(20.0), spd(0.01, 1.0)),
            prop::collection::vec((0..n, vec2(20.0), spd(0.05, 2.0), kernel(robust)), 0..2 * n),
        )
            .prop_map(|(nodes, between, anchor, extra)| {
                let between = between
                    .into_iter()
                    .map(|(d, w)| Between::new(d, w))
                    .collect();
                let mut unary = vec![Unary::new(anchor.0, anchor.1, anchor.2)];
                unary.extend(
                    extra
                        .into_iter()
                        .map(|(k, z, w, kern)| Unary::new(k, z, w).with_kernel(kern)),
                );
                // The solver requires unary factors sorted by node (stable: the order within
                // a node stays random).
                unary.sort_by_key(|u| u.node);
                Chain {
                    nodes,
                    between,
                    bend: Vec::new(),
                    unary,
                }
            })
    })
}

/// A random chain (as [`chain`], 3..=max_n nodes) with a bend factor on every interior node:
/// random expected second differences and informations from weak to stiff.
pub fn bent_chain(max_n: usize, robust: bool) -> impl Strategy<Value = Chain> {
    chain(max_n, robust)
        .prop_filter("a bent chain has at least 3 nodes", |c| c.nodes.len() >= 3)
        .prop_flat_map(|c| {
            let n = c.nodes.len();
            (
                Just(c),
                prop::collection::vec((vec2(1.0), spd(0.05, 50.0)), n - 2),
            )
        })
        .prop_map(|(mut c, bend)| {
            c.bend = bend.into_iter().map(|(k, w)| Bend::new(k, w)).collect();
            c
        })
}

/// O(n) marginal covariances at `x`.
pub fn marginals(chain: &Chain, x: &[Vector2<f64>]) -> Vec<Matrix2<f64>> {
    let mut storage = vec![NodeScratch::ZERO; x.len()];
    let mut bend = vec![BendScratch::ZERO; x.len()];
    let mut out = vec![Matrix2::zeros(); x.len()];
    cable_graph::marginal_covariances(
        &chain.problem(),
        x,
        &mut Workspace::with_bend(&mut storage, &mut bend),
        &mut out,
    )
    .unwrap();
    out
}

/// Independent dense evaluation: cost, gradient (2n) and IRLS Hessian (2n × 2n) at `x`.
pub fn dense(chain: &Chain, x: &[Vector2<f64>]) -> (f64, DVector<f64>, DMatrix<f64>) {
    let n = x.len();
    let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
    let mut g = DVector::<f64>::zeros(2 * n);
    let mut cost = 0.0;
    for (i, f) in chain.between.iter().enumerate() {
        let e = x[i + 1] - x[i] - f.delta;
        let w = f.information;
        cost += 0.5 * (e.transpose() * w * e)[(0, 0)];
        let we = w * e;
        for (node, sign) in [(i, -1.0), (i + 1, 1.0)] {
            g[2 * node] += sign * we.x;
            g[2 * node + 1] += sign * we.y;
        }
        for (a, sa) in [(i, -1.0), (i + 1, 1.0)] {
            for (b, sb) in [(i, -1.0), (i + 1, 1.0)] {
                let block = w * (sa * sb);
                h.fixed_view_mut::<2, 2>(2 * a, 2 * b).add_assign(&block);
            }
        }
    }
    for (i, f) in chain.bend.iter().enumerate() {
        let e = x[i + 2] - 2.0 * x[i + 1] + x[i] - f.kappa;
        let w = f.information;
        cost += 0.5 * (e.transpose() * w * e)[(0, 0)];
        let we = w * e;
        let jacobian = [(i, 1.0), (i + 1, -2.0), (i + 2, 1.0)];
        for (node, sign) in jacobian {
            g[2 * node] += sign * we.x;
            g[2 * node + 1] += sign * we.y;
        }
        for (a, sa) in jacobian {
            for (b, sb) in jacobian {
                let block = w * (sa * sb);
                h.fixed_view_mut::<2, 2>(2 * a, 2 * b).add_assign(&block);
            }
        }
    }
    for f in &chain.unary {
        let e = x[f.node] - f.target;
        let w = f.information;
        let s = (e.transpose() * w * e)[(0, 0)];
        let (rho, weight) = match f.kernel {
            Kernel::Quadratic => (s, 1.0),
            Kernel::Huber { c } => {
                if s.sqrt() <= c {
                    (s, 1.0)
                } else {
                    (2.0 * c * s.sqrt() - c * c, c / s.sqrt())
                }
            }
            Kernel::Cauchy { c } => (c * c * (1.0 + s / (c * c)).ln(), 1.0 / (1.0 + s / (c * c))),
            other => panic!("the dense reference has no formula for {other:?}"),
        };
        cost += 0.5 * rho;
        let we = w * e * weight;
        g[2 * f.node] += we.x;
        g[2 * f.node + 1] += we.y;
        h.fixed_view_mut::<2, 2>(2 * f.node, 2 * f.node)
            .add_assign(&(w * weight));
    }
    (cost, g, h)
}

use std::ops::AddAssign;

/// The dense linear least-squares solution: x + Δx with H Δx = −g at the initial nodes.
pub fn dense_linear_solution(chain: &Chain) -> Vec<Vector2<f64>> {
    let (_, g, h) = dense(chain, &chain.nodes);
    let dx = h
        .cholesky()
        .expect("dense H positive definite")
        .solve(&(-g));
    chain
        .nodes
        .iter()
        .enumerate()
        .map(|(i, x)| x + Vector2::new(dx[2 * i], dx[2 * i + 1]))
        .collect()
}

/// Largest absolute difference between two node lists.
pub fn max_diff(a: &[Vector2<f64>], b: &[Vector2<f64>]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q).abs().max())
        .fold(0.0, f64::max)
}

/// The benchmark problem's storage, filled.
pub fn bench_chain(n: usize, variant: cable_graph::bench_problem::Variant) -> Chain {
    use cable_graph::bench_problem;
    let mut nodes = vec![Vector2::zeros(); n];
    let mut between = vec![Between::isotropic(Vector2::zeros(), 1.0); n - 1];
    let mut unary = vec![Unary::isotropic(0, Vector2::zeros(), 1.0); bench_problem::unary_len(n)];
    bench_problem::build(variant, &mut nodes, &mut between, &mut unary).unwrap();
    Chain {
        nodes,
        between,
        bend: Vec::new(),
        unary,
    }
}

/// The same chain with every information matrix replaced by its diagonal (still positive
/// definite: the diagonal entries of a positive definite matrix are positive), so that the
/// solver takes its decoupled x/y path.
pub fn diagonalised(mut chain: Chain) -> Chain {
    let diag = |m: &mut Matrix2<f64>| *m = Matrix2::new(m.m11, 0.0, 0.0, m.m22);
    chain
        .between
        .iter_mut()
        .for_each(|f| diag(&mut f.information));
    chain.bend.iter_mut().for_each(|f| diag(&mut f.information));
    chain
        .unary
        .iter_mut()
        .for_each(|f| diag(&mut f.information));
    chain
}

/// A random chain (as [`chain`]) whose information matrices are all diagonal.
pub fn diagonal_chain(max_n: usize, robust: bool) -> impl Strategy<Value = Chain> {
    chain(max_n, robust).prop_map(diagonalised)
}

/// The bent benchmark chain: [`bench_chain`] with `bench_problem::build_bend`'s bend factors.
pub fn bench_bent_chain(n: usize, variant: cable_graph::bench_problem::Variant) -> Chain {
    use cable_graph::bench_problem;
    let mut chain = bench_chain(n, variant);
    chain.bend = vec![Bend::isotropic(Vector2::zeros(), 1.0); bench_problem::bend_len(n)];
    bench_problem::build_bend(&chain.nodes, &mut chain.bend).unwrap();
    chain
}
