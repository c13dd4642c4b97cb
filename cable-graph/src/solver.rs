//! The Gauss-Newton / Levenberg-Marquardt loop.
//!
//! # One iteration
//!
//! An iteration is two sweeps over the chain ([`sweep`](crate::sweep)):
//!
//! 1. linearise at the accepted estimate `x` (cost `F`, gradient `g`, Hessian blocks, see
//!    [`problem`](crate::problem)) and factorise `H + λ diag(H)` on the fly, solving
//!    `(H + λ diag(H)) Δx = −g` ([`block_tridiagonal`](crate::block_tridiagonal));
//! 2. back-substitute for `Δx` and evaluate the trial point `x + Δx` in the same sweep: its
//!    cost, the cost change summed factor by factor (accurate where `F(x + Δx) − F(x)` would
//!    be rounding noise), and its gradient.
//! 3. Accept the step if `F` did not increase. Then Levenberg-Marquardt divides `λ` by
//!    `lambda_factor`, back to exactly 0 below `lambda_floor`, so an undamped problem stays
//!    pure Gauss-Newton.
//! 4. A rejected step with the Newton Hessian ([`RobustHessian`]) is retried as an IRLS step
//!    from the same point, which cannot increase `F`; only a rejected IRLS step (or a
//!    factorisation that fails with the IRLS Hessian) raises `λ`, to `lambda_floor` from 0,
//!    else times `lambda_factor`. [`Method::GaussNewton`] never damps: it stops with
//!    [`Termination::NumericalFailure`] where Levenberg-Marquardt would damp.
//!
//! The solve stops when `max |g| < gradient_tolerance` at the accepted estimate, when the
//! largest step component is below `step_tolerance_m`, after `max_iterations` linear solves,
//! or when the damped Hessian cannot be factorised with `λ ≤ lambda_max`.
//!
//! Once a step has been accepted, the step of each further iteration is first computed
//! alone, by a back substitution that neither moves nor evaluates anything
//! (`Δx_m = u_m`, `Δxᵢ = uᵢ + Gᵢ Δx_{i±1}`, one multiply-add per node and lane); if its
//! largest component is below `step_tolerance_m` the solve stops there, with
//! [`Criterion::Step`], without taking it: sweep 2's evaluation of the trial point (the
//! robust factors' kernels above all) is most of an iteration's work, and a step that small
//! would only have been followed by the same stop. The estimate is then the accepted one,
//! with its cost and gradient in the report, short of the step by less than the tolerance.
//!
//! The iteration is written once, over the passes (the tridiagonal [`sweep`](crate::sweep)s,
//! or for a problem with bend factors the pentadiagonal ones of
//! [`block_pentadiagonal`](crate::block_pentadiagonal), whose elimination always evaluates
//! its unary factors itself rather than reading terms parked by the back substitution) and
//! over the block arithmetic of the sweeps: problems whose
//! information matrices are all diagonal (and whose unary factors are sorted) run it with
//! diagonal blocks, `x` and `y` as two decoupled lanes ([`ChainProblem::is_diagonal`]), all
//! others with symmetric 2×2 blocks; the choice is made once, at the top of the solve. The
//! back substitution moves the estimate to the trial point in place; a rejected step (or an
//! unusable one) is undone from the copy it keeps. With robust kernels the trial cost is
//! `F(x) + ΔF`, with `F(x)` the cost of the accepted estimate and `ΔF` summed factor by
//! factor ([`sweep`](crate::sweep)).
//!
//! A linear problem takes one iteration (two sweeps): the Gauss-Newton step is exact, and the
//! gradient at the trial point, computed in sweep 2 at no extra cost, passes the test. With Huber or Cauchy
//! kernels the Newton steps converge quadratically once the inliers are identified, and
//! the IRLS fallback never increases `F` (see [`kernel`](crate::kernel)), so
//! Levenberg-Marquardt's damping stays at 0 unless rounding or an ill-posed problem needs it.
//!
//! # Precision
//!
//! Everything is `f64`. A 100 km route has coordinates up to 10⁵ m; f64's 2⁻⁵² relative
//! precision gives about 2·10⁻¹¹ m resolution there, so centimetre accuracy is kept with a
//! wide margin, and the 10⁻¹⁰ m step and 10⁻⁹ gradient tolerances remain meaningful. In f32
//! the same coordinates would resolve only about 8 mm.

