//! Unit tests of the sweeps with diagonal blocks against the sweeps with full blocks, on the
//! same diagonal problems.

use nalgebra::Vector2;

use super::block::Block;
use super::diag::Diag2;
use super::full::Full2;
use super::{Elimination, back_sweep, eliminate_sweep, restore};
use crate::algebra::{Sym2, V2};
use crate::bench_problem::{self, Variant};
use crate::kernel::RobustHessian;
use crate::problem::ChainProblem;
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

fn close_v(a: V2, b: V2) -> bool {
    close(a.x, b.x) && close(a.y, b.y)
}

fn close_vec(a: &Vector2<f64>, b: &Vector2<f64>) -> bool {
    close(a.x, b.x) && close(a.y, b.y)
}

/// The two sweeps with block type `B` from `x`, moving `x` to the trial point; `cost` is
/// `F(x)` when the elimination does not evaluate it (parked terms).
fn iteration<B: Block, const ROBUST: bool>(
    problem: &ChainProblem<'_>,
    x: &mut [Vector2<f64>],
    ws: &mut [NodeScratch],
    cfg: &Elimination,
    cost: f64,
) -> (super::Linearised, super::Trial) {
    let lin = eliminate_sweep::<B, false, ROBUST>(problem, x, ws, cfg);
    let cost = if cfg.reuse { cost } else { lin.cost };
    let trial = back_sweep::<B, ROBUST>(problem, x, ws, RobustHessian::Irls, cost);
    (lin, trial)
}

/// One iteration of both sweeps with diagonal and with full blocks, from the same point, with
/// the IRLS Hessian (the one both block types share exactly), twice: the second elimination
/// reads the parked terms.
#[test]
fn diagonal_blocks_agree_with_full_blocks() {
    for variant in [Variant::Linear, Variant::Robust] {
        let b = bench(variant);
        let problem = ChainProblem::try_new(N, &b.between, &b.unary).unwrap();
        assert!(problem.is_diagonal() && problem.is_sorted());
        let robust = problem.is_robust();
        let mut x_f = b.x0;
        let mut x_d = b.x0;
        let mut ws_d = [NodeScratch::ZERO; N];
        let mut ws_f = [NodeScratch::ZERO; N];
        let mut cost_x = f64::NAN;
        for round in 0..2 {
            let cfg = Elimination {
                lambda: 0.25,
                hessian: RobustHessian::Irls,
                reuse: robust && round > 0,
            };
            let x_before = x_f;
            let ((ld, td), (lf, tf)) = if robust {
                (
                    iteration::<Diag2, true>(&problem, &mut x_d, &mut ws_d, &cfg, cost_x),
                    iteration::<Full2, true>(&problem, &mut x_f, &mut ws_f, &cfg, cost_x),
                )
            } else {
                (
                    iteration::<Diag2, false>(&problem, &mut x_d, &mut ws_d, &cfg, cost_x),
                    iteration::<Full2, false>(&problem, &mut x_f, &mut ws_f, &cfg, cost_x),
                )
            };
            assert!(ld.factorised.is_ok() && lf.factorised.is_ok());
            if cfg.reuse {
                assert!(ld.cost.is_nan() && lf.cost.is_nan());
            } else {
                assert!(close(ld.cost, lf.cost), "{ld:?} {lf:?}");
                assert!(close(ld.max_gradient, lf.max_gradient), "{ld:?} {lf:?}");
            }
            assert!(close(td.cost, tf.cost), "{variant:?} {round} {td:?} {tf:?}");
            assert!(
                close(td.delta, tf.delta),
                "{variant:?} {round} {td:?} {tf:?}"
            );
            assert!(close(td.max_step, tf.max_step), "{td:?} {tf:?}");
            assert!(
                close(td.max_gradient, tf.max_gradient),
                "{variant:?} {round} {td:?} {tf:?}"
            );
            if robust {
                // The cost change agrees with the cost recomputed at the trial point.
                let direct = problem.cost(&x_f).unwrap();
                assert!(close(tf.cost, direct), "{} {direct}", tf.cost);
            } else {
                assert_eq!(td.delta, 0.0);
            }
            // Both moved to the same trial point, and keep the same old estimate.
            for ((d, f), (pd, pf)) in ws_d.iter().zip(&ws_f).zip(x_d.iter().zip(&x_f)) {
                assert!(close_vec(pd, pf), "{pd} {pf}");
                assert!(close_vec(&d.dx, &f.dx));
                if robust {
                    // The parked terms, each in its block type's slots.
                    let (pd, pf) = (Diag2::parked(d), Full2::parked(f));
                    assert!(close_v(pd.g, pf.g));
                    assert!(close(pd.a.x, pf.a.a) && close(pd.a.y, pf.a.c));
                    assert_eq!(pf.a.b, 0.0);
                }
            }
            // `restore` undoes the move exactly.
            let mut back = x_f;
            restore(&mut back, &ws_f);
            assert_eq!(back, x_before);
            cost_x = tf.cost;
        }
    }
}

/// The inverses of the pivots, as the marginal covariances use them, agree between the block
/// types (the marginals themselves always use full blocks).
#[test]
fn pivot_inverses_agree() {
    let d = V2 { x: 3.0, y: 0.5 };
    let full = Full2::inverse(Full2::factor(Sym2 {
        a: d.x,
        b: 0.0,
        c: d.y,
    }));
    let diag = Diag2::inverse(Diag2::factor(d));
    assert!(close(full.a, diag.a) && close(full.c, diag.c));
    assert_eq!(full.b, 0.0);
    assert_eq!(diag.b, 0.0);
}
