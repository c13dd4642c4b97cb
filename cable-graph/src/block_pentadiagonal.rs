//! Block-pentadiagonal factorisation, solve and marginal covariances of a chain with bend
//! factors, all in O(n).
//!
//! # The system
//!
//! With bend factors ([`Bend`](crate::Bend), [`problem`](crate::problem) for the terms) each
//! node is coupled to the next two, and the normal equations `H Δx = −g` are block
//! pentadiagonal with 2×2 blocks:
//!
//! ```text
//!     ⎡ A₀   B₀   C₀             ⎤      Aᵢ = Σ K_u + Ω_{i−1} + Ωᵢ + Ψ_{i−2} + 4 Ψ_{i−1} + Ψᵢ
//! H = ⎢ B₀   A₁   B₁   C₁        ⎥      Bᵢ = −Ωᵢ − 2 Ψ_{i−1} − 2 Ψᵢ
//!     ⎢ C₀   B₁   A₂   B₂   ⋱    ⎥      Cᵢ = Ψᵢ
//!     ⎣      ⋱    ⋱    ⋱    ⋱    ⎦      (Ω between, Ψ bend informations; terms that exist)
//! ```
//!
//! all blocks symmetric.
//!
//! # Block LDLᵀ with two off-diagonal blocks, fused with the forward substitution
//!
//! Gaussian elimination from node 0 upwards. Eliminating node `i` changes only the rows of
//! nodes `i+1` and `i+2` (its only neighbours ahead), so `Cᵢ` is never changed and the
//! first off-diagonal block changes only by the fill `Fᵢ` of node `i − 1`:
//!
//! ```text
//! Dᵢ = Aᵢ + λ diag(Aᵢ) − B̃_{i−1}ᵀ G_{i−1} − C_{i−2} E_{i−2}
//! B̃ᵢ = Bᵢ − B̃_{i−1}ᵀ E_{i−1}                                      (the fill Fᵢ)
//! yᵢ = −gᵢ − B̃_{i−1}ᵀ u_{i−1} − C_{i−2} u_{i−2}
//! Gᵢ = Dᵢ⁻¹ B̃ᵢ,   Eᵢ = Dᵢ⁻¹ Cᵢ,   uᵢ = Dᵢ⁻¹ yᵢ
//! ```
//!
//! (`B̃ᵀ G = B̃ᵀ D⁻¹ B̃` and `C E = C D⁻¹ C` are symmetric, `B̃ᵀ E` in general is not), and the
//! back substitution runs downwards:
//!
//! ```text
//! Δx_{n−1} = u_{n−1},   Δx_{n−2} = u_{n−2} − G_{n−2} Δx_{n−1},
//! Δxᵢ = uᵢ − Gᵢ Δx_{i+1} − Eᵢ Δx_{i+2}
//! ```
//!
//! Every `Dᵢ` must be positive definite, which is exactly the condition for `H` to be
//! positive definite; the pivots are checked and factorised as in
//! [`block_tridiagonal`](crate::block_tridiagonal) (the same block arithmetic). Each
//! node stores `Gᵢ` and `uᵢ` in its [`NodeScratch`] and `Eᵢ` in its
//! [`BendScratch`]: O(n) time and memory, no dense matrix, no heap.
//!
//! The elimination is fused with the linearisation: at node `i` the factors that start there
//! (its unary factors, between `i`, bend `i`) are evaluated and their gradient and Hessian
//! terms added to the rows of nodes `i`, `i+1`, `i+2`, kept in registers as a window of three
//! rows; row `i` is then complete and is eliminated at once. The back substitution is fused
//! with the evaluation of the trial point in the same way, downwards (a node's gradient is
//! complete once the factors starting two nodes below it have been evaluated). One
//! iteration is two passes over the nodes, as for the tridiagonal problem, but in one
//! direction rather than from both ends: this is the simpler elimination, and a problem
//! without bend factors never reaches it.
//!
//! The passes are written once over the block arithmetic: two-lane diagonal blocks when every
//! information matrix is diagonal (`x` and `y` decouple into two scalar pentadiagonal systems,
//! as in [`block_tridiagonal`](crate::block_tridiagonal)), symmetric 2×2 blocks otherwise.
//!
//! # Marginal covariances
//!
//! The same factors give the blocks of `Σ = H⁻¹` within the band by one more pass downwards
//! (the banded inverse recursion `Σ = D⁻¹ L⁻¹ + (I − Lᵀ) Σ`, with `Lᵀ_{i,i+1} = Gᵢ`,
//! `Lᵀ_{i,i+2} = Eᵢ`):
//!
//! ```text
//! Σ_{i,i+1} = −Gᵢ Σ_{i+1,i+1} − Eᵢ Σ_{i+2,i+1}
//! Σ_{i,i+2} = −Gᵢ Σ_{i+1,i+2} − Eᵢ Σ_{i+2,i+2}
//! Σ_{i,i}   = Dᵢ⁻¹ − Gᵢ Σ_{i,i+1}ᵀ − Eᵢ Σ_{i,i+2}ᵀ
//! ```
//!
//! carrying `Σ_{i+1,i+1}`, `Σ_{i+1,i+2}`, `Σ_{i+2,i+2}` from node to node:
//! [`marginal_covariances`](crate::marginal_covariances) computes it for bent problems.
//!
//! # Example
//!
//! A straight prior of 20 nodes with one lateral observation in the middle: the between
//! factors alone would let the route step out to it and straight back (first differences),
//! the bend factors make it take a smooth arc.
//!
//! ```
//! use cable_graph::{
//!     Bend, BendScratch, Between, ChainProblem, NodeScratch, Solver, SolverConfig, Unary,
//!     Workspace, marginal_covariances,
//! };
//! use nalgebra::{Matrix2, Vector2};
//! let n = 20;
//! let between = vec![Between::isotropic(Vector2::new(1.0, 0.0), 0.5); n - 1];
//! let bend = vec![Bend::isotropic(Vector2::zeros(), 0.05); n - 2];
//! let mut unary: Vec<Unary> =
//!     (0..n).map(|i| Unary::isotropic(i, Vector2::new(i as f64, 0.0), 10.0)).collect();
//! unary.insert(11, Unary::isotropic(10, Vector2::new(10.0, 3.0), 0.5)); // sorted by node
//! let problem = ChainProblem::try_new_bent(n, &between, &bend, &unary)?;
//! let mut storage = vec![NodeScratch::ZERO; n];
//! let mut bend_storage = vec![BendScratch::ZERO; n];
//! let mut workspace = Workspace::with_bend(&mut storage, &mut bend_storage);
//! let mut nodes: Vec<Vector2<f64>> = (0..n).map(|i| Vector2::new(i as f64, 0.0)).collect();
//! let solver = Solver::try_new(SolverConfig::default())?;
//! let report = solver.solve(&problem, &mut nodes, &mut workspace)?;
//! assert_eq!(report.iterations, 1); // linear
//! // A smooth bump: the neighbours of node 10 move almost as far, the shape is concave.
//! assert!(nodes[10].y > nodes[9].y && nodes[9].y > nodes[8].y && nodes[8].y > 0.0);
//! assert!(nodes[10].y - nodes[9].y < nodes[9].y - nodes[8].y);
//! let mut covariance = vec![Matrix2::zeros(); n];
//! marginal_covariances(&problem, &nodes, &mut workspace, &mut covariance)?;
//! assert!(covariance[10].m22 < covariance[0].m22);
//! # Ok::<(), cable_graph::Error>(())
//! ```

