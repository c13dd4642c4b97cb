//! The windowed re-solve: which nodes a new piece of evidence can move by more than the
//! tolerance.
//!
//! # The rule
//!
//! An accepted run changes the factors on a stretch of nodes `[e_lo, e_hi]`, the evidence:
//! its observation factors, and the shape factors whose allowance depends on the distance to
//! it (within the envelope's table length of it). Let `x` be the estimate before, the optimum
//! of the factors before (up to earlier windows' tolerance), and `Δ*` the change an exact
//! solve of the whole chain would make. The re-solve frees the nodes `[lo, hi]` and holds
//! their neighbours `b = lo − 1` and `hi + 1` at `x`: the shape factor to a held node becomes
//! a unary factor on the window's end node (`z = x_b + δ_b`, `W = Ω_b`), which is exact
//! conditioning. Every information matrix of the map is diagonal, so each lane (along,
//! lateral) is a scalar tridiagonal system with positive diagonal and negative off-diagonal
//! entries, and:
//!
//! 1. **The error is at most the held nodes' true change.** Inside the window the error
//!    `Δ* − Δ_window` solves the window's homogeneous equations with boundary value `Δ*_b`, so
//!    it is `Δ*_b` times a product of elimination gains in `[0, 1)`: at most `|Δ*_b|`.
//!    Outside the window nothing moves, and there `|Δ*_j| ≤ |Δ*_b|` (point 2).
//! 2. **The change decays by the elimination's coupling gains.** Left of the evidence the
//!    gradient at `x` is zero, so the forward elimination from node 0 gives exactly
//!    `Δ*_j = G_j Δ*_{j+1}` there, with `G_j = ω_j / D_j`, `D_j = k_j + ω_{j−1}(1 − G_{j−1}) + ω_j`
//!    (`ω_j` the shape information between `j` and `j + 1`, `k_j` the node's unary
//!    information), and `0 ≤ G < 1`. `G_j` depends on every node left of `j`, but replacing
//!    `G_{b−1}` by its bound 1 can only shrink the `D`s that follow, so the recursion
//!
//!    ```text
//!    ĝ_b = ω_b / (k_b + ω_b),     ĝ_j = ω_j / (k_j + ω_{j−1}(1 − ĝ_{j−1}) + ω_j)
//!    ```
//!
//!    started at the held node bounds every gain from it to the evidence, using only the
//!    factors in between: `|Δ*_b| ≤ Π_{j=b}^{e_lo−1} ĝ_j · |Δ*_{e_lo}|` (mirrored on the
//!    right). `k_j` is the anchor's information plus, in the lateral lane, the curvature of
//!    the node's observation factors at `x` (`W (ρ' + 2ρ'' W e_y²)`, the exact one for a
//!    quadratic factor, and 0 for a Cauchy outlier whose curvature is negative): an observed
//!    stretch is as stiff as its shape factors make it, and only its observations make a
//!    change fade there. Nodes outside the evidence move by less than `R`, so their
//!    curvature at the optimum is close to the one at `x`; the along lane counts the anchors
//!    only.
//! 3. **The change at the evidence is bounded by its residuals.** `H` is a diagonally
//!    dominant M-matrix (its rows sum to the anchors' information, `≥ 0`), so by the discrete
//!    maximum principle a new quadratic factor moves no node farther than its residual at `x`.
//!    A shape factor only gets stiffer (a new observation only shortens distances, and the
//!    allowance grows with distance); a stiffer one is a rank-one update that pulls its two
//!    nodes together by at most its residual `e_i`, and the Green's function of the chain
//!    decays away from them, so it moves no node farther than `|e_i|`. Hence `|Δ*_{e}| ≤ R`,
//!    the largest residual (per lane) of the run's observation factors and of the shape
//!    factors in the evidence, for one change at a time; for several at once and for robust
//!    kernels this is not proven, which is what the check after the solve and the property
//!    tests (`tests/route_window.rs`) are for.
//!
//! The window grows (its width beyond the evidence doubling from 16 nodes) until
//! `R · Π ĝ ≤ τ` on both sides and in both lanes, with `τ` half the tolerance (the other half
//! is kept for what earlier windows left behind). The bound is checked after the solve as
//! well: if a window's end node moved by more than the tolerance (a robust kernel switching
//! an outlier in or out is not covered by point 3), the window doubles on that side and is
//! solved again. A window wider than half the chain is replaced by the full solve.
//!
//! The windowed solve (and the full solve it falls back to) is itself only converged to the
//! window tolerance's scale: it stops once a step is below a hundredth of the tolerance, not
//! taking that step ([`Solver`](crate::Solver)'s module docs), which leaves the estimate about
//! a step's length from the solve's fixed point, within the half of the tolerance that `τ`
//! does not use. The exact solve ([`RouteMap::solve_full`](crate::RouteMap::solve_full)) stops
//! at the solver's own step tolerance.
//!
//! **Limit.** With a robust kernel, a run many observation sigmas from the estimate is an
//! outlier at `x`, and the cost has several minima: the full solve may move a long stretch
//! of route onto the run where the window, whose held ends keep the rest where it was, lets
//! the kernel reject it (or the other way round). The windowed map can then differ from the
//! full solve by metres, not millimetres, until the next full solve; the bound above
//! assumes the convex regime (the property tests keep robust cases within a few sigmas).
//!
//! Where the map is stiff (the shape factors next to observations) the gains are close to 1
//! and the window reaches far; where the route is free (`a_lat` a whole spacing) they are
//! well below 1 and a change fades within tens of nodes.
//!
//! # Cost
//!
//! Choosing the window is O(w + F_w) for a window of `w` nodes with `F_w` observation
//! factors on them (the doubling at most doubles it; each node's curvature is written once
//! per re-solve, from its factors, which the map indexes by node), and the solve O(w) per
//! iteration plus O(w + F_w) to write its unary factors, whatever the number of factors
//! elsewhere on the route; memory is the map's storage, of which the solve uses the first
//! `w` workspace entries and `w + F_w + 2` unary entries.

