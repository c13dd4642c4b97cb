//! Sweep 1 of the decoupled path: linearise and eliminate towards the middle.

use super::{Terms, node_unary, parked, total};
use crate::block_tridiagonal::NotPositiveDefinite;
use crate::eliminate::{Elimination, Linearised};
use crate::factors::{Between, Unary};
use crate::kernel::RobustHessian;
use crate::lanes::{AbsMax, VecL};
use crate::problem::ChainProblem;
use crate::sweep::halves;
use crate::workspace::NodeScratch;
use nalgebra::Vector2;

/// Carry of an elimination from one node to the next towards the middle (all diagonal).
#[derive(Clone, Copy)]
struct Carry {
    /// The outer between factor's gradient contribution `Ω r` to this node.
    wr: VecL<f64>,
    /// The outer between factor's information `Ω`.
    omega: VecL<f64>,
    /// `Ω G` of the outer node (`Ω² / D`).
    coupling: VecL<f64>,
    /// `u` of the outer node.
    u: VecL<f64>,
}

impl Carry {
    /// Before the outermost node: no outer factor.
    #[inline(always)]
    fn start() -> Self {
        Carry {
            wr: VecL::zero(),
            omega: VecL::zero(),
            coupling: VecL::zero(),
            u: VecL::zero(),
        }
    }
}

/// Running totals of an elimination, shared by both chain ends (fewer live registers than a
/// set per end; the additions are off the critical path of the recurrences).
#[derive(Clone, Copy)]
struct Totals {
    /// `Σ eᵀWe` (twice the cost), in lanes (see [`Terms`]).
    sum: VecL<f64>,
    gradient: AbsMax<f64>,
    /// Lane-wise smallest pivot so far.
    pivot_min: VecL<f64>,
    /// `Σ (d − d)` over the pivots: 0, or NaN once a pivot was NaN or infinite (which the
    /// minimum alone would not keep).
    pivot_probe: VecL<f64>,
}

impl Totals {
    #[inline(always)]
    fn start() -> Self {
        Totals {
            sum: VecL::zero(),
            gradient: AbsMax::zero(),
            pivot_min: VecL {
                x: f64::INFINITY,
                y: f64::INFINITY,
            },
            pivot_probe: VecL::zero(),
        }
    }

    /// Record a pivot (both lanes).
    #[inline(always)]
    fn push_pivot(&mut self, d: VecL<f64>) {
        let m = self.pivot_min;
        self.pivot_min = VecL {
            x: if d.x < m.x { d.x } else { m.x },
            y: if d.y < m.y { d.y } else { m.y },
        };
        self.pivot_probe = self.pivot_probe.add(d.sub(d));
    }

    /// Every pivot was finite and at least `f64::MIN_POSITIVE` (a finite reciprocal): the
    /// lane-wise counterpart of the block recursion's positive-definiteness test.
    #[inline(always)]
    fn pivots_ok(&self) -> bool {
        self.pivot_min.x >= f64::MIN_POSITIVE
            && self.pivot_min.y >= f64::MIN_POSITIVE
            && total(self.pivot_probe) == 0.0
    }
}

/// One elimination step of one chain end, lane-wise (module docs): `r` is the residual of
/// the between factor `omega` towards the middle. Returns `(Gᵢ, uᵢ)`.
#[inline(always)]
fn step<const EVALUATE: bool>(
    t: &Terms,
    omega: VecL<f64>,
    r: VecL<f64>,
    one_plus_lambda: f64,
    carry: &mut Carry,
    totals: &mut Totals,
) -> (VecL<f64>, VecL<f64>) {
    let outer = *carry;
    let wr = omega.mul(r);
    // ∂/∂xᵢ of the inner factor is −Ω r; the outer factor's +Ω r arrives in the carry.
    let g = t.g.add(outer.wr).sub(wr);
    if EVALUATE {
        totals.sum = totals.sum.add(r.mul(wr)).add(t.rho);
        totals.gradient.push(g);
    }
    // D = (A_unary + Ω_outer + Ω)(1 + λ) − (Ω G)_outer
    let d =
        t.a.add(outer.omega)
            .add(omega)
            .scale(one_plus_lambda)
            .sub(outer.coupling);
    // Once a pivot fails, the rest are meaningless but harmless (the sweep only goes on to
    // finish the cost and the gradient).
    totals.push_pivot(d);
    let rd = VecL {
        x: 1.0 / d.x,
        y: 1.0 / d.y,
    };
    let gain = omega.mul(rd);
    // u = (Ω_outer u_outer − g) / D
    let u = outer.omega.mul(outer.u).sub(g).mul(rd);
    *carry = Carry {
        wr,
        omega,
        coupling: omega.mul(gain),
        u,
    };
    (gain, u)
}