use nalgebra::Vector2;

use crate::block_pentadiagonal::Pentadiagonal;
use crate::error::{Error, Input};
use crate::factors::is_finite_vec;
use crate::kernel::RobustHessian;
use crate::problem::ChainProblem;
use crate::report::{Criterion, Report, Termination};
use crate::sweep::diag::Diag2;
use crate::sweep::full::Full2;
use crate::sweep::{Elimination, Passes, Tridiagonal};
use crate::workspace::{BendScratch, NodeScratch, Workspace};

/// The optimisation method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Method {
    /// Full Gauss-Newton steps (iteratively reweighted for robust kernels), never damped.
    GaussNewton,
    /// Gauss-Newton steps, damped only after a step that would increase the cost.
    #[default]
    LevenbergMarquardt,
}

/// Solver settings. Build a [`Solver`] from them with [`Solver::try_new`], which checks them.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SolverConfig {
    /// Gauss-Newton or Levenberg-Marquardt.
    pub method: Method,
    /// Upper bound on linear solves (accepted or rejected); at least 1. Default 100.
    pub max_iterations: u32,
    /// Converged when `max |∂F/∂x| <` this (cost units per metre); ≥ 0. Default `1e-9`.
    pub gradient_tolerance: f64,
    /// Converged when the largest step component is `<` this, metres; ≥ 0. Default `1e-10`.
    /// After the first accepted step, a step below it is not taken (module docs).
    pub step_tolerance_m: f64,
    /// Initial damping `λ` (Levenberg-Marquardt only); ≥ 0. Default 0: start as Gauss-Newton.
    pub initial_lambda: f64,
    /// `λ` after the first rejection from 0, and the level below which `λ` returns to 0;
    /// > 0. Default `1e-6`.
    pub lambda_floor: f64,
    /// Factor by which `λ` grows on rejection and shrinks on acceptance; > 1. Default 10.
    pub lambda_factor: f64,
    /// Damping beyond which the solve gives up with [`Termination::NumericalFailure`];
    /// ≥ `lambda_floor`. Default `1e12`.
    pub lambda_max: f64,
    /// Hessian of robust unary factors: exact Newton with IRLS fallback (default), or IRLS.
    pub robust_hessian: RobustHessian,
    /// How far, metres, a windowed re-solve of the route map may leave any node from the
    /// exact solve of the whole chain (the route map's
    /// [`solve`](crate::RouteMap::solve); the chain solve itself does not use it); finite and
    /// positive. Default `1e-3` (1 mm). The windowed re-solve stops at a step below a
    /// hundredth of it (or below `step_tolerance_m` if that is larger); the exact solve
    /// ([`solve_full`](crate::RouteMap::solve_full)) at `step_tolerance_m`.
    pub window_tolerance_m: f64,
}

impl Default for SolverConfig {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl SolverConfig {
    /// The defaults, for `const` contexts ([`Default::default`] is the same).
    pub const DEFAULT: Self = SolverConfig {
        method: Method::LevenbergMarquardt,
        max_iterations: 100,
        gradient_tolerance: 1e-9,
        step_tolerance_m: 1e-10,
        initial_lambda: 0.0,
        lambda_floor: 1e-6,
        lambda_factor: 10.0,
        lambda_max: 1e12,
        robust_hessian: RobustHessian::Newton,
        window_tolerance_m: 1e-3,
    };
}

/// The step tolerance of a windowed re-solve, as a fraction of the window tolerance
/// ([`Solver::windowed`]). The step is then not taken (module docs): the estimate stops short
/// of the solve's fixed point by about the remaining steps, `δ / (1 − r)` for a step `δ`
/// and a rate of convergence `r`, which keeps it within a tenth of the window tolerance
/// unless the iteration converges more slowly than `r = 0.9`.
pub(crate) const WINDOW_STEP_FRACTION: f64 = 0.01;

/// A validated solver. Cheap to copy; holds no state between solves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solver {
    config: SolverConfig,
}

