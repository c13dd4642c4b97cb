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
//! det = D₁₁ D₂₂ − D₁₂²,   adj D = [[D₂₂, −D₁₂], [−D₁₂, D₁₁]],   D⁻¹ = adj D / det
//! K = adj D · Ω,   Gᵢ = K / det,   (Ω G)ᵢ = Ω K / det       (symmetric: upper triangle only)
//! uᵢ = adj D · (Ω_outer u_outer − gᵢ) / det
//! ```
//!
//! The only division is the one reciprocal `1 / det` per node, and it overlaps with forming
//! `K` and `Ω K`, which do not need it.
//!
//! # Both ends at once
//!
//! The two ends are independent recurrences with identical arithmetic: the step is written
//! once ([`step`], over a [`Lane`] number type, see [`lanes`](crate::lanes)) and the loop
//! takes one step of each end per turn, so that the processor overlaps their latencies (the
//! division above all). The lower end has at most one node more than the upper; it takes that
//! step alone after the loop.

use nalgebra::{Matrix2, Vector2};

use crate::block_tridiagonal::NotPositiveDefinite;
use crate::factors::Unary;
use crate::kernel::RobustHessian;
use crate::lanes::{AbsMax, Lane, MatL, SymL, VecL};
use crate::problem::ChainProblem;
use crate::sweep::{UnaryTerms, halves, node_unary, parked_terms, scatter_for_elimination};
use crate::sym2::Sym2;
use crate::workspace::NodeScratch;

/// Settings of one elimination sweep.
#[derive(Clone, Copy)]
pub(crate) struct Elimination {
    /// Levenberg-Marquardt damping `λ`.
    pub lambda: f64,
    /// Hessian of robust factors.
    pub hessian: RobustHessian,
    /// The unary terms at the linearisation point were parked in the nodes' `u`/`gain` slots
    /// by the previous [`back_sweep`](crate::sweep::back_sweep) (which evaluated them at its
    /// trial point, with the same Hessian type): read them instead of evaluating the factors
    /// a second time.
    pub reuse: bool,
}

/// What an elimination sweep found at the linearisation point.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Linearised {
    /// `F` at the linearisation point, and `max |g|` there; only without `reuse` (then NaN),
    /// which the solver needs only for the first sweep.
    pub cost: f64,
    pub max_gradient: f64,
    /// `Err` if a pivot was not positive definite (then `G`, `u` are meaningless, but `cost`
    /// and `max_gradient` are still right: the sweep goes on evaluating).
    pub factorised: Result<(), NotPositiveDefinite>,
}

/// Carry of an elimination from one node to the next towards the middle.
#[derive(Clone, Copy)]
struct Carry<T> {
    /// The outer between factor's gradient contribution `Ω r` to this node.
    wr: VecL<T>,
    /// The outer between factor's information `Ω`.
    omega: SymL<T>,
    /// `Ω G` of the outer node (`Ω D⁻¹ Ω`).
    coupling: SymL<T>,
    /// `u` of the outer node.
    u: VecL<T>,
}

impl<T: Lane> Carry<T> {
    /// Before the outermost node: no outer factor.
    #[inline(always)]
    fn start() -> Self {
        Carry {
            wr: VecL::zero(),
            omega: SymL::zero(),
            coupling: SymL::zero(),
            u: VecL::zero(),
        }
    }
}

/// Running totals of an elimination, per chain end.
#[derive(Clone, Copy)]
struct Totals<T> {
    /// `Σ eᵀWe` (twice the cost).
    sum: T,
    gradient: AbsMax<T>,
    /// Every pivot so far was positive definite.
    ok: bool,
}

impl<T: Lane> Totals<T> {
    #[inline(always)]
    fn start() -> Self {
        Totals {
            sum: T::splat(0.0),
            gradient: AbsMax::zero(),
            ok: true,
        }
    }
}

/// The unary terms of one node.
#[derive(Clone, Copy)]
struct Terms<T> {
    g: VecL<T>,
    a: SymL<T>,
    rho: T,
}