use nalgebra::{Matrix2, Vector2};

use crate::algebra::{AbsMax, Sym2, V2};
use crate::kernel::{LogSum, RobustHessian};
use crate::problem::ChainProblem;
use crate::sweep::block::Block;
use crate::sweep::diag::Diag2;
use crate::sweep::full::Full2;
use crate::sweep::{
    Elimination, Linearised, NotPositiveDefinite, Passes, Trial, node_unary, restore, save_estimate,
};
use crate::workspace::{BendScratch, NodeScratch};

/// The block arithmetic of the pentadiagonal passes beyond [`Block`]'s: the first off-diagonal
/// block after elimination (`B̃ᵢ`) and the gains are general 2×2 blocks.
pub(crate) trait Band: Block {
    /// A general block: `B̃ᵢ`, `Gᵢ`, `Eᵢ`.
    type Mat: Copy;
    const ZERO_MAT: Self::Mat;
    /// A symmetric block as a general one.
    fn mat(s: Self::Sym) -> Self::Mat;
    fn mat_add(a: Self::Mat, b: Self::Mat) -> Self::Mat;
    fn mat_sub(a: Self::Mat, b: Self::Mat) -> Self::Mat;
    /// `k S`.
    fn scale(s: Self::Sym, k: f64) -> Self::Sym;
    /// `D⁻¹ M`.
    fn solve_mat(f: Self::Factor, m: Self::Mat) -> Self::Mat;
    /// `Mᵀ N`.
    fn tmul(m: Self::Mat, n: Self::Mat) -> Self::Mat;
    /// `Mᵀ N` for a product known to be symmetric (`Mᵀ D⁻¹ M`): its upper triangle.
    fn tmul_sym(m: Self::Mat, n: Self::Mat) -> Self::Sym;
    /// `M v`.
    fn mat_vec(m: Self::Mat, v: V2) -> V2;
    /// `Mᵀ v`.
    fn mat_t_vec(m: Self::Mat, v: V2) -> V2;
    /// Write `Gᵢ` and `Eᵢ`.
    fn store_gains(node: &mut NodeScratch, bend: &mut BendScratch, g: Self::Mat, e: Self::Mat);
    /// `(Gᵢ, Eᵢ)` as stored.
    fn gains(node: &NodeScratch, bend: &BendScratch) -> (Self::Mat, Self::Mat);
}

