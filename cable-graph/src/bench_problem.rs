//! The standard benchmark chain, built into caller storage: the problem on which the
//! solver's speed is measured and compared with other solvers (g2o, GTSAM, SciPy) on the same work.
//!
//! Kept in the library (not in the example) so that the `chain_bench` example, the criterion
//! benches and the tests all solve exactly the same problem, and so that it can be run on a
//! target without `std`.
//!
//! * Prior route and initial estimate: `sᵢ = 1.2 i` m, `x0ᵢ = (sᵢ, 2 sin(sᵢ / 30))`.
//! * Shape factors `i = 0 … n−2`: `δᵢ = x0_{i+1} − x0ᵢ`, `σ = 0.5` m.
//! * Weak prior on every node: target `x0ᵢ`, `σ = 10` m.
//! * Observations on `k = 10 j`, `j = 0 … ⌈n/10⌉ − 1`: `σ = 3` m, target
//!   `z_k = x0_k + (0, 7.5) + 0.3 (sin(1.7 j + 0.3), cos(2.3 j + 0.7))`.
//! * [`Variant::Robust`]: observation `j` with `j mod 20 = 5` is moved by `(0, 20)` m (a gross
//!   outlier), and every observation gets a Cauchy kernel with `c = 1`.
//!
//! Unary factors are laid out by node (prior of node `i`, then its observation if it has one),
//! which keeps the solver's scatter pass sequential in memory.
//!
//! The bent chain ([`build_bend`]) is the same chain plus a bend factor on every interior
//! node, `i = 0 … n−3`: `κᵢ = x0_{i+2} − 2 x0_{i+1} + x0ᵢ` (the prior's own curvature),
//! `σ = 0.01` m isotropic ([`BEND_SIGMA_M`]), for either variant. Its normal equations are block
//! pentadiagonal ([`block_pentadiagonal`](crate::block_pentadiagonal)).
//!
//! ```
//! use cable_graph::bench_problem::{self, Variant};
//! use cable_graph::{Between, ChainProblem, Unary};
//! use nalgebra::Vector2;
//! let n = 100;
//! let mut x0 = vec![Vector2::zeros(); n];
//! let mut between = vec![Between::isotropic(Vector2::zeros(), 1.0); n - 1];
//! let mut unary = vec![Unary::isotropic(0, Vector2::zeros(), 1.0); bench_problem::unary_len(n)];
//! bench_problem::build(Variant::Robust, &mut x0, &mut between, &mut unary).unwrap();
//! let problem = ChainProblem::try_new(n, &between, &unary).unwrap();
//! assert_eq!(problem.unary().len(), 110);
//!
//! // The bent chain: the same factors and a bend on every interior node.
//! use cable_graph::Bend;
//! let mut bend = vec![Bend::isotropic(Vector2::zeros(), 1.0); bench_problem::bend_len(n)];
//! bench_problem::build_bend(&x0, &mut bend).unwrap();
//! let bent = ChainProblem::try_new_bent(n, &between, &bend, &unary).unwrap();
//! assert!(bent.is_bent() && bent.is_diagonal());
//! ```

use nalgebra::Vector2;

use crate::error::{Error, Input};
use crate::factors::{Bend, Between, Unary};
use crate::kernel::Kernel;

/// Node spacing along the route, metres.
pub const SPACING_M: f64 = 1.2;
/// Shape factor standard deviation, metres.
pub const SHAPE_SIGMA_M: f64 = 0.5;
/// Weak prior standard deviation, metres.
pub const PRIOR_SIGMA_M: f64 = 10.0;
/// Observation standard deviation, metres.
pub const OBSERVATION_SIGMA_M: f64 = 3.0;
/// One observation every this many nodes.
pub const OBSERVATION_STRIDE: usize = 10;
/// Cauchy scale of the robust variant, in whitened units.
pub const CAUCHY_C: f64 = 1.0;
/// Bend factor standard deviation of the bent chain, metres.
pub const BEND_SIGMA_M: f64 = 0.01;

/// Which form of the benchmark.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variant {
    /// Plain least squares: one Gauss-Newton step is exact.
    Linear,
    /// Every 20th observation (from `j = 5`) is a 20 m outlier; Cauchy kernels on observations.
    Robust,
}