impl Terms<f64> {
    #[inline(always)]
    fn from_unary(t: &UnaryTerms) -> Self {
        Terms {
            g: VecL::from_vector(&t.g),
            a: SymL::from_sym2(t.a),
            rho: t.rho,
        }
    }
}

/// What one step leaves for the node: `Gᵢ` and `uᵢ` (or, with `MARGINALS`, `Dᵢ⁻¹`).
struct Eliminated<T> {
    gain: MatL<T>,
    u: VecL<T>,
    d_inv: SymL<T>,
}

/// One elimination step of one chain end (module docs). `r` is the
/// residual of the between factor `omega` towards the middle; `one_plus_lambda` is `1 + λ`.
/// Without `evaluate`, the cost and the gradient norm are not accumulated.
#[inline(always)]
fn step<T: Lane, const MARGINALS: bool>(
    t: Terms<T>,
    omega: SymL<T>,
    r: VecL<T>,
    one_plus_lambda: T,
    evaluate: bool,
    carry: &mut Carry<T>,
    totals: &mut Totals<T>,
) -> Eliminated<T> {
    let outer = *carry;
    let wr = omega.mul_vec(r);
    // ∂/∂xᵢ of the inner factor is −Ω r; the outer factor's +Ω r arrives in the carry.
    let g = t.g.add(outer.wr).sub(wr);
    if evaluate {
        totals.sum = totals.sum + (r.dot(wr) + t.rho);
        totals.gradient.push(g);
    }
    let a = t.a.add(outer.omega).add(omega);
    let d = SymL {
        a: a.a * one_plus_lambda - outer.coupling.a,
        b: a.b - outer.coupling.b,
        c: a.c * one_plus_lambda - outer.coupling.c,
    };
    let det = d.a * d.c - d.b * d.b;
    // Once a pivot fails, the remaining ones are meaningless but harmless: the sweep only
    // goes on to finish the cost and the gradient.
    totals.ok &= T::pivot_ok(d.a, det);
    let rdet = det.recip();
    // K = adj(D) Ω and Ω K, independent of the division.
    let k = MatL {
        m11: d.c * omega.a - d.b * omega.b,
        m12: d.c * omega.b - d.b * omega.c,
        m21: d.a * omega.b - d.b * omega.a,
        m22: d.a * omega.c - d.b * omega.b,
    };
    let ok = SymL {
        a: omega.a * k.m11 + omega.b * k.m21,
        b: omega.a * k.m12 + omega.b * k.m22,
        c: omega.b * k.m12 + omega.c * k.m22,
    };
    carry.wr = wr;
    carry.omega = omega;
    carry.coupling = ok.scale(rdet);
    let gain = MatL {
        m11: k.m11 * rdet,
        m12: k.m12 * rdet,
        m21: k.m21 * rdet,
        m22: k.m22 * rdet,
    };
    if MARGINALS {
        let zero = T::splat(0.0);
        Eliminated {
            gain,
            u: VecL::zero(),
            d_inv: SymL {
                a: d.c * rdet,
                b: (zero - d.b) * rdet,
                c: d.a * rdet,
            },
        }
    } else {
        let y = outer.omega.mul_vec(outer.u).sub(g);
        let u = VecL {
            x: (d.c * y.x - d.b * y.y) * rdet,
            y: (d.a * y.y - d.b * y.x) * rdet,
        };
        carry.u = u;
        Eliminated {
            gain,
            u,
            d_inv: SymL::zero(),
        }
    }
}