/// Write one end's `Gᵢ` and `uᵢ` into its node.
#[inline(always)]
fn store(node: &mut NodeScratch, gain: VecL<f64>, u: VecL<f64>) {
    node.gain.m11 = gain.x;
    node.gain.m21 = gain.y;
    node.u = u.to_vector();
}

/// One end's cursor over its sorted unary factors.
struct Cursor<'p> {
    /// Its remaining sorted unary factors, outermost node's at the front (lower end) or back.
    unary: &'p [Unary],
    /// Index of the outermost remaining node.
    index: usize,
}

/// The unary terms of the outermost remaining node of one end (`LOWER`: the lower end,
/// moving up), at its position `p`, or the parked ones; advances the cursor.
#[inline(always)]
fn terms<const LOWER: bool, const ROBUST: bool>(
    cursor: &mut Cursor<'_>,
    node: &NodeScratch,
    p: VecL<f64>,
    reuse: bool,
    newton: bool,
) -> Terms {
    let t = if ROBUST && reuse {
        parked(node)
    } else {
        node_unary::<ROBUST, true, false>(
            &mut cursor.unary,
            LOWER,
            cursor.index,
            p,
            p,
            VecL::zero(),
            newton,
        )
    };
    cursor.index = if LOWER {
        cursor.index.wrapping_add(1)
    } else {
        cursor.index.wrapping_sub(1)
    };
    t
}

/// Per-sweep constants of an elimination.
#[derive(Clone, Copy)]
struct Settings {
    newton: bool,
    one_plus_lambda: f64,
}

/// The state of one chain end during an elimination.
struct End<'p> {
    cursor: Cursor<'p>,
    /// Position of the outermost remaining node.
    p: VecL<f64>,
    carry: Carry,
}

/// Linearise and eliminate the outermost remaining node of one end (`LOWER`: the lower end,
/// moving up), joined by `f` to its inner neighbour at `inner`.
#[inline(always)]
fn end_step<const LOWER: bool, const ROBUST: bool, const EVALUATE: bool>(
    end: &mut End<'_>,
    node: &mut NodeScratch,
    f: &Between,
    inner: &Vector2<f64>,
    settings: &Settings,
    totals: &mut Totals,
) {
    // Parked terms exactly when not evaluating (see `eliminate_sweep`): a constant, so the
    // sweep over parked terms has no factor evaluation (and no `libm` call) in its loop.
    let t = terms::<LOWER, ROBUST>(&mut end.cursor, node, end.p, !EVALUATE, settings.newton);
    let p_inner = VecL::from_vector(inner);
    // The residual towards the middle: r = x_{i+1} − x_i − δ (lower), x_{i−1} − x_i + δ (upper).
    let delta = VecL::from_vector(&f.delta);
    let r = if LOWER {
        p_inner.sub(end.p).sub(delta)
    } else {
        p_inner.sub(end.p).add(delta)
    };
    end.p = p_inner;
    let omega = VecL::diagonal(&f.information);
    let (gain, u) = step::<EVALUATE>(
        &t,
        omega,
        r,
        settings.one_plus_lambda,
        &mut end.carry,
        totals,
    );
    store(node, gain, u);
}