impl Band for Diag2 {
    /// The diagonal, as for the symmetric blocks.
    type Mat = V2;
    const ZERO_MAT: V2 = V2::ZERO;
    #[inline(always)]
    fn mat(s: V2) -> V2 {
        s
    }
    #[inline(always)]
    fn mat_add(a: V2, b: V2) -> V2 {
        a.add(b)
    }
    #[inline(always)]
    fn mat_sub(a: V2, b: V2) -> V2 {
        a.sub(b)
    }
    #[inline(always)]
    fn scale(s: V2, k: f64) -> V2 {
        s.scale(k)
    }
    #[inline(always)]
    fn solve_mat(rd: V2, m: V2) -> V2 {
        m.mul(rd)
    }
    #[inline(always)]
    fn tmul(m: V2, n: V2) -> V2 {
        m.mul(n)
    }
    #[inline(always)]
    fn tmul_sym(m: V2, n: V2) -> V2 {
        m.mul(n)
    }
    #[inline(always)]
    fn mat_vec(m: V2, v: V2) -> V2 {
        m.mul(v)
    }
    #[inline(always)]
    fn mat_t_vec(m: V2, v: V2) -> V2 {
        m.mul(v)
    }
    #[inline(always)]
    fn store_gains(node: &mut NodeScratch, bend: &mut BendScratch, g: V2, e: V2) {
        node.gain.m11 = g.x;
        node.gain.m21 = g.y;
        bend.gain.m11 = e.x;
        bend.gain.m21 = e.y;
    }
    #[inline(always)]
    fn gains(node: &NodeScratch, bend: &BendScratch) -> (V2, V2) {
        (
            V2 {
                x: node.gain.m11,
                y: node.gain.m21,
            },
            V2 {
                x: bend.gain.m11,
                y: bend.gain.m21,
            },
        )
    }
}

