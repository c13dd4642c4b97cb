//! Sweep 1 of an iteration: linearise and eliminate, from both ends towards the middle.
//!
//! At each node the sweep evaluates its unary factors and the between factor towards the
//! middle, forms `gᵢ` and `Aᵢ` in registers (the contribution of the between factor on the
//! outer side arrives as a carry from the previous step), and eliminates the node at once
//! ([`block_tridiagonal`](crate::block_tridiagonal) has the recursion). Only `Gᵢ` and `uᵢ`
//! are stored: `A` and `g` never reach memory.
//!
//! # One step, in the order it is computed
//!
//! For the outermost remaining node `i` of a side, with inner neighbour `j = i ± 1`, between
//! factor `(δ, Ω)` towards it, and carry `(Ω r, Ω, Ω G, u)` of the outer neighbour:
//!
//! ```text
//! r = x_j − x_i ∓ δ                     (− on the lower side, where r = eᵢ; + on the upper)
//! gᵢ = unaryᵢ + (Ω r)_outer − Ω r
//! D = (unary Aᵢ + Ω_outer + Ω)(1 + λ on the diagonal) − (Ω G)_outer
//! Gᵢ = D⁻¹ Ω,   (Ω G)ᵢ = Ω D⁻¹ Ω,   uᵢ = D⁻¹ (Ω_outer u_outer − gᵢ)
//! ```
//!
//! How `D` is factorised and the products formed is the block type's
//! ([`Full2`](super::full::Full2): adj/det with one reciprocal per node;
//! [`Diag2`](super::diag::Diag2): two reciprocals, lane by lane).
//!
//! # Both ends at once
//!
//! The two ends are independent recurrences with identical arithmetic: the step is written
//! once ([`step`]) and the loop takes one step of each end per turn, so that the processor
//! overlaps their latencies (the division above all). The lower end has at most one node
//! more than the upper; it takes that step alone after the loop. The running totals (cost,
//! gradient norm, pivot checks) are shared by both ends: fewer live registers than a set per
//! end, and the additions are off the critical path of the recurrences.

use nalgebra::Vector2;

use super::block::{Block, Terms};
use super::unsorted::scatter_for_elimination;
use super::{Elimination, Linearised, NotPositiveDefinite, halves, node_unary};
use crate::algebra::{AbsMax, Sym2, V2};
use crate::factors::{Between, Unary};
use crate::kernel::{LogSum, RobustHessian};
use crate::problem::ChainProblem;
use crate::workspace::NodeScratch;

/// Carry of an elimination from one node to the next towards the middle.
struct Carry<B: Block> {
    /// The outer between factor's gradient contribution `Ω r` to this node.
    wr: V2,
    /// The outer between factor's information `Ω`.
    omega: B::Sym,
    /// `Ω G` of the outer node (`Ω D⁻¹ Ω`).
    coupling: B::Sym,
    /// `u` of the outer node.
    u: V2,
}

impl<B: Block> Clone for Carry<B> {
    #[inline(always)]
    fn clone(&self) -> Self {
        *self
    }
}
impl<B: Block> Copy for Carry<B> {}

impl<B: Block> Carry<B> {
    /// Before the outermost node: no outer factor.
    #[inline(always)]
    fn start() -> Self {
        Carry {
            wr: V2::ZERO,
            omega: B::ZERO,
            coupling: B::ZERO,
            u: V2::ZERO,
        }
    }
}

/// Running totals of an elimination, shared by both chain ends (module docs).
struct Totals<B: Block> {
    /// `Σ eᵀWe` (twice the cost), in lanes (see [`Terms`]), but for the Cauchy kernels' part.
    sum: V2,
    /// The Cauchy kernels' part of twice the cost.
    log: LogSum,
    gradient: AbsMax,
    pivots: B::Pivots,
}