impl Variant {
    /// `"linear"` or `"robust"`.
    pub fn name(&self) -> &'static str {
        match self {
            Variant::Linear => "linear",
            Variant::Robust => "robust",
        }
    }

    /// The inverse of [`name`](Self::name).
    ///
    /// ```
    /// use cable_graph::bench_problem::Variant;
    /// assert_eq!(Variant::parse("robust"), Some(Variant::Robust));
    /// assert_eq!(Variant::parse("fast"), None);
    /// ```
    pub fn parse(s: &str) -> Option<Variant> {
        match s {
            "linear" => Some(Variant::Linear),
            "robust" => Some(Variant::Robust),
            _ => None,
        }
    }
}

/// Number of observations for `n` nodes, `⌈n / 10⌉`.
pub const fn observation_count(n: usize) -> usize {
    n.div_ceil(OBSERVATION_STRIDE)
}

/// Length of the unary slice for `n` nodes: `n` priors plus the observations.
pub const fn unary_len(n: usize) -> usize {
    n + observation_count(n)
}

/// Length of the bend slice of the bent chain for `n ≥ 2` nodes, `n − 2`.
pub const fn bend_len(n: usize) -> usize {
    n.saturating_sub(2)
}

/// The prior (and initial) position of node `i`.
pub fn prior_position(i: usize) -> Vector2<f64> {
    let s = SPACING_M * i as f64;
    Vector2::new(s, 2.0 * libm::sin(s / 30.0))
}

/// Whether observation `j` is a gross outlier in the robust variant.
pub const fn is_outlier(j: usize) -> bool {
    j % 20 == 5
}

/// The target of observation `j` (on node `10 j`).
pub fn observation_target(variant: Variant, j: usize) -> Vector2<f64> {
    let jf = j as f64;
    let mut z = prior_position(OBSERVATION_STRIDE * j)
        + Vector2::new(0.0, 7.5)
        + 0.3 * Vector2::new(libm::sin(1.7 * jf + 0.3), libm::cos(2.3 * jf + 0.7));
    if variant == Variant::Robust && is_outlier(j) {
        z.y += 20.0;
    }
    z
}

/// Fill `x0` (length `n ≥ 2`), `between` (length `n − 1`) and `unary` (length
/// [`unary_len`]`(n)`) with the benchmark problem. Nothing is written unless all lengths fit.
pub fn build(
    variant: Variant,
    x0: &mut [Vector2<f64>],
    between: &mut [Between],
    unary: &mut [Unary],
) -> Result<(), Error> {
    let n = x0.len();
    if n < 2 {
        return Err(Error::TooFewNodes { nodes: n });
    }
    if between.len() != n - 1 {
        return Err(Error::LengthMismatch {
            input: Input::Between,
            expected: n - 1,
            found: between.len(),
        });
    }
    if unary.len() != unary_len(n) {
        return Err(Error::LengthMismatch {
            input: Input::Unary,
            expected: unary_len(n),
            found: unary.len(),
        });
    }
    for (i, x) in x0.iter_mut().enumerate() {
        *x = prior_position(i);
    }
    for (f, pair) in between.iter_mut().zip(x0.windows(2)) {
        if let [a, b] = pair {
            *f = Between::isotropic(b - a, SHAPE_SIGMA_M);
        }
    }
    let kernel = match variant {
        Variant::Linear => Kernel::Quadratic,
        Variant::Robust => Kernel::Cauchy { c: CAUCHY_C },
    };
    let mut slots = unary.iter_mut();
    for (i, x) in x0.iter().enumerate() {
        if let Some(slot) = slots.next() {
            *slot = Unary::isotropic(i, *x, PRIOR_SIGMA_M);
        }
        if i % OBSERVATION_STRIDE == 0
            && let Some(slot) = slots.next()
        {
            let j = i / OBSERVATION_STRIDE;
            *slot = Unary::isotropic(i, observation_target(variant, j), OBSERVATION_SIGMA_M)
                .with_kernel(kernel);
        }
    }
    Ok(())
}

/// Fill `bend` (length [`bend_len`]`(n)` for the `n = x0.len() ≥ 2` nodes of a chain built by
/// [`build`]) with the bent chain's bend factors (module docs). Nothing is written unless the
/// lengths fit.
pub fn build_bend(x0: &[Vector2<f64>], bend: &mut [Bend]) -> Result<(), Error> {
    let n = x0.len();
    if n < 2 {
        return Err(Error::TooFewNodes { nodes: n });
    }
    if bend.len() != bend_len(n) {
        return Err(Error::LengthMismatch {
            input: Input::Bend,
            expected: bend_len(n),
            found: bend.len(),
        });
    }
    for (f, triple) in bend.iter_mut().zip(x0.windows(3)) {
        if let [a, b, c] = triple {
            *f = Bend::isotropic(c - 2.0 * b + a, BEND_SIGMA_M);
        }
    }
    Ok(())
}