impl Band for Full2 {
    type Mat = Matrix2<f64>;
    const ZERO_MAT: Matrix2<f64> = Matrix2::new(0.0, 0.0, 0.0, 0.0);
    #[inline(always)]
    fn mat(s: Sym2) -> Matrix2<f64> {
        s.to_matrix()
    }
    #[inline(always)]
    fn mat_add(a: Matrix2<f64>, b: Matrix2<f64>) -> Matrix2<f64> {
        Matrix2::new(a.m11 + b.m11, a.m12 + b.m12, a.m21 + b.m21, a.m22 + b.m22)
    }
    #[inline(always)]
    fn mat_sub(a: Matrix2<f64>, b: Matrix2<f64>) -> Matrix2<f64> {
        Matrix2::new(a.m11 - b.m11, a.m12 - b.m12, a.m21 - b.m21, a.m22 - b.m22)
    }
    #[inline(always)]
    fn scale(s: Sym2, k: f64) -> Sym2 {
        s.scale(k)
    }
    #[inline(always)]
    fn solve_mat(f: Self::Factor, m: Matrix2<f64>) -> Matrix2<f64> {
        // Column by column.
        let c1 = Full2::solve(f, V2 { x: m.m11, y: m.m21 });
        let c2 = Full2::solve(f, V2 { x: m.m12, y: m.m22 });
        Matrix2::new(c1.x, c2.x, c1.y, c2.y)
    }
    #[inline(always)]
    fn tmul(m: Matrix2<f64>, n: Matrix2<f64>) -> Matrix2<f64> {
        Matrix2::new(
            m.m11 * n.m11 + m.m21 * n.m21,
            m.m11 * n.m12 + m.m21 * n.m22,
            m.m12 * n.m11 + m.m22 * n.m21,
            m.m12 * n.m12 + m.m22 * n.m22,
        )
    }
    #[inline(always)]
    fn tmul_sym(m: Matrix2<f64>, n: Matrix2<f64>) -> Sym2 {
        Sym2 {
            a: m.m11 * n.m11 + m.m21 * n.m21,
            b: m.m11 * n.m12 + m.m21 * n.m22,
            c: m.m12 * n.m12 + m.m22 * n.m22,
        }
    }
    #[inline(always)]
    fn mat_vec(m: Matrix2<f64>, v: V2) -> V2 {
        V2 {
            x: m.m11 * v.x + m.m12 * v.y,
            y: m.m21 * v.x + m.m22 * v.y,
        }
    }
    #[inline(always)]
    fn mat_t_vec(m: Matrix2<f64>, v: V2) -> V2 {
        V2 {
            x: m.m11 * v.x + m.m21 * v.y,
            y: m.m12 * v.x + m.m22 * v.y,
        }
    }
    #[inline(always)]
    fn store_gains(
        node: &mut NodeScratch,
        bend: &mut BendScratch,
        g: Matrix2<f64>,
        e: Matrix2<f64>,
    ) {
        node.gain = g;
        bend.gain = e;
    }
    #[inline(always)]
    fn gains(node: &NodeScratch, bend: &BendScratch) -> (Matrix2<f64>, Matrix2<f64>) {
        (node.gain, bend.gain)
    }
}

/// The pentadiagonal passes with block type `B`, over both storages (`n` entries each).
pub(crate) struct Pentadiagonal<'w, B> {
    ws: &'w mut [NodeScratch],
    bend: &'w mut [BendScratch],
    block: core::marker::PhantomData<fn() -> B>,
}

impl<'w, B> Pentadiagonal<'w, B> {
    pub(crate) fn new(ws: &'w mut [NodeScratch], bend: &'w mut [BendScratch]) -> Self {
        Pentadiagonal {
            ws,
            bend,
            block: core::marker::PhantomData,
        }
    }
}