impl Solver {
    /// The solver of [`SolverConfig::DEFAULT`], which `try_new` accepts (tested).
    pub(crate) const DEFAULT: Self = Self {
        config: SolverConfig::DEFAULT,
    };

    /// Check `config` and build a solver.
    ///
    /// ```
    /// use cable_graph::{Error, Solver, SolverConfig};
    /// assert!(Solver::try_new(SolverConfig::default()).is_ok());
    /// let bad = SolverConfig { max_iterations: 0, ..SolverConfig::default() };
    /// assert_eq!(Solver::try_new(bad).unwrap_err(), Error::InvalidConfig);
    /// ```
    pub fn try_new(config: SolverConfig) -> Result<Self, Error> {
        let non_negative = |v: f64| v.is_finite() && v >= 0.0;
        let ok = config.max_iterations >= 1
            && non_negative(config.gradient_tolerance)
            && non_negative(config.step_tolerance_m)
            && non_negative(config.initial_lambda)
            && config.lambda_floor.is_finite()
            && config.lambda_floor > 0.0
            && config.lambda_factor.is_finite()
            && config.lambda_factor > 1.0
            && config.lambda_max.is_finite()
            && config.lambda_max >= config.lambda_floor
            && config.initial_lambda <= config.lambda_max
            && config.window_tolerance_m.is_finite()
            && config.window_tolerance_m > 0.0;
        if ok {
            Ok(Solver { config })
        } else {
            Err(Error::InvalidConfig)
        }
    }

    /// The settings.
    pub fn config(&self) -> &SolverConfig {
        &self.config
    }

    /// The solver of a windowed re-solve ([`RouteMap::solve`](crate::RouteMap::solve)), whose
    /// estimate needs to be within `window_tolerance_m` of the exact solve, not within
    /// `step_tolerance_m`: it stops once a step is below [`WINDOW_STEP_FRACTION`] of the window
    /// tolerance (or below `step_tolerance_m`, if that is larger).
    pub(crate) fn windowed(&self) -> Self {
        let step = WINDOW_STEP_FRACTION * self.config.window_tolerance_m;
        Solver {
            config: SolverConfig {
                step_tolerance_m: self.config.step_tolerance_m.max(step),
                ..self.config
            },
        }
    }