/// Write one end's results into its node.
#[inline(always)]
fn store<const MARGINALS: bool>(
    node: &mut NodeScratch,
    gain: Matrix2<f64>,
    u: VecL<f64>,
    d_inv: SymL<f64>,
) {
    node.gain = gain;
    if MARGINALS {
        store_inverse(node, d_inv.to_sym2());
    } else {
        node.u = u.to_vector();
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

/// Per-sweep constants.
#[derive(Clone, Copy)]
struct Settings {
    newton: bool,
    /// Unary terms come from the `u`/`gain` slots (scattered or parked).
    parked: bool,
}

/// The unary terms of the outermost remaining node of one end (`LOWER`: the lower end,
/// moving up), at its position `p`; advances the cursor.
#[inline(always)]
fn terms<const LOWER: bool, const ROBUST: bool>(
    cursor: &mut Cursor<'_>,
    node: &NodeScratch,
    p: VecL<f64>,
    settings: &Settings,
) -> Terms<f64> {
    let t = if settings.parked {
        parked_terms(node)
    } else {
        let p = p.to_vector();
        node_unary::<ROBUST, true, false>(
            &mut cursor.unary,
            LOWER,
            cursor.index,
            &p,
            &p,
            &Vector2::zeros(),
            settings.newton,
        )
    };
    cursor.index = if LOWER {
        cursor.index.wrapping_add(1)
    } else {
        cursor.index.wrapping_sub(1)
    };
    Terms::from_unary(&t)
}

/// Sweep 1: linearise at `x` and eliminate towards the middle, which is solved last (its step
/// stored in `u`, its `G` zero). With `MARGINALS`, no right-hand side is formed and each
/// `Dᵢ⁻¹` is parked for [`stored_inverse`]. `ROBUST = false` requires `!problem.is_robust()`.
/// `x` is only read.
pub(crate) fn eliminate_sweep<const MARGINALS: bool, const ROBUST: bool>(
    problem: &ChainProblem<'_>,
    x: &[Vector2<f64>],
    ws: &mut [NodeScratch],
    cfg: &Elimination,
) -> Linearised {
    // After the first sweep of a solve the solver needs only the factorisation; with parked
    // terms the cost would be incomplete anyway (they carry no ρ). Only robust problems park.
    if ROBUST && cfg.reuse {
        eliminate::<MARGINALS, ROBUST, false>(problem, x, ws, cfg)
    } else {
        eliminate::<MARGINALS, ROBUST, true>(problem, x, ws, cfg)
    }
}

/// [`eliminate_sweep`], accumulating the cost and the gradient norm only with `EVALUATE`.
fn eliminate<const MARGINALS: bool, const ROBUST: bool, const EVALUATE: bool>(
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
    let scattered = !problem.is_sorted();
    let mut sum_scattered = 0.0;
    if scattered {
        sum_scattered = scatter_for_elimination::<ROBUST>(problem, x, ws, cfg);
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
    let settings = Settings {
        newton: cfg.hessian == RobustHessian::Newton,
        parked: scattered || cfg.reuse,
    };
    let mut lo = Cursor {
        unary: h.lower_unary,
        index: 0,
    };
    let mut hi = Cursor {
        unary: h.upper_unary,
        index: n.wrapping_sub(1),
    };
    let mut lo_steps = h.lower.iter_mut().zip(h.lower_between).zip(x_lower_inner);
    let mut hi_steps = h
        .upper
        .iter_mut()
        .rev()
        .zip(h.upper_between.iter().rev())
        .zip(x_upper_inner.iter().rev());

    let one_plus_lambda = 1.0 + cfg.lambda;
    let evaluate = EVALUATE;
    let mut lo_p = VecL::from_vector(p_first);
    let mut hi_p = VecL::from_vector(p_last);
    let mut lo_carry = Carry::<f64>::start();
    let mut hi_carry = Carry::<f64>::start();
    let mut lo_totals = Totals::<f64>::start();
    let mut hi_totals = Totals::<f64>::start();
    // The upper end has `n−1−m` nodes, the lower `m`, at most one more.
    for ((hi_node, hi_f), hi_inner) in hi_steps.by_ref() {
        let Some(((lo_node, lo_f), lo_inner)) = lo_steps.next() else {
            break;
        };
        let t = terms::<true, ROBUST>(&mut lo, lo_node, lo_p, &settings);
        let p_inner = VecL::from_vector(lo_inner);
        let r = p_inner.sub(lo_p).sub(VecL::from_vector(&lo_f.delta));
        lo_p = p_inner;
        let omega = SymL::from_matrix(&lo_f.information);
        let e = step::<f64, MARGINALS>(
            t,
            omega,
            r,
            one_plus_lambda,
            evaluate,
            &mut lo_carry,
            &mut lo_totals,
        );
        store::<MARGINALS>(lo_node, e.gain.to_matrix(), e.u, e.d_inv);

        let t = terms::<false, ROBUST>(&mut hi, hi_node, hi_p, &settings);
        let p_inner = VecL::from_vector(hi_inner);
        let r = p_inner.sub(hi_p).add(VecL::from_vector(&hi_f.delta));
        hi_p = p_inner;
        let omega = SymL::from_matrix(&hi_f.information);
        let e = step::<f64, MARGINALS>(
            t,
            omega,
            r,
            one_plus_lambda,
            evaluate,
            &mut hi_carry,
            &mut hi_totals,
        );
        store::<MARGINALS>(hi_node, e.gain.to_matrix(), e.u, e.d_inv);
    }
    lo_totals.ok &= hi_totals.ok;
    for ((lo_node, lo_f), p_inner) in lo_steps {
        let t = terms::<true, ROBUST>(&mut lo, lo_node, lo_p, &settings);
        let p_inner = VecL::from_vector(p_inner);
        let r = p_inner.sub(lo_p).sub(VecL::from_vector(&lo_f.delta));
        lo_p = p_inner;
        let omega = SymL::from_matrix(&lo_f.information);
        let e = step::<f64, MARGINALS>(
            t,
            omega,
            r,
            one_plus_lambda,
            evaluate,
            &mut lo_carry,
            &mut lo_totals,
        );
        store::<MARGINALS>(lo_node, e.gain.to_matrix(), e.u, e.d_inv);
    }

    // The middle node meets both ends:
    // D_m = A_m + λ diag(A_m) − Ω_{m−1} G_{m−1} − Ω_m G_{m+1},
    // Δx_m = D_m⁻¹ (−g_m + Ω_{m−1} u_{m−1} + Ω_m u_{m+1}).
    let mid = h.middle;
    let t = if settings.parked {
        parked_terms(mid)
    } else {
        let mut cursor = h.middle_unary;
        node_unary::<ROBUST, true, false>(
            &mut cursor,
            true,
            m,
            p_mid,
            p_mid,
            &Vector2::zeros(),
            settings.newton,
        )
    };
    let t = Terms::from_unary(&t);
    let mut sum = lo_totals.sum + hi_totals.sum + t.rho + sum_scattered;
    let mut gradient = lo_totals.gradient.merge(hi_totals.gradient);
    let g = t.g.add(lo_carry.wr).add(hi_carry.wr);
    gradient.push(g);
    let a = t.a.add(lo_carry.omega).add(hi_carry.omega);
    let coupling = lo_carry.coupling.add(hi_carry.coupling);
    let d = SymL {
        a: a.a * one_plus_lambda - coupling.a,
        b: a.b - coupling.b,
        c: a.c * one_plus_lambda - coupling.c,
    };
    let det = d.a * d.c - d.b * d.b;
    let ok = lo_totals.ok && f64::pivot_ok(d.a, det);
    if ok {
        let rdet = 1.0 / det;
        mid.gain = Matrix2::zeros();
        if MARGINALS {
            store_inverse(
                mid,
                Sym2 {
                    a: d.c * rdet,
                    b: -d.b * rdet,
                    c: d.a * rdet,
                },
            );
        } else {
            let y = lo_carry
                .omega
                .mul_vec(lo_carry.u)
                .add(hi_carry.omega.mul_vec(hi_carry.u))
                .sub(g);
            mid.u = Vector2::new(
                (d.c * y.x - d.b * y.y) * rdet,
                (d.a * y.y - d.b * y.x) * rdet,
            );
        }
    }
    sum *= 0.5;
    Linearised {
        cost: if evaluate { sum } else { f64::NAN },
        max_gradient: if evaluate { gradient.get() } else { f64::NAN },
        factorised: if ok { Ok(()) } else { Err(NotPositiveDefinite) },
    }
}