impl<B: Band> Passes for Pentadiagonal<'_, B> {
    /// Every elimination evaluates its unary factors itself.
    const PARKS: bool = false;
    fn eliminate<const ROBUST: bool>(
        &mut self,
        problem: &ChainProblem<'_>,
        x: &[Vector2<f64>],
        cfg: &Elimination,
    ) -> Linearised {
        eliminate::<B, false, ROBUST>(problem, x, self.ws, self.bend, cfg)
    }
    fn predicted_step(&self) -> f64 {
        predicted_step::<B>(self.ws, self.bend)
    }
    fn back<const ROBUST: bool>(
        &mut self,
        problem: &ChainProblem<'_>,
        x: &mut [Vector2<f64>],
        hessian: RobustHessian,
        cost: f64,
    ) -> Trial {
        back::<B, ROBUST>(problem, x, self.ws, self.bend, hessian, cost)
    }
    fn restore(&self, x: &mut [Vector2<f64>]) {
        restore(x, self.ws);
    }
}

/// One row of `H` and `−g` still being assembled (the window of the elimination).
struct Row<B: Band> {
    /// Gradient `gᵢ` so far.
    g: V2,
    /// Hessian block `Aᵢ` so far (factor terms only).
    a: B::Sym,
    /// `B̃_{i−1}ᵀ G_{i−1} + C_{i−2} E_{i−2}`, subtracted from the damped `Aᵢ`.
    schur: B::Sym,
    /// `B̃_{i−1}ᵀ u_{i−1} + C_{i−2} u_{i−2}`, subtracted from `−gᵢ`.
    y: V2,
    /// `Bᵢ` so far (factor terms only).
    next: B::Sym,
    /// The fill `B̃_{i−1}ᵀ E_{i−1}`, subtracted from `Bᵢ`.
    fill: B::Mat,
}

impl<B: Band> Clone for Row<B> {
    #[inline(always)]
    fn clone(&self) -> Self {
        *self
    }
}
impl<B: Band> Copy for Row<B> {}

impl<B: Band> Row<B> {
    #[inline(always)]
    fn empty() -> Self {
        Row {
            g: V2::ZERO,
            a: B::ZERO,
            schur: B::ZERO,
            y: V2::ZERO,
            next: B::ZERO,
            fill: B::ZERO_MAT,
        }
    }
}

/// The residual of bend `f` at `(p0, p1, p2)`: `b = p2 − 2 p1 + p0 − κ`.
#[inline(always)]
fn bend_residual(p0: V2, p1: V2, p2: V2, kappa: &Vector2<f64>) -> V2 {
    p2.sub(p1.add(p1)).add(p0).sub(V2::from_vector(kappa))
}

/// `Dᵢ⁻¹` parked for the marginal recursion in the `dx` and `u` slots (which it does not
/// otherwise use), as the tridiagonal elimination does.
#[inline(always)]
fn store_inverse(node: &mut NodeScratch, d_inv: Sym2) {
    node.dx = Vector2::new(d_inv.a, d_inv.b);
    node.u = Vector2::new(d_inv.c, 0.0);
}