/// One elimination step of one chain end (module docs): `r` is the residual of the between
/// factor `omega` towards the middle. Returns `Gᵢ`, `uᵢ` (zero with `MARGINALS`) and the
/// factorised pivot. Without `EVALUATE`, the cost and the gradient norm are not accumulated.
#[inline(always)]
fn step<B: Block, const MARGINALS: bool, const EVALUATE: bool>(
    t: &Terms<B::Sym>,
    omega: B::Sym,
    r: V2,
    one_plus_lambda: f64,
    carry: &mut Carry<B>,
    totals: &mut Totals<B>,
) -> (B::Gain, V2, B::Factor) {
    let outer = *carry;
    let wr = B::mul(omega, r);
    // ∂/∂xᵢ of the inner factor is −Ω r; the outer factor's +Ω r arrives in the carry.
    let g = t.g.add(outer.wr).sub(wr);
    if EVALUATE {
        totals.sum = totals.sum.add(r.mul(wr)).add(t.rho);
        totals.gradient.push(g);
    }
    let a = B::add(B::add(t.a, outer.omega), omega);
    let d = B::damp(a, one_plus_lambda, outer.coupling);
    // Once a pivot fails, the rest are meaningless but harmless (the sweep only goes on to
    // finish the cost and the gradient).
    B::push_pivot(&mut totals.pivots, d);
    let f = B::factor(d);
    let (gain, coupling) = B::gain(f, omega);
    carry.wr = wr;
    carry.omega = omega;
    carry.coupling = coupling;
    if MARGINALS {
        (gain, V2::ZERO, f)
    } else {
        // u = D⁻¹ (Ω_outer u_outer − g)
        let u = B::solve(f, B::mul(outer.omega, outer.u).sub(g));
        carry.u = u;
        (gain, u, f)
    }
}

/// The marginal computation needs `Dᵢ⁻¹` per node but no step: it is parked in the `dx` and
/// `u` slots, which that computation does not otherwise use.
#[inline(always)]
fn store_inverse(node: &mut NodeScratch, d_inv: Sym2) {
    node.dx = Vector2::new(d_inv.a, d_inv.b);
    node.u = Vector2::new(d_inv.c, 0.0);
}

/// The inverse parked by [`store_inverse`].
#[inline(always)]
pub(crate) fn stored_inverse(node: &NodeScratch) -> Sym2 {
    Sym2 {
        a: node.dx.x,
        b: node.dx.y,
        c: node.u.x,
    }
}

/// One end's cursor over its sorted unary factors.
struct Cursor<'p> {
    /// Its remaining sorted unary factors, outermost node's at the front (lower end) or back.
    unary: &'p [Unary],
    /// Index of the outermost remaining node.
    index: usize,
}

/// Per-sweep constants of an elimination.
#[derive(Clone, Copy)]
struct Settings {
    newton: bool,
    one_plus_lambda: f64,
    /// Unary terms come from the parked slots (scattered, or left by the back substitution).
    parked: bool,
}

/// The state of one chain end during an elimination.
struct End<'p, B: Block> {
    cursor: Cursor<'p>,
    /// Position of the outermost remaining node.
    p: V2,
    carry: Carry<B>,
}

/// Linearise and eliminate the outermost remaining node of one end (`LOWER`: the lower end,
/// moving up), joined by `f` to its inner neighbour at `inner`.
#[inline(always)]
fn end_step<
    B: Block,
    const LOWER: bool,
    const ROBUST: bool,
    const MARGINALS: bool,
    const EVALUATE: bool,