    /// Minimise the problem's cost starting from `nodes`, and write the result back to `nodes`.
    ///
    /// All inputs are checked before anything the caller owns is written: on `Err`, `nodes`
    /// is exactly as it was. On `Ok`, `nodes` holds the best accepted estimate, whatever the
    /// [`Termination`]. The solve works in `workspace` (at least one entry per node, and for a
    /// problem with bend factors one bend entry per node as well,
    /// [`Workspace::with_bend`]), never allocates, and uses O(1) stack. It works in place:
    /// `nodes` is the estimate itself, and the workspace holds only the step and the
    /// factorisation. The node estimates are checked
    /// by the first sweep, which only reads them (a NaN or infinite node makes its cost
    /// non-finite); no separate validation pass is made.
    ///
    /// ```
    /// use cable_graph::{Between, ChainProblem, NodeScratch, Solver, SolverConfig, Unary, Workspace};
    /// use nalgebra::Vector2;
    /// // Three nodes 1 m apart, node 0 anchored at the origin, node 2 observed at (2, 1).
    /// let between = [Between::isotropic(Vector2::new(1.0, 0.0), 0.1); 2];
    /// let unary = [
    ///     Unary::isotropic(0, Vector2::zeros(), 0.01),
    ///     Unary::isotropic(2, Vector2::new(2.0, 1.0), 0.1),
    /// ];
    /// let problem = ChainProblem::try_new(3, &between, &unary).unwrap();
    /// let mut nodes = [Vector2::zeros(); 3];
    /// let mut storage = [NodeScratch::ZERO; 3];
    /// let solver = Solver::try_new(SolverConfig::default()).unwrap();
    /// let report = solver.solve(&problem, &mut nodes, &mut Workspace::new(&mut storage)).unwrap();
    /// assert!(report.termination.is_converged());
    /// assert_eq!(report.iterations, 1); // linear: one exact step
    /// assert!(report.final_cost < report.initial_cost);
    /// ```
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn solve(
        &self,
        problem: &ChainProblem<'_>,
        nodes: &mut [Vector2<f64>],
        workspace: &mut Workspace<'_>,
    ) -> Result<Report, Error> {
        if problem.is_bent() {
            // Bent problems are sorted (checked at construction).
            let (ws, bend) = Self::bent_scratch(problem, nodes, workspace)?;
            return if problem.is_diagonal() {
                self.iterate_robust_or_not(problem, nodes, Pentadiagonal::<Diag2>::new(ws, bend))
            } else {
                self.iterate_robust_or_not(problem, nodes, Pentadiagonal::<Full2>::new(ws, bend))
            };
        }
        let ws = Self::scratch(problem, nodes, workspace)?;
        // Diagonal informations decouple x and y: diagonal blocks (sorted unary factors only;
        // the general blocks scatter unsorted ones).
        if problem.is_diagonal() && problem.is_sorted() {
            self.iterate_robust_or_not(problem, nodes, Tridiagonal::<Diag2>::new(ws))
        } else {
            self.iterate_robust_or_not(problem, nodes, Tridiagonal::<Full2>::new(ws))
        }
    }

    /// [`Self::solve`] of a problem that is diagonal with sorted unary factors
    /// ([`ChainProblem::is_diagonal`], [`ChainProblem::is_sorted`]), as the route map's are
    /// by construction: the same result, by the decoupled sweeps only. A program whose
    /// solves all go through here links none of the general path's code (on the embedded
    /// tracker, about 40 kB of `.text`).
    ///
    /// A problem with bend factors is accepted if it is diagonal (its unary factors are
    /// sorted by construction), and solved by the pentadiagonal passes over diagonal blocks.
    ///
    /// # Errors
    /// Those of [`Self::solve`], and [`Error::NotDecoupled`] for a problem that needs the
    /// general path (`nodes` is then unchanged).
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn solve_decoupled(
        &self,
        problem: &ChainProblem<'_>,
        nodes: &mut [Vector2<f64>],
        workspace: &mut Workspace<'_>,
    ) -> Result<Report, Error> {
        if problem.is_bent() {
            let (ws, bend) = Self::bent_scratch(problem, nodes, workspace)?;
            if !problem.is_diagonal() {
                return Err(Error::NotDecoupled);
            }
            return self.iterate_robust_or_not(
                problem,
                nodes,
                Pentadiagonal::<Diag2>::new(ws, bend),
            );
        }
        let ws = Self::scratch(problem, nodes, workspace)?;
        if !(problem.is_diagonal() && problem.is_sorted()) {
            return Err(Error::NotDecoupled);
        }
        self.iterate_robust_or_not(problem, nodes, Tridiagonal::<Diag2>::new(ws))
    }