/// Sweep 1 (module docs): linearise at `x` and eliminate from node 0 upwards. With
/// `MARGINALS`, no right-hand side is formed and each `Dᵢ⁻¹` is parked instead. `ROBUST` must
/// be `problem.is_robust()`, `B` [`Diag2`] only for a diagonal problem; the unary factors are
/// sorted (bent problems are). `x` is only read.
pub(crate) fn eliminate<B: Band, const MARGINALS: bool, const ROBUST: bool>(
    problem: &ChainProblem<'_>,
    x: &[Vector2<f64>],
    ws: &mut [NodeScratch],
    bend_ws: &mut [BendScratch],
    cfg: &Elimination,
) -> Linearised {
    let newton = cfg.hessian == RobustHessian::Newton;
    let one_plus_lambda = 1.0 + cfg.lambda;
    let (between, bend) = (problem.between(), problem.bend());
    let mut cursor = problem.unary();
    let mut sum = V2::ZERO;
    let mut log = LogSum::ZERO;
    let mut gradient = AbsMax::ZERO;
    let mut pivots = B::PIVOTS;
    let (mut r0, mut r1, mut r2) = (Row::<B>::empty(), Row::<B>::empty(), Row::<B>::empty());
    for (i, ((node, bs), xi)) in ws.iter_mut().zip(bend_ws.iter_mut()).zip(x).enumerate() {
        let p0 = V2::from_vector(xi);
        let p1 = x.get(i + 1).map(V2::from_vector);
        let p2 = x.get(i + 2).map(V2::from_vector);
        let t = node_unary::<B, ROBUST, true, false>(
            &mut cursor,
            &mut log,
            true,
            i,
            p0,
            p0,
            V2::ZERO,
            newton,
        );
        sum = sum.add(t.rho);
        r0.g = r0.g.add(t.g);
        r0.a = B::add(r0.a, t.a);
        // Between i on (i, i+1): r = x_{i+1} − x_i − δ, ∂/∂x_i = −Ω r, ∂/∂x_{i+1} = +Ω r.
        if let (Some(f), Some(p1)) = (between.get(i), p1) {
            let omega = B::information(&f.information);
            let r = p1.sub(p0).sub(V2::from_vector(&f.delta));
            let wr = B::mul(omega, r);
            sum = sum.add(r.mul(wr));
            r0.g = r0.g.sub(wr);
            r1.g = r1.g.add(wr);
            r0.a = B::add(r0.a, omega);
            r1.a = B::add(r1.a, omega);
            r0.next = B::sub(r0.next, omega);
        }
        // Bend i on (i, i+1, i+2), Jacobian (I, −2I, I) (problem module docs).
        let mut c = B::ZERO;
        if let (Some(f), Some(p1), Some(p2)) = (bend.get(i), p1, p2) {
            let psi = B::information(&f.information);
            let b = bend_residual(p0, p1, p2, &f.kappa);
            let wb = B::mul(psi, b);
            sum = sum.add(b.mul(wb));
            r0.g = r0.g.add(wb);
            r1.g = r1.g.sub(wb.add(wb));
            r2.g = r2.g.add(wb);
            let two = B::scale(psi, 2.0);
            r0.a = B::add(r0.a, psi);
            r1.a = B::add(r1.a, B::scale(psi, 4.0));
            r2.a = B::add(r2.a, psi);
            r0.next = B::sub(r0.next, two);
            r1.next = B::sub(r1.next, two);
            c = psi;
        }
        // Row i is complete: eliminate node i.
        gradient.push(r0.g);
        let d = B::damp(r0.a, one_plus_lambda, r0.schur);
        B::push_pivot(&mut pivots, d);
        let factor = B::factor(d);
        let b_tilde = B::mat_sub(B::mat(r0.next), r0.fill);
        let c_mat = B::mat(c);
        let gain = B::solve_mat(factor, b_tilde);
        let gain2 = B::solve_mat(factor, c_mat);
        r1.schur = B::add(r1.schur, B::tmul_sym(b_tilde, gain));
        r1.fill = B::mat_add(r1.fill, B::tmul(b_tilde, gain2));
        r2.schur = B::add(r2.schur, B::tmul_sym(c_mat, gain2));
        B::store_gains(node, bs, gain, gain2);
        if MARGINALS {
            store_inverse(node, B::inverse(factor));
        } else {
            let u = B::solve(factor, V2::ZERO.sub(r0.g).sub(r0.y));
            r1.y = r1.y.add(B::mat_t_vec(b_tilde, u));
            r2.y = r2.y.add(B::mul(c, u));
            node.u = u.to_vector();
        }
        r0 = r1;
        r1 = r2;
        r2 = Row::empty();
    }
    let ok = B::pivots_ok(&pivots);
    Linearised {
        cost: 0.5 * (sum.total() + log.get()),
        max_gradient: gradient.get(),
        factorised: if ok { Ok(()) } else { Err(NotPositiveDefinite) },
    }
}