>(
    end: &mut End<'_, B>,
    node: &mut NodeScratch,
    f: &Between,
    inner: &Vector2<f64>,
    settings: &Settings,
    totals: &mut Totals<B>,
) {
    let cursor = &mut end.cursor;
    let t = if settings.parked {
        B::parked(node)
    } else {
        node_unary::<B, ROBUST, true, false>(
            &mut cursor.unary,
            &mut totals.log,
            LOWER,
            cursor.index,
            end.p,
            end.p,
            V2::ZERO,
            settings.newton,
        )
    };
    cursor.index = if LOWER {
        cursor.index.wrapping_add(1)
    } else {
        cursor.index.wrapping_sub(1)
    };
    let p_inner = V2::from_vector(inner);
    // The residual towards the middle: r = x_{i+1} − x_i − δ (lower), x_{i−1} − x_i + δ (upper).
    let delta = V2::from_vector(&f.delta);
    let r = if LOWER {
        p_inner.sub(end.p).sub(delta)
    } else {
        p_inner.sub(end.p).add(delta)
    };
    end.p = p_inner;
    let omega = B::information(&f.information);
    let (gain, u, factor) = step::<B, MARGINALS, EVALUATE>(
        &t,
        omega,
        r,
        settings.one_plus_lambda,
        &mut end.carry,
        totals,
    );
    B::store(node, gain, u);
    if MARGINALS {
        store_inverse(node, B::inverse(factor));
    }
}

/// Sweep 1: linearise at `x` and eliminate towards the middle, which is solved last (its step
/// stored in `u`, its `G` zero). With `MARGINALS`, no right-hand side is formed and each
/// `Dᵢ⁻¹` is parked for [`stored_inverse`]. `ROBUST` must be `problem.is_robust()`, and `B`
/// a block type for the problem (diagonal informations for [`Diag2`](super::diag::Diag2),
/// sorted unary factors unless [`Block::UNSORTED`]). `x` is only read.
pub(crate) fn eliminate_sweep<B: Block, const MARGINALS: bool, const ROBUST: bool>(
    problem: &ChainProblem<'_>,
    x: &[Vector2<f64>],
    ws: &mut [NodeScratch],
    cfg: &Elimination,
) -> Linearised {
    // After the first sweep of a solve the solver needs only the factorisation; with parked
    // terms the cost would be incomplete anyway (they carry no ρ). Only robust problems park.
    if ROBUST && cfg.reuse {
        eliminate::<B, MARGINALS, ROBUST, false>(problem, x, ws, cfg)
    } else {
        eliminate::<B, MARGINALS, ROBUST, true>(problem, x, ws, cfg)
    }
}

