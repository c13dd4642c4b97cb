//! Unit tests of the decoupled sweeps against the general ones.

use nalgebra::Vector2;

use super::{back_sweep, eliminate_sweep, restore};
use crate::bench_problem::{self, Variant};
use crate::eliminate::Elimination;
use crate::kernel::RobustHessian;
use crate::problem::ChainProblem;
use crate::sweep;
use crate::workspace::NodeScratch;
use crate::{Between, Unary};

const N: usize = 101;
const U: usize = bench_problem::unary_len(N);

struct Bench {
    x0: [Vector2<f64>; N],
    between: [Between; N - 1],
    unary: [Unary; U],
}

fn bench(variant: Variant) -> Bench {
    let mut b = Bench {
        x0: [Vector2::zeros(); N],
        between: [Between::isotropic(Vector2::zeros(), 1.0); N - 1],
        unary: [Unary::isotropic(0, Vector2::zeros(), 1.0); U],
    };
    bench_problem::build(variant, &mut b.x0, &mut b.between, &mut b.unary).unwrap();
    b
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-11 * (1.0 + a.abs().max(b.abs()))
}

/// One iteration of both sweeps on the decoupled and on the general path, from the same
/// point, with the IRLS Hessian (the one both paths share exactly), twice: the second
/// elimination reads the parked terms.
#[test]
fn sweeps_agree_with_the_general_path() {
    for variant in [Variant::Linear, Variant::Robust] {
        let b = bench(variant);
        let problem = ChainProblem::try_new(N, &b.between, &b.unary).unwrap();
        assert!(problem.is_diagonal() && problem.is_sorted());
        let robust = problem.is_robust();
        let mut x = b.x0;
        let mut x_d = b.x0;
        let mut ws_d = [NodeScratch::ZERO; N];
        let mut ws_g = [NodeScratch::ZERO; N];
        let mut cost_x = f64::NAN;
        for round in 0..2 {
            let cfg = Elimination {
                lambda: 0.25,
                hessian: RobustHessian::Irls,
                reuse: robust && round > 0,
            };
            let (ld, lg) = if robust {
                (
                    eliminate_sweep::<true>(&problem, &x_d, &mut ws_d, &cfg),
                    sweep::eliminate_sweep::<false, true>(&problem, &x, &mut ws_g, &cfg),
                )
            } else {
                (
                    eliminate_sweep::<false>(&problem, &x_d, &mut ws_d, &cfg),
                    sweep::eliminate_sweep::<false, false>(&problem, &x, &mut ws_g, &cfg),
                )
            };
            assert!(ld.factorised.is_ok() && lg.factorised.is_ok());
            if !cfg.reuse {
                cost_x = lg.cost;
                assert!(close(ld.cost, lg.cost), "{ld:?} {lg:?}");
                assert!(close(ld.max_gradient, lg.max_gradient), "{ld:?} {lg:?}");
            }
            let (td, tg) = if robust {
                (
                    back_sweep::<true>(&problem, &mut x_d, &mut ws_d, RobustHessian::Irls),
                    sweep::back_sweep::<true>(&problem, &x, &mut ws_g, RobustHessian::Irls),
                )
            } else {
                (
                    back_sweep::<false>(&problem, &mut x_d, &mut ws_d, RobustHessian::Irls),
                    sweep::back_sweep::<false>(&problem, &x, &mut ws_g, RobustHessian::Irls),
                )
            };
            // The robust decoupled sweep returns only the change: F(x + Δx) = F(x) + ΔF.
            let cost_d = if robust { cost_x + td.delta } else { td.cost };
            assert!(close(cost_d, tg.cost), "{variant:?} {round} {td:?} {tg:?}");
            cost_x = tg.cost;
            assert!(
                close(td.delta, tg.delta),
                "{variant:?} {round} {td:?} {tg:?}"
            );
            assert!(close(td.max_step, tg.max_step), "{td:?} {tg:?}");
            assert!(
                close(td.max_gradient, tg.max_gradient),
                "{variant:?} {round} {td:?} {tg:?}"
            );
            for (d, g) in ws_d.iter().zip(&ws_g) {
                assert!(close(d.dx.x, g.dx.x) && close(d.dx.y, g.dx.y));
                if robust {
                    // Parked terms: gradient in u, diagonal Hessian in the second column
                    // here, the upper triangle (m11, m12, m22) there.
                    assert!(close(d.u.x, g.u.x) && close(d.u.y, g.u.y));
                    assert!(close(d.gain.m12, g.gain.m11) && close(d.gain.m22, g.gain.m22));
                }
            }
            // The decoupled sweep moved its estimate to the trial point; `restore` undoes
            // that exactly.
            let mut back = x_d;
            restore(&mut back, &ws_d);
            assert_eq!(back, x);
            // ... and it is x + Δx exactly, as the general path's fold would make it.
            sweep::fold_step(&mut x, &ws_d);
            assert_eq!(x, x_d);
        }
    }
}