/// A node's step, trial position and trial gradient so far, carried down the back
/// substitution.
#[derive(Clone, Copy)]
struct Above {
    dx: V2,
    p: V2,
    g: V2,
}

/// Sweep 2 (module docs): back substitution from node `n − 1` down, moving `x` to the trial
/// point in place (the old estimate in each node's `dx` slot, for
/// [`restore`](crate::sweep::restore)) and evaluating it there. `cost` is `F(x)`; with
/// `ROBUST` the trial cost is `F(x) + ΔF`, `ΔF` summed factor by factor, as in
/// [`sweep`](crate::sweep):
///
/// ```text
/// rᵀΩr − r_oldᵀΩr_old = Δrᵀ (2 Ω r − Ω Δr)      (r a between or bend residual at the trial point)
/// ```
pub(crate) fn back<B: Band, const ROBUST: bool>(
    problem: &ChainProblem<'_>,
    x: &mut [Vector2<f64>],
    ws: &mut [NodeScratch],
    bend_ws: &[BendScratch],
    hessian: RobustHessian,
    cost: f64,
) -> Trial {
    let newton = hessian == RobustHessian::Newton;
    let n = x.len();
    let (between, bend) = (problem.between(), problem.bend());
    let mut cursor = problem.unary();
    let mut sum = V2::ZERO;
    let mut delta = V2::ZERO;
    let mut log = LogSum::ZERO;
    let mut gradient = AbsMax::ZERO;
    let mut step = AbsMax::ZERO;
    let none = Above {
        dx: V2::ZERO,
        p: V2::ZERO,
        g: V2::ZERO,
    };
    // Nodes i+1 and i+2.
    let (mut a1, mut a2) = (none, none);
    let nodes = x.iter_mut().zip(ws.iter_mut()).zip(bend_ws).enumerate();
    for (i, ((estimate, node), bs)) in nodes.rev() {
        // Δxᵢ = uᵢ − Gᵢ Δx_{i+1} − Eᵢ Δx_{i+2} (the gains of the last two nodes are zero).
        let (gain, gain2) = B::gains(node, bs);
        let dx = V2::from_vector(&node.u)
            .sub(B::mat_vec(gain, a1.dx))
            .sub(B::mat_vec(gain2, a2.dx));
        step.push(dx);
        let x_old = V2::from_vector(estimate);
        let p = x_old.add(dx);
        *estimate = p.to_vector();
        save_estimate(node, x_old);
        let t = node_unary::<B, ROBUST, false, ROBUST>(
            &mut cursor,
            &mut log,
            false,
            i,
            p,
            x_old,
            dx,
            newton,
        );
        sum = sum.add(t.rho);
        delta = delta.add(t.delta);
        let mut g = t.g;
        if let Some(f) = between.get(i) {
            let omega = B::information(&f.information);
            let r = a1.p.sub(p).sub(V2::from_vector(&f.delta));
            let wr = B::mul(omega, r);
            if ROBUST {
                let dr = a1.dx.sub(dx);
                delta = delta.add(dr.mul(wr.add(wr).sub(B::mul(omega, dr))));
            } else {
                sum = sum.add(r.mul(wr));
            }
            g = g.sub(wr);
            a1.g = a1.g.add(wr);
        }
        if let Some(f) = bend.get(i) {
            let psi = B::information(&f.information);
            let b = bend_residual(p, a1.p, a2.p, &f.kappa);
            let wb = B::mul(psi, b);
            if ROBUST {
                let db = a2.dx.sub(a1.dx.add(a1.dx)).add(dx);
                delta = delta.add(db.mul(wb.add(wb).sub(B::mul(psi, db))));
            } else {
                sum = sum.add(b.mul(wb));
            }
            g = g.add(wb);
            a1.g = a1.g.sub(wb.add(wb));
            a2.g = a2.g.add(wb);
        }
        // Node i+2 is in no factor that starts below i: its gradient is complete.
        if i + 2 < n {
            gradient.push(a2.g);
        }
        a2 = a1;
        a1 = Above { dx, p, g };
    }
    // Nodes 1 and 0 (n ≥ 2).
    gradient.push(a2.g);
    gradient.push(a1.g);
    let log = log.get();
    let delta = 0.5 * (delta.total() + log);
    Trial {
        cost: if ROBUST {
            cost + delta
        } else {
            0.5 * (sum.total() + log)
        },
        delta,
        max_gradient: gradient.get(),
        max_step: step.get(),
    }
}