/// Sweep 1 on the decoupled path: linearise at `x` and eliminate towards the middle, which
/// is solved last (its step in `u`). Requires `problem.is_diagonal() && problem.is_sorted()`,
/// and `ROBUST = problem.is_robust()`. `x` is only read. The counterpart of the general
/// `eliminate_sweep`, with the same results.
pub(crate) fn eliminate_sweep<const ROBUST: bool>(
    problem: &ChainProblem<'_>,
    x: &[Vector2<f64>],
    ws: &mut [NodeScratch],
    cfg: &Elimination,
) -> Linearised {
    // After the first sweep of a solve the solver needs only the factorisation; with parked
    // terms the cost would be incomplete anyway (they carry no ρ).
    if ROBUST && cfg.reuse {
        eliminate::<ROBUST, false>(problem, x, ws, cfg)
    } else {
        eliminate::<ROBUST, true>(problem, x, ws, cfg)
    }
}

/// [`eliminate_sweep`], accumulating the cost and the gradient norm only with `EVALUATE`;
/// without it (only with `ROBUST`), the unary terms are the parked ones.
fn eliminate<const ROBUST: bool, const EVALUATE: bool>(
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
    };
    let mut lo_end = End {
        cursor: Cursor {
            unary: h.lower_unary,
            index: 0,
        },
        p: VecL::from_vector(p_first),
        carry: Carry::start(),
    };
    let mut hi_end = End {
        cursor: Cursor {
            unary: h.upper_unary,
            index: n.wrapping_sub(1),
        },
        p: VecL::from_vector(p_last),
        carry: Carry::start(),
    };
    let mut totals = Totals::start();
    let mut lo_steps = h.lower.iter_mut().zip(h.lower_between).zip(x_lower_inner);
    let hi_steps = h
        .upper
        .iter_mut()
        .rev()
        .zip(h.upper_between.iter().rev())
        .zip(x_upper_inner.iter().rev());

    let one_plus_lambda = settings.one_plus_lambda;
    // The upper end has `n−1−m` nodes, the lower `m`, at most one more.
    for ((hi_node, hi_f), hi_inner) in hi_steps {
        let Some(((lo_node, lo_f), lo_inner)) = lo_steps.next() else {
            break;
        };
        let (l, u, t) = (&mut lo_end, &mut hi_end, &mut totals);
        end_step::<true, ROBUST, EVALUATE>(l, lo_node, lo_f, lo_inner, &settings, t);
        end_step::<false, ROBUST, EVALUATE>(u, hi_node, hi_f, hi_inner, &settings, t);
    }
    for ((lo_node, lo_f), lo_inner) in lo_steps {
        let t = &mut totals;
        end_step::<true, ROBUST, EVALUATE>(&mut lo_end, lo_node, lo_f, lo_inner, &settings, t);
    }
    let (lo_carry, hi_carry) = (lo_end.carry, hi_end.carry);

    // The middle node meets both ends:
    // D_m = A_m (1 + λ) − Ω_{m−1} G_{m−1} − Ω_m G_{m+1},
    // Δx_m = (Ω_{m−1} u_{m−1} + Ω_m u_{m+1} − g_m) / D_m.
    let mid = h.middle;
    let t = if ROBUST && !EVALUATE {
        parked(mid)
    } else {
        let mut cursor = h.middle_unary;
        let p = VecL::from_vector(p_mid);
        node_unary::<ROBUST, true, false>(&mut cursor, true, m, p, p, VecL::zero(), newton)
    };
    let sum = total(totals.sum.add(t.rho));
    let g = t.g.add(lo_carry.wr).add(hi_carry.wr);
    totals.gradient.push(g);
    let d =
        t.a.add(lo_carry.omega)
            .add(hi_carry.omega)
            .scale(one_plus_lambda)
            .sub(lo_carry.coupling)
            .sub(hi_carry.coupling);
    totals.push_pivot(d);
    let ok = totals.pivots_ok();
    if ok {
        let y = lo_carry
            .omega
            .mul(lo_carry.u)
            .add(hi_carry.omega.mul(hi_carry.u))
            .sub(g);
        store(
            mid,
            VecL::zero(),
            VecL {
                x: y.x / d.x,
                y: y.y / d.y,
            },
        );
    }
    Linearised {
        cost: if EVALUATE { 0.5 * sum } else { f64::NAN },
        max_gradient: if EVALUATE {
            totals.gradient.get()
        } else {
            f64::NAN
        },
        factorised: if ok { Ok(()) } else { Err(NotPositiveDefinite) },
    }
}