    /// The workspace's first `n` entries, once `nodes` is checked to hold one per node.
    fn scratch<'w>(
        problem: &ChainProblem<'_>,
        nodes: &[Vector2<f64>],
        workspace: &'w mut Workspace<'_>,
    ) -> Result<&'w mut [NodeScratch], Error> {
        workspace.nodes_mut(Self::node_count(problem, nodes)?)
    }

    /// The first `n` entries of both storages of a bent problem, once `nodes` is checked.
    fn bent_scratch<'w>(
        problem: &ChainProblem<'_>,
        nodes: &[Vector2<f64>],
        workspace: &'w mut Workspace<'_>,
    ) -> Result<(&'w mut [NodeScratch], &'w mut [BendScratch]), Error> {
        workspace.bent_mut(Self::node_count(problem, nodes)?)
    }

    /// The problem's node count `n`, once `nodes` is checked to hold one estimate per node
    /// (their values are checked by the first sweep).
    fn node_count(problem: &ChainProblem<'_>, nodes: &[Vector2<f64>]) -> Result<usize, Error> {
        let n = problem.len();
        if nodes.len() == n {
            Ok(n)
        } else {
            Err(Error::LengthMismatch {
                input: Input::Node,
                expected: n,
                found: nodes.len(),
            })
        }
    }

    /// [`iterate`](Self::iterate) with `ROBUST = problem.is_robust()`.
    fn iterate_robust_or_not<P: Passes>(
        &self,
        problem: &ChainProblem<'_>,
        nodes: &mut [Vector2<f64>],
        mut passes: P,
    ) -> Result<Report, Error> {
        if problem.is_robust() {
            self.iterate::<P, true>(problem, nodes, &mut passes)
        } else {
            self.iterate::<P, false>(problem, nodes, &mut passes)
        }
    }

    /// The iteration proper, in place on `nodes` (the estimate `x`, the best accepted one on
    /// return), with `n` entries of storage in `passes`. `ROBUST` must be
    /// `problem.is_robust()`; the passes must suit the problem (their block type: [`Diag2`]
    /// requires `problem.is_diagonal() && problem.is_sorted()`; [`Pentadiagonal`] passes for
    /// a bent problem, [`Tridiagonal`] ones otherwise).
    ///
    /// The nodes are validated by the first elimination sweep, which only reads them: every
    /// node is in at least one between factor (`n ≥ 2`), whose `rᵀΩr` enters the cost through
    /// `+`, `−` and `×` only, so a NaN or infinite coordinate always makes the cost non-finite
    /// (`∞ · 0` and `∞ − ∞` are NaN). Only then is a search for the offending node needed; a
    /// finite cost proves all nodes finite, so no separate validation pass is made.
    fn iterate<P: Passes, const ROBUST: bool>(
        &self,
        problem: &ChainProblem<'_>,
        nodes: &mut [Vector2<f64>],
        passes: &mut P,
    ) -> Result<Report, Error> {
        let cfg = &self.config;
        let damped = cfg.method == Method::LevenbergMarquardt;
        let robust = ROBUST;
        // Without robust kernels both Hessians are the same exact one; skip the fallback.
        let preferred = if robust {
            cfg.robust_hessian
        } else {
            RobustHessian::Irls
        };
        let mut elimination = Elimination {
            lambda: if damped { cfg.initial_lambda } else { 0.0 },
            hessian: preferred,
            reuse: false,
        };
        let mut report = Report {
            iterations: 0,
            initial_cost: f64::NAN,
            final_cost: f64::NAN,
            max_gradient: f64::NAN,
            lambda: elimination.lambda,
            termination: Termination::NumericalFailure,
        };

        // An accepted step has been taken: from then on a step below the tolerance is not
        // taken (module docs).
        let mut stepped = false;
        let termination = loop {
            // Sweep 1 at the current estimate: cost, gradient, and the factorisation.
            let lin = passes.eliminate::<ROBUST>(problem, nodes, &elimination);
            // Whatever happens next, the parked terms are consumed (or overwritten).
            elimination.reuse = false;
            if report.iterations == 0 && report.initial_cost.is_nan() {
                if !lin.cost.is_finite()
                    && let Some(index) = nodes.iter().position(|x| !is_finite_vec(x))
                {
                    // Nothing has been written to `nodes` yet.
                    return Err(Error::NonFinite {
                        input: Input::Node,
                        index,
                    });
                }
                report.initial_cost = lin.cost;
                report.final_cost = lin.cost;
                report.max_gradient = lin.max_gradient;
                if !(lin.cost.is_finite() && lin.max_gradient.is_finite()) {
                    break Termination::NumericalFailure;
                }
                if lin.max_gradient < cfg.gradient_tolerance {
                    break Termination::Converged(Criterion::Gradient);
                }
            }
            if report.iterations >= cfg.max_iterations {
                break Termination::IterationLimit;
            }
            report.iterations += 1;

            if lin.factorised.is_err() {
                if elimination.hessian == RobustHessian::Newton {
                    // Negative curvature of outliers can make the exact H indefinite; the IRLS
                    // Hessian is positive definite whenever the problem is well posed.
                    elimination.hessian = RobustHessian::Irls;
                    continue;
                }
                if !damped {
                    break Termination::NumericalFailure;
                }
                match self.raise(elimination.lambda) {
                    Some(l) => {
                        elimination.lambda = l;
                        continue;
                    }
                    None => break Termination::NumericalFailure,
                }
            }

            // After an accepted step, a step below the tolerance is not worth sweep 2, whose
            // evaluation of the trial point is most of an iteration's work.
            if stepped && passes.predicted_step() < cfg.step_tolerance_m {
                break Termination::Converged(Criterion::Step);
            }
            // Sweep 2: the step, x moved to the trial point, its cost and gradient there.
            let trial = passes.back::<ROBUST>(problem, nodes, preferred, report.final_cost);
            if !trial.max_step.is_finite() {
                // The step is unusable: back to the accepted estimate.
                passes.restore(nodes);
                break Termination::NumericalFailure;
            }
            // `delta` is the cost change summed factor by factor, accurate where the
            // difference of the two totals would be rounding noise. Without robust kernels
            // F is quadratic with Hessian H, and the step solves (H + λ diag H) Δx = −g, so
            // ΔF = ½ gᵀΔx − ½ λ Δxᵀ diag(H) Δx < 0 exactly: no test needed, only finiteness.
            let accept = trial.cost.is_finite()
                && trial.max_gradient.is_finite()
                && (!robust || trial.delta <= 0.0);
            if accept {
                // The sweep has already moved x to the trial point.
                stepped = true;
                elimination.hessian = preferred;
                // With robust kernels, sweep 2 parked the unary terms at the accepted point,
                // with this Hessian.
                elimination.reuse = ROBUST && P::PARKS && problem.is_sorted();
                report.final_cost = trial.cost;
                report.max_gradient = trial.max_gradient;
                if elimination.lambda > 0.0 {
                    elimination.lambda /= cfg.lambda_factor;
                    if elimination.lambda < cfg.lambda_floor {
                        elimination.lambda = 0.0;
                    }
                }
                if trial.max_gradient < cfg.gradient_tolerance {
                    break Termination::Converged(Criterion::Gradient);
                }
                if trial.max_step < cfg.step_tolerance_m {
                    break Termination::Converged(Criterion::Step);
                }
            } else {
                // Back at x; the next sweep 1 re-linearises there, with the IRLS Hessian,
                // whose full step cannot increase the cost (kernel docs).
                passes.restore(nodes);
                let rejected = elimination.hessian;
                elimination.hessian = RobustHessian::Irls;
                if trial.max_step < cfg.step_tolerance_m {
                    break Termination::Converged(Criterion::Step);
                }
                if rejected == RobustHessian::Newton {
                    continue;
                }
                if !damped {
                    break Termination::NumericalFailure;
                }
                match self.raise(elimination.lambda) {
                    Some(l) => elimination.lambda = l,
                    None => break Termination::NumericalFailure,
                }
            }
        };
        report.lambda = elimination.lambda;
        report.termination = termination;
        Ok(report)
    }

    /// The next, larger damping, or `None` past `lambda_max`.
    fn raise(&self, lambda: f64) -> Option<f64> {
        let cfg = &self.config;
        let next = if lambda < cfg.lambda_floor {
            cfg.lambda_floor
        } else {
            lambda * cfg.lambda_factor
        };
        (next <= cfg.lambda_max).then_some(next)
    }
}