/// The largest step component the elimination's results give, without taking the step
/// (the back substitution of the module docs alone). NaN if any is NaN or infinite.
fn predicted_step<B: Band>(ws: &[NodeScratch], bend_ws: &[BendScratch]) -> f64 {
    let mut step = AbsMax::ZERO;
    let (mut dx1, mut dx2) = (V2::ZERO, V2::ZERO);
    for (node, bs) in ws.iter().zip(bend_ws).rev() {
        let (gain, gain2) = B::gains(node, bs);
        let dx = V2::from_vector(&node.u)
            .sub(B::mat_vec(gain, dx1))
            .sub(B::mat_vec(gain2, dx2));
        step.push(dx);
        dx2 = dx1;
        dx1 = dx;
    }
    step.get()
}

/// The marginal covariances `Σᵢᵢ` of a bent problem (module docs), into `out` (`n` entries,
/// like both storages), with the IRLS Hessian at `x`. `Err` if the Hessian is not positive
/// definite there (`out` is then unchanged).
pub(crate) fn marginals(
    problem: &ChainProblem<'_>,
    x: &[Vector2<f64>],
    ws: &mut [NodeScratch],
    bend_ws: &mut [BendScratch],
    out: &mut [Matrix2<f64>],
) -> Result<(), NotPositiveDefinite> {
    let cfg = Elimination {
        lambda: 0.0,
        hessian: RobustHessian::Irls,
        reuse: false,
    };
    // Full blocks: the recursion reads the gains as matrices.
    let lin = if problem.is_robust() {
        eliminate::<Full2, true, true>(problem, x, ws, bend_ws, &cfg)
    } else {
        eliminate::<Full2, true, false>(problem, x, ws, bend_ws, &cfg)
    };
    if !lin.cost.is_finite() || lin.factorised.is_err() {
        return Err(NotPositiveDefinite);
    }
    let zero = Matrix2::zeros();
    // Σ_{i+1,i+1}, Σ_{i+1,i+2}, Σ_{i+2,i+2}.
    let (mut s11, mut s12, mut s22) = (zero, zero, zero);
    for ((node, bs), o) in ws.iter().zip(bend_ws.iter()).zip(out.iter_mut()).rev() {
        let (gain, gain2) = <Full2 as Band>::gains(node, bs);
        let d_inv = crate::sweep::stored_inverse(node).to_matrix();
        // Σ_{i,i+1} = −G Σ_{i+1,i+1} − E Σ_{i+2,i+1},  Σ_{i,i+2} = −G Σ_{i+1,i+2} − E Σ_{i+2,i+2}
        let s01 = -(gain * s11 + gain2 * s12.transpose());
        let s02 = -(gain * s12 + gain2 * s22);
        // Σ_{i,i} = D⁻¹ − G Σ_{i,i+1}ᵀ − E Σ_{i,i+2}ᵀ, symmetric: its upper triangle.
        let s00 = d_inv - gain * s01.transpose() - gain2 * s02.transpose();
        let s00 = Sym2::from_matrix(&s00).to_matrix();
        *o = s00;
        // Node i is the next one's i+1.
        s22 = s11;
        s12 = s01;
        s11 = s00;
    }
    Ok(())
}