/// Along and lateral lanes of a per-lane quantity.
pub(crate) type Lanes = [f64; 2];

/// The running bound of point 2 of the module docs, from a held node towards the evidence.
#[derive(Clone, Copy, Debug)]
pub(crate) struct GainBound {
    /// `ĝ` of the previous node (1 before the first: the held node's unknown side).
    previous: Lanes,
    /// `Π ĝ` so far.
    pub product: Lanes,
}

impl GainBound {
    pub(crate) const START: Self = Self {
        previous: [1.0, 1.0],
        product: [1.0, 1.0],
    };

    /// One node further towards the evidence: `outer` is the shape information on the held
    /// side of the node, `inner` the one towards the evidence, `k` the node's unary
    /// information (per lane).
    #[inline(always)]
    pub(crate) fn step(&mut self, outer: Lanes, inner: Lanes, k: Lanes) {
        for ((p, g), ((o, i), k)) in self
            .product
            .iter_mut()
            .zip(self.previous.iter_mut())
            .zip(outer.into_iter().zip(inner).zip(k))
        {
            let d = k + o * (1.0 - *g) + i;
            // A zero or NaN denominator cannot come from validated factors; count it as no
            // decay, the safe side.
            let next = if d > 0.0 { (i / d).min(1.0) } else { 1.0 };
            *g = next;
            *p *= next;
        }
    }

    /// Whether `R · Π ĝ ≤ τ` in both lanes.
    pub(crate) fn within(&self, residual: Lanes, tau: f64) -> bool {
        self.product.iter().zip(residual).all(|(p, r)| p * r <= tau)
    }
}

/// Width beyond the evidence of the first window tried on each side, nodes.
pub(crate) const FIRST_MARGIN: usize = 16;