/// [`eliminate_sweep`], accumulating the cost and the gradient norm only with `EVALUATE`;
/// without it (only with `ROBUST`), the unary terms are the parked ones.
fn eliminate<B: Block, const MARGINALS: bool, const ROBUST: bool, const EVALUATE: bool>(
    problem: &ChainProblem<'_>,
    x: &[Vector2<f64>],
    ws: &mut [NodeScratch],
    cfg: &Elimination,
) -> Linearised {
    let fail = Linearised {
        cost: f64::NAN,
        max_gradient: f64::NAN,
        factorised: Err(NotPositiveDefinite),
    };
    let scattered = B::UNSORTED && !problem.is_sorted();
    let mut rho_scattered = (V2::ZERO, 0.0);
    if scattered {
        rho_scattered = scatter_for_elimination::<B, ROBUST>(problem, x, ws, cfg);
    }
    let n = problem.len();
    let Some(h) = halves(ws, problem) else {
        return fail;
    };
    let m = h.m;
    // Inner neighbours: x_{i+1} for the lower nodes 0..m, x_{i−1} for the upper m+1..n.
    let (Some(x_lower_inner), Some(x_upper_inner), Some(p_mid), Some(p_first), Some(p_last)) = (
        x.get(1..=m),
        x.get(m..n.saturating_sub(1)),
        x.get(m),
        x.first(),
        x.last(),
    ) else {
        return fail;
    };
    let newton = cfg.hessian == RobustHessian::Newton;
    let settings = Settings {
        newton,
        one_plus_lambda: 1.0 + cfg.lambda,
        // Parked terms exactly when not evaluating (see `eliminate_sweep`), or scattered: for
        // a sorted block type a constant, so the sweep over parked terms has no factor
        // evaluation (and no `libm` call) in its loop.
        parked: !EVALUATE || scattered,
    };
    let mut lo_end = End::<B> {
        cursor: Cursor {
            unary: h.lower_unary,
            index: 0,
        },
        p: V2::from_vector(p_first),
        carry: Carry::start(),
    };
    let mut hi_end = End::<B> {
        cursor: Cursor {
            unary: h.upper_unary,
            index: n.wrapping_sub(1),
        },
        p: V2::from_vector(p_last),
        carry: Carry::start(),
    };
    let mut totals = Totals::<B> {
        sum: V2::ZERO,
        log: LogSum::ZERO,
        gradient: AbsMax::ZERO,
        pivots: B::PIVOTS,
    };
    let mut lo_steps = h.lower.iter_mut().zip(h.lower_between).zip(x_lower_inner);
    let hi_steps = h
        .upper
        .iter_mut()
        .rev()
        .zip(h.upper_between.iter().rev())
        .zip(x_upper_inner.iter().rev());

    let s = &settings;
    // The upper end has `n−1−m` nodes, the lower `m`, at most one more.
    for ((hi_node, hi_f), hi_inner) in hi_steps {
        let Some(((lo_node, lo_f), lo_inner)) = lo_steps.next() else {
            break;
        };
        let (l, u, t) = (&mut lo_end, &mut hi_end, &mut totals);
        end_step::<B, true, ROBUST, MARGINALS, EVALUATE>(l, lo_node, lo_f, lo_inner, s, t);
        end_step::<B, false, ROBUST, MARGINALS, EVALUATE>(u, hi_node, hi_f, hi_inner, s, t);
    }
    for ((lo_node, lo_f), lo_inner) in lo_steps {
        let (l, t) = (&mut lo_end, &mut totals);
        end_step::<B, true, ROBUST, MARGINALS, EVALUATE>(l, lo_node, lo_f, lo_inner, s, t);
    }
    let (lo_carry, hi_carry) = (lo_end.carry, hi_end.carry);

    // The middle node meets both ends:
    // D_m = A_m (1 + λ on the diagonal) − Ω_{m−1} G_{m−1} − Ω_m G_{m+1},
    // Δx_m = D_m⁻¹ (Ω_{m−1} u_{m−1} + Ω_m u_{m+1} − g_m).
    let mid = h.middle;
    let t = if settings.parked {
        B::parked(mid)
    } else {
        let mut cursor = h.middle_unary;
        let p = V2::from_vector(p_mid);
        let log = &mut totals.log;
        node_unary::<B, ROBUST, true, false>(&mut cursor, log, true, m, p, p, V2::ZERO, newton)
    };
    let mut sum = totals.sum.add(t.rho);
    if scattered {
        sum = sum.add(rho_scattered.0);
    }
    let g = t.g.add(lo_carry.wr).add(hi_carry.wr);
    totals.gradient.push(g);
    let a = B::add(B::add(t.a, lo_carry.omega), hi_carry.omega);
    let d = B::sub(
        B::damp(a, settings.one_plus_lambda, lo_carry.coupling),
        hi_carry.coupling,
    );
    B::push_pivot(&mut totals.pivots, d);
    let ok = B::pivots_ok(&totals.pivots);
    if ok {
        if MARGINALS {
            B::store(mid, B::ZERO_GAIN, V2::ZERO);
            store_inverse(mid, B::inverse(B::factor(d)));
        } else {
            let y = B::mul(lo_carry.omega, lo_carry.u)
                .add(B::mul(hi_carry.omega, hi_carry.u))
                .sub(g);
            B::store(mid, B::ZERO_GAIN, B::solve_once(d, y));
        }
    }
    Linearised {
        cost: if EVALUATE {
            let log = if scattered {
                totals.log.get() + rho_scattered.1
            } else {
                totals.log.get()
            };
            0.5 * (sum.total() + log)
        } else {
            f64::NAN
        },
        max_gradient: if EVALUATE {
            totals.gradient.get()
        } else {
            f64::NAN
        },
        factorised: if ok { Ok(()) } else { Err(NotPositiveDefinite) },
    }
}
