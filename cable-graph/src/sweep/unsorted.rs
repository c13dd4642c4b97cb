//! The scatter passes for unsorted unary factors (block types with [`Block::UNSORTED`]).
//!
//! The sweeps meet each node's unary factors with a cursor over a sorted slice. Unsorted
//! factors are evaluated in passes of their own instead: one before the elimination, which
//! accumulates each node's unary terms into its parked slots (where the elimination reads
//! them, as it reads the terms that a robust back substitution parks), and one after the back
//! substitution, which evaluates them at the trial point and assembles the gradients.

use nalgebra::Vector2;

use super::Elimination;
use super::block::{Block, Terms};
use crate::algebra::{AbsMax, V2};
use crate::kernel::{LogSum, RobustHessian};
use crate::problem::ChainProblem;
use crate::workspace::NodeScratch;

/// Before the elimination: accumulate each node's unary gradient and Hessian into its parked
/// slots ([`Block::park`]). Returns `Σ ρ` in lanes, and the Cauchy kernels' part of it.
pub(super) fn scatter_for_elimination<B: Block, const ROBUST: bool>(
    problem: &ChainProblem<'_>,
    x: &[Vector2<f64>],
    ws: &mut [NodeScratch],
    cfg: &Elimination,
) -> (V2, f64) {
    let zero = Terms {
        g: V2::ZERO,
        a: B::ZERO,
        rho: V2::ZERO,
        delta: V2::ZERO,
    };
    for node in ws.iter_mut() {
        B::park(node, &zero);
    }
    let newton = cfg.hessian == RobustHessian::Newton;
    let mut rho = V2::ZERO;
    let mut log = LogSum::ZERO;
    for f in problem.unary() {
        // Validated at construction: every index is in range.
        if let (Some(node), Some(xk)) = (ws.get_mut(f.node), x.get(f.node)) {
            let p = V2::from_vector(xk);
            let mut t = B::parked(node);
            B::add_unary::<ROBUST, true, false>(&mut t, &mut log, f, p, p, V2::ZERO, newton);
            rho = rho.add(t.rho);
            B::park(node, &t);
        }
    }
    (rho, log.get())
}

/// After the back substitution, which moved `x` to the trial point and left each node's old
/// estimate in `dx`, its own between contribution `Ω r` in `u`, `gain`'s first column zeroed
/// and its step in `gain`'s second column: scatter the unary terms at the trial point
/// (gradient into `gain`'s first column), then assemble each node's gradient and return
/// `(Σ ρ, Σ Δρ, max |g|)` (sums in lanes; `ρ` only without `ROBUST`, as in the sweep; the
/// Cauchy kernels' part into `log`).
pub(super) fn scatter_after_back_sweep<B: Block, const ROBUST: bool>(
    problem: &ChainProblem<'_>,
    x: &[Vector2<f64>],
    ws: &mut [NodeScratch],
    newton: bool,
    log: &mut LogSum,
) -> (V2, V2, f64) {
    let mut t = Terms {
        g: V2::ZERO,
        a: B::ZERO,
        rho: V2::ZERO,
        delta: V2::ZERO,
    };
    for f in problem.unary() {
        if let (Some(node), Some(xk)) = (ws.get_mut(f.node), x.get(f.node)) {
            let p = V2::from_vector(xk);
            let x_old = V2::from_vector(&node.dx);
            let dx = V2 {
                x: node.gain.m12,
                y: node.gain.m22,
            };
            let g_before = t.g;
            B::add_unary::<ROBUST, false, ROBUST>(&mut t, log, f, p, x_old, dx, newton);
            let g = t.g.sub(g_before);
            node.gain.m11 += g.x;
            node.gain.m21 += g.y;
        }
    }
    // gᵢ = unaryᵢ − Ω rᵢ (own factor, towards the middle) + the factors of the outer
    // neighbours pointing at i: node i−1 if it is on the lower side, i+1 if on the upper.
    let m = ws.len() / 2;
    let mut max_gradient = AbsMax::ZERO;
    for (i, node) in ws.iter().enumerate() {
        let mut g = Vector2::new(node.gain.m11, node.gain.m21) - node.u;
        if i <= m
            && let Some(prev) = i.checked_sub(1).and_then(|j| ws.get(j))
        {
            g += prev.u;
        }
        if i >= m
            && let Some(next) = ws.get(i + 1)
        {
            g += next.u;
        }
        max_gradient.push(V2::from_vector(&g));
    }
    (t.rho, t.delta, max_gradient.get())
}
