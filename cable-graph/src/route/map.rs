//! The route map: prior nodes, the consecutive-observation filter, association, the robust
//! solve and the queries the tracker needs.

mod follow_up;
#[cfg(test)]
mod tests;

use core::marker::PhantomData;

use cable_catenary::{CableParams, Envelope, SigmaLimits};
use cable_frame::{CablePoint, SurveyInterval};
use nalgebra::{Matrix2, Vector2};

use super::association::associate;
use super::config::{AnchorCorrelation, RouteMapConfig, sigma_in_range, within_coordinate_range};
use super::error::{Capacity, RouteError};
use super::grid::Grid;
use super::index::{self, node_factors};
use super::nearest;
use super::outcome::{FilterOutcome, RouteNode, SolveReport};
use super::storage::{FactorSlot, NO_FACTOR, NodeSlot, ObservationSlot, RouteStorage};
use super::store::RouteStore;
use super::window::{self, GainBound, Lanes};
#[cfg(feature = "marginals")]
use crate::marginal_covariances;
use crate::{Bend, Between, ChainProblem, Kernel, Solver, SolverConfig, Unary, Workspace};

/// Relative tolerance on the prior's even spacing.
const SPACING_TOLERANCE: f64 = 1e-6;

/// The run the filter is currently building.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Run {
    /// Index of its first observation slot (its slots are sorted by `x_c`).
    start: usize,
    /// Observations in it.
    len: usize,
    /// Whether it reached `N_obs`.
    accepted: bool,
    /// Index (after the anchors) of its first observation factor.
    factor_start: usize,
    /// The latest observation, in arrival order: the next one must be within `d_obs` of it.
    last: CablePoint,
}

/// The latest accepted evidence, for the windowed re-solve: the nodes whose factors it
/// changed, and its run's observation factors.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Evidence {
    lo: usize,
    hi: usize,
    /// `factors[.0 .. .1]`.
    factors: (usize, usize),
}

/// What a new route's prior and configuration were checked to give, before anything is
/// written.
#[derive(Clone, Copy, Debug)]
struct Checked {
    grid: Grid,
    interval: SurveyInterval,
    solver: Solver,
}

impl Checked {
    /// Checks `prior`, the node capacity and, for a curvature shape prior, the bend capacity
    /// (`capacity`), the envelope's `sigma_max` (the anchor's default standard deviation)
    /// and the solver settings, in that order.
    fn new(
        config: &RouteMapConfig,
        limits: SigmaLimits,
        prior: &[CablePoint],
        capacity: (usize, usize),
    ) -> Result<Self, RouteError> {
        let n = prior.len();
        let grid = check_prior(prior)?;
        let (node_capacity, bend_capacity) = capacity;
        if n > node_capacity {
            return Err(RouteError::StorageTooSmall {
                what: Capacity::Nodes,
                required: n,
                provided: node_capacity,
            });
        }
        if config.is_bent() && n > bend_capacity {
            return Err(RouteError::StorageTooSmall {
                what: Capacity::Bend,
                required: n,
                provided: bend_capacity,
            });
        }
        if !sigma_in_range(limits.max_m()) {
            return Err(RouteError::InvalidConfig(
                super::error::ConfigField::SigmaMax,
            ));
        }
        let solver = Solver::try_new(SolverConfig {
            max_iterations: config.max_iterations(),
            ..SolverConfig::default()
        })
        .map_err(|_| RouteError::InvalidConfig(super::error::ConfigField::MaxIterations))?;
        let interval = SurveyInterval::try_new(grid.first_m, grid.last_m)
            .map_err(|_| RouteError::PriorNotIncreasing { index: n - 1 })?;
        Ok(Self {
            grid,
            interval,
            solver,
        })
    }
}

/// The interval of an idle map, which has no route: a placeholder, never read as one.
const IDLE_INTERVAL: SurveyInterval = match SurveyInterval::try_new(0.0, 1.0) {
    Ok(interval) => interval,
    // Evaluated at compile time: this arm cannot be reached at run time.
    Err(_) => panic!("[0, 1] is an interval"),
};

/// The cable route map (see the [module docs](super)).
///
/// `E` is the capacity of the catenary envelope's table. `S` is where its arrays live
/// ([`RouteStore`]): borrowed caller slices, [`RouteStorage<'a>`](RouteStorage) (the
/// default, `'a` their lifetime), or owned arrays,
/// [`RouteBuffers`](super::RouteBuffers) (then `'a` is unused: [`OwnedRouteMap`]).
#[derive(Debug)]
pub struct RouteMap<'a, const E: usize, S = RouteStorage<'a>> {
    config: RouteMapConfig,
    solver: Solver,
    envelope: Envelope<E>,
    storage: S,
    /// The borrowed storage's lifetime, for the default `S`.
    borrow: PhantomData<&'a mut ()>,
    grid: Grid,
    interval: SurveyInterval,
    anchor_information: f64,
    /// The shape factors' along information and heading allowance, fixed at install.
    shape: ShapeModel,
    /// Accepted observations: the envelope sources, `observations[..committed]`.
    committed: usize,
    /// Observation factors in use, `unary[n .. n + factors]`.
    factors: usize,
    run: Option<Run>,
    /// What the last accepted observation changed; `None` before the first, and after a
    /// follow-up starts.
    evidence: Option<Evidence>,
    last_time_s: f64,
}

impl<'a, const E: usize, S: RouteStore> RouteMap<'a, E, S> {
    /// A route map over `prior` (cable-frame nodes evenly spaced along `x_c`, increasing, as
    /// [`CableFrame::resample_into`](cable_frame::CableFrame::resample_into) makes them).
    ///
    /// ```
    /// use cable_frame::CablePoint;
    /// use cable_graph::{RouteBuffers, RouteMap, RouteMapConfig};
    /// use cable_catenary::{CableParams, Envelope, SigmaLimits};
    /// let envelope =
    ///     Envelope::<2048>::try_new(CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.1)?;
    /// let prior: Vec<CablePoint> =
    ///     (0..100).map(|i| CablePoint::new(1.2 * i as f64, 7.5)).collect();
    /// let mut buffers = Box::new(RouteBuffers::<100, 64>::new());
    /// let mut map =
    ///     RouteMap::try_new(RouteMapConfig::paper_trial(), envelope, &prior, buffers.storage())?;
    /// // Three consecutive observations on the true cable at y_c = 0 (7.5 m off the prior).
    /// for (i, x) in [40.0, 40.9, 41.8].into_iter().enumerate() {
    ///     map.add_observation(CablePoint::new(x, 0.0), 4.5 * i as f64)?;
    /// }
    /// assert!(map.lateral_m(41.0).unwrap().abs() < 1.0);
    /// assert_eq!(map.sigma_m(41.0), 3.0); // sigma_min at the run
    /// assert_eq!(map.accepted_count(), 3);
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// [`RouteError::TooFewNodes`], [`RouteError::NonFinitePrior`],
    /// [`RouteError::PriorNotIncreasing`], [`RouteError::PriorNotEvenlySpaced`],
    /// [`RouteError::StorageTooSmall`] when the storage holds fewer nodes than the prior (or,
    /// for a configuration with a curvature shape prior, its bend slices do:
    /// [`Capacity::Bend`](super::Capacity)),
    /// [`RouteError::InvalidConfig`] with [`ConfigField::SigmaMax`](super::ConfigField) for
    /// an envelope whose `sigma_max` is outside [`MIN_SIGMA_M`, `MAX_SIGMA_M`](super::MAX_SIGMA_M)
    /// (it is the anchor's default standard deviation), or for an iteration limit the solver
    /// refuses.
    pub fn try_new(
        config: RouteMapConfig,
        envelope: Envelope<E>,
        prior: &[CablePoint],
        storage: S,
    ) -> Result<Self, RouteError> {
        let view = storage.view();
        let capacity = (view.node_capacity(), view.bend_capacity());
        let checked = Checked::new(&config, envelope.limits(), prior, capacity)?;
        let mut map = Self::idle_with(storage, envelope);
        map.install(config, checked, prior)?;
        Ok(map)
    }

    /// A map with no route yet, in `storage`, for a `static` initialiser: it holds no nodes
    /// ([`Self::is_empty`]), refuses observations and solves
    /// ([`RouteError::TooFewNodes`]), and answers queries as a map without observations
    /// would beyond its route (`lateral_m` is `None`, `sigma_m` the paper trial's
    /// `sigma_max`). [`Self::restart`] gives it a route in place.
    ///
    /// ```
    /// use cable_catenary::{CableParams, SigmaLimits};
    /// use cable_frame::CablePoint;
    /// use cable_graph::{OwnedRouteMap, RouteBuffers, RouteMapConfig};
    /// // The map, its envelope table and its arrays: one value, built at compile time.
    /// static mut MAP: OwnedRouteMap<512, 100, 64> = OwnedRouteMap::idle(RouteBuffers::new());
    /// let mut map = Box::new(OwnedRouteMap::<512, 100, 64>::idle(RouteBuffers::new()));
    /// assert!(map.is_empty());
    /// let prior: Vec<CablePoint> = (0..100).map(|i| CablePoint::new(1.2 * i as f64, 7.5)).collect();
    /// let (cable, limits) = (CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL);
    /// map.restart(RouteMapConfig::paper_trial(), cable, limits, 0.5, &prior)?;
    /// assert_eq!((map.len(), map.lateral_m(60.0)), (100, Some(7.5)));
    /// # Ok::<(), cable_graph::RouteError>(())
    /// ```
    #[must_use]
    pub const fn idle(storage: S) -> Self {
        Self::idle_with(storage, Envelope::empty())
    }

    const fn idle_with(storage: S, envelope: Envelope<E>) -> Self {
        Self {
            config: RouteMapConfig::paper_trial(),
            solver: Solver::DEFAULT,
            envelope,
            storage,
            borrow: PhantomData,
            grid: Grid::EMPTY,
            interval: IDLE_INTERVAL,
            anchor_information: 0.0,
            shape: ShapeModel::PAPER_IDLE,
            committed: 0,
            factors: 0,
            run: None,
            evidence: None,
            last_time_s: f64::NEG_INFINITY,
        }
    }

    /// Makes this map, in place, the one [`Self::try_new`] would build over `prior` with
    /// `config` and the envelope [`Envelope::try_new`] would integrate for `cable`, `limits`
    /// and `envelope_step_m`: the envelope table is rebuilt in its place
    /// ([`Envelope::rebuild`]) and the prior written into the storage the map holds, so no
    /// map, envelope or storage is built on the stack (for the owned
    /// [`RouteBuffers`](super::RouteBuffers) of a microcontroller's `static`). Whatever the
    /// map held before (a route, observations, or nothing: [`Self::idle`]) is dropped.
    ///
    /// # Errors
    /// Those of [`Self::try_new`] for the prior, the storage (its capacity) and the
    /// configuration, and [`RouteError::InvalidConfig`] with
    /// [`ConfigField::EnvelopeStep`](super::ConfigField) for a step the catenary refuses.
    /// Everything is checked before anything is written, so on error the map is exactly as
    /// it was. (The one later failure would be [`RouteError::Solver`] from the first
    /// marginal computation, which a validated map does not produce; the map would then be
    /// left idle.)
    pub fn restart(
        &mut self,
        config: RouteMapConfig,
        cable: CableParams,
        limits: SigmaLimits,
        envelope_step_m: f64,
        prior: &[CablePoint],
    ) -> Result<(), RouteError> {
        let checked = Checked::new(&config, limits, prior, self.capacity())?;
        // The step is the envelope's only input left to check; `rebuild` checks it before
        // it writes anything, and it is the first write.
        self.envelope
            .rebuild(cable, limits, envelope_step_m)
            .map_err(|_| RouteError::InvalidConfig(super::error::ConfigField::EnvelopeStep))?;
        self.install(config, checked, prior)
    }

    /// Writes a checked prior and configuration into the map (over its current envelope):
    /// the route, cleared observations, and the first marginals.
    fn install(
        &mut self,
        config: RouteMapConfig,
        checked: Checked,
        prior: &[CablePoint],
    ) -> Result<(), RouteError> {
        let Checked {
            grid,
            interval,
            solver,
        } = checked;
        let n = grid.n;
        let sigma_max = self.envelope.limits().max_m();
        let anchor_sigma = config.anchor_sigma_m().unwrap_or(sigma_max);
        let group = match config.anchor_correlation() {
            AnchorCorrelation::Independent => 1.0,
            AnchorCorrelation::CatenaryLength => {
                let length_m = self
                    .envelope
                    .distance_to_reach_m(sigma_max)
                    .unwrap_or_else(|| self.envelope.covered_m());
                libm::round(length_m / grid.spacing_m).clamp(1.0, n as f64)
            }
        };
        let slices = self.storage.view_mut();
        for (slot, p) in slices.nodes.iter_mut().zip(prior) {
            *slot = NodeSlot {
                prior: *p,
                ..NodeSlot::ZERO
            };
        }
        for (x, p) in slices.estimate.iter_mut().zip(prior) {
            *x = Vector2::new(p.along_m, p.normal_m);
        }
        self.shape = ShapeModel::new(&config, &self.envelope, grid.spacing_m);
        self.config = config;
        self.solver = solver;
        self.grid = grid;
        self.interval = interval;
        self.anchor_information = 1.0 / (group * anchor_sigma * anchor_sigma);
        self.committed = 0;
        self.factors = 0;
        self.run = None;
        self.evidence = None;
        self.last_time_s = f64::NEG_INFINITY;
        // All residuals are zero: this only computes the marginals.
        if let Err(e) = self.solve_full() {
            self.grid = Grid::EMPTY;
            return Err(e);
        }
        Ok(())
    }

    /// Feeds one observation (cable-frame position, time of its image) to the consecutive
    /// filter, with the configured observation sigma: [`Self::add_observation_with_sigma_m`]
    /// at [`RouteMapConfig::observation_sigma_m`].
    ///
    /// # Errors
    /// Those of [`Self::add_observation_with_sigma_m`] but
    /// [`RouteError::InvalidObservationSigma`]. On error the map is exactly as it was.
    ///
    /// Its no-panic proof is that of [`Self::add_observation_with_sigma_m`], which it calls
    /// inlined.
    #[inline(always)]
    pub fn add_observation(
        &mut self,
        observation: CablePoint,
        time_s: f64,
    ) -> Result<FilterOutcome, RouteError> {
        self.add_observation_with_sigma_m(observation, time_s, self.config.observation_sigma_m())
    }

    /// Feeds one observation (cable-frame position, time of its image, its standard
    /// deviation) to the consecutive filter. A run is a sequence of observations each within
    /// `d_obs` (Euclidean, in the cable frame) of the previous one; when it reaches `N_obs`
    /// observations (spanning at least [`RouteMapConfig::min_run_span_m`] in `x_c`) it is
    /// accepted: its observations become envelope sources, it is
    /// associated with the nodes and the map is re-solved. Each later observation of the same
    /// run is accepted as it comes, and re-associates the run and re-solves (one windowed
    /// re-solve, [`Self::solve`], per accepted observation: the map is always current, within
    /// the window tolerance, at a cost that does not grow with the route's length; batching
    /// would save solves at the price of a stale map during the run).
    ///
    /// `sigma_m` is the observation's isotropic standard deviation, m, floored at the
    /// configured [`RouteMapConfig::observation_sigma_m`] (the detector's own accuracy: a
    /// smaller value gives exactly the result of [`Self::add_observation`]). It is kept with
    /// the observation, so the observation keeps its weight `1 / sigma^2` through every
    /// re-association, re-solve and follow-up; a factor interpolated between two
    /// observations takes the larger of their sigmas (module `association`).
    ///
    /// # Errors
    /// [`RouteError::InvalidObservationSigma`] unless `sigma_m` is positive and at most
    /// [`MAX_SIGMA_M`](super::MAX_SIGMA_M) (a smaller one than [`MIN_SIGMA_M`](super::MIN_SIGMA_M)
    /// is floored at the configured sigma, which is at least that),
    /// [`RouteError::NonFiniteObservation`], [`RouteError::ObservationOffRoute`] (beyond the
    /// route ends by more than one spacing, or beyond [`MAX_COORDINATE_M`](super::MAX_COORDINATE_M)
    /// across it), [`RouteError::TimeReversed`],
    /// [`RouteError::CapacityExhausted`]. On error the map is exactly as it was.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn add_observation_with_sigma_m(
        &mut self,
        observation: CablePoint,
        time_s: f64,
        sigma_m: f64,
    ) -> Result<FilterOutcome, RouteError> {
        if self.grid.n < 2 {
            // An idle map: no route to observe.
            return Err(RouteError::TooFewNodes);
        }
        if !(sigma_m.is_finite() && sigma_m > 0.0 && sigma_m <= super::MAX_SIGMA_M) {
            return Err(RouteError::InvalidObservationSigma);
        }
        if !(observation.is_finite() && time_s.is_finite()) {
            return Err(RouteError::NonFiniteObservation);
        }
        let h = self.grid.spacing_m;
        if observation.along_m < self.grid.first_m - h
            || observation.along_m > self.grid.last_m + h
            || !within_coordinate_range(&observation)
        {
            return Err(RouteError::ObservationOffRoute);
        }
        if time_s < self.last_time_s {
            return Err(RouteError::TimeReversed);
        }
        let slot = ObservationSlot {
            point: observation,
            time_s,
            sigma_m: sigma_m.max(self.config.observation_sigma_m()),
        };
        let outcome = match self.run {
            Some(run) if continues_run(&run.last, &observation, &self.config) => {
                self.extend_run(run, slot)?
            }
            _ => self.start_run(slot)?,
        };
        self.last_time_s = time_s;
        Ok(outcome)
    }

    /// Breaks the current run (tracking was lost): the next observation starts a new run. A
    /// run that had not reached `N_obs` is dropped. Nothing is re-solved: accepted
    /// observations were solved for as they came.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn end_run(&mut self) {
        self.run = None;
    }

    /// Re-solves the map from its current estimate about the latest accepted evidence: a
    /// window of nodes around the newest run, derived from the factors so that no node should
    /// end farther than [`SolverConfig::window_tolerance_m`] (default 1 mm) from where the
    /// exact solve of the whole chain would put it (property-tested against that solve, run
    /// after run, where the robust cost has one minimum; a run many sigmas off the estimate
    /// can settle elsewhere than in the full solve, see the `window` module), the window's
    /// neighbours held at their current
    /// estimates (the rule and its derivation are in the `window` module of the source). This
    /// is what every accepted observation does during a survey. Before any run is accepted,
    /// and when the window would cover more than half the chain, it is the full solve
    /// ([`Self::solve_full`]).
    ///
    /// Time O(w) per solver iteration for a window of `w` nodes, plus O(w + F_w) for the
    /// `F_w` observation factors on its nodes (indexed by node: the factors elsewhere are not
    /// visited); memory: the map's storage, nothing else. The window's width depends on the factors, not on the route's length:
    /// where the route is free it is tens of nodes beyond the stretch the run stiffened. The
    /// marginal covariances are recomputed inside the window, conditioned on the held
    /// neighbours (slightly too small near the window's ends), and kept elsewhere; the
    /// report's costs are those of the window's problem.
    ///
    /// # Errors
    /// [`RouteError::Solver`] if the solver layer refuses the problem, which a validated map
    /// does not produce; the estimate is then unchanged.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    // Inlined into `add_observation` and `start_follow_up` for their proofs: out of line,
    // `solve` ends up free of panic paths but LLVM does not mark it `nounwind` (the inference
    // runs before the optimisations that remove them), so a call to it counts as unwinding.
    #[cfg_attr(feature = "no-panic", inline(always))]
    pub fn solve(&mut self) -> Result<SolveReport, RouteError> {
        self.resolve(true)
    }

    /// The exact solve of the whole chain from its current estimate (robust Gauss-Newton /
    /// Levenberg-Marquardt, O(n) per iteration), with the envelope bookkeeping rebuilt
    /// (O(n + m) for `m` accepted observations) and all marginal covariances recomputed
    /// (O(n)). Call it at the end of a survey, and whenever the map must be exact rather than
    /// within the window tolerance; memory: the map's storage, nothing else.
    ///
    /// # Errors
    /// [`RouteError::Solver`] if the solver layer refuses the problem, which a validated map
    /// does not produce; the estimate is then unchanged.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    #[cfg_attr(feature = "no-panic", inline(always))]
    pub fn solve_full(&mut self) -> Result<SolveReport, RouteError> {
        self.resolve(false)
    }

    /// Sets the window tolerance of [`Self::solve`] (default 1 mm), m.
    ///
    /// # Errors
    /// [`RouteError::Solver`] with [`Error::InvalidConfig`](crate::Error::InvalidConfig)
    /// unless it is finite and positive (the check of [`Solver::try_new`]); the map is then
    /// unchanged.
    pub fn set_window_tolerance_m(&mut self, tolerance_m: f64) -> Result<(), RouteError> {
        self.solver = Solver::try_new(SolverConfig {
            window_tolerance_m: tolerance_m,
            ..*self.solver.config()
        })?;
        Ok(())
    }

    /// The windowed re-solve about the latest evidence (`windowed`, see [`Self::solve`]) or
    /// the full solve. One call of the solver in one loop: the proofs of the entry points
    /// need the solver inlined, which several call sites would prevent.
    #[cfg_attr(feature = "no-panic", inline(always))]
    fn resolve(&mut self, windowed: bool) -> Result<SolveReport, RouteError> {
        let n = self.grid.n;
        if n < 2 {
            // An idle map: nothing to solve.
            return Err(RouteError::TooFewNodes);
        }
        // The window's bound (module `window`) rests on the chain being tridiagonal: a map
        // with bend factors solves the whole chain every time.
        let windowed = windowed && !self.shape.is_bent();
        let tolerance = self.solver.config().window_tolerance_m;
        let tau = 0.5 * tolerance;
        // Within the window tolerance, not the exact fixed point: the windowed solve stops at
        // a step of a fraction of that tolerance, whatever window it takes.
        let solver = if windowed {
            self.solver.windowed()
        } else {
            self.solver
        };
        // Evidence that already spans half the chain with the first margins gets the full
        // solve at once (a short route, or one the envelope covers).
        let evidence = self
            .evidence
            .filter(|e| windowed && e.hi.saturating_sub(e.lo) + 2 * window::FIRST_MARGIN < n / 2);
        let residual = evidence.map_or([0.0, 0.0], |e| self.evidence_residual(&e));
        if let Some(e) = evidence {
            self.run_curvature(e.factors);
        }
        let mut margin = [window::FIRST_MARGIN; 2];
        // Nodes beyond each evidence edge whose observation curvature is written (at the
        // estimate before this re-solve: a window only moves nodes within them).
        let mut curved = [0; 2];
        // Each windowed round that does not return doubles a margin; once a margin exceeds
        // n there is no window, and the full solve returns.
        loop {
            let window = evidence.and_then(|e| {
                let (lo, lo_margin) =
                    self.window_end(e.lo, margin, residual, tau, false, &mut curved[0])?;
                let (hi, hi_margin) =
                    self.window_end(e.hi, margin, residual, tau, true, &mut curved[1])?;
                (hi.saturating_sub(lo) < n / 2).then_some((lo, hi, [lo_margin, hi_margin]))
            });
            let (lo, hi) = match window {
                Some((lo, hi, m)) => {
                    margin = m;
                    (lo, hi)
                }
                None => {
                    self.rebuild_nearest();
                    (0, n - 1)
                }
            };
            let before = (self.estimate_at(lo), self.estimate_at(hi));
            let report = self.solve_range(lo, hi, &solver)?;
            if window.is_none() {
                return Ok(report);
            }
            // A window end that moved by more than the tolerance: its held neighbour would
            // have moved about as much, which the bound did not foresee.
            let moved = |old: Option<Vector2<f64>>, new: Option<Vector2<f64>>| match (old, new) {
                (Some(a), Some(b)) => {
                    libm::fabs(a.x - b.x) > tolerance || libm::fabs(a.y - b.y) > tolerance
                }
                _ => false,
            };
            let grow_lo = lo > 0 && moved(before.0, self.estimate_at(lo));
            let grow_hi = hi + 1 < n && moved(before.1, self.estimate_at(hi));
            if !(grow_lo || grow_hi) {
                return Ok(report);
            }
            if grow_lo {
                margin[0] = margin[0].saturating_mul(2);
            }
            if grow_hi {
                margin[1] = margin[1].saturating_mul(2);
            }
        }
    }

    /// Rebuilds the envelope bookkeeping from all accepted observations, O(n + m).
    #[cfg_attr(feature = "no-panic", inline(always))]
    fn rebuild_nearest(&mut self) {
        let n = self.grid.n;
        let committed = self.committed;
        let RouteStorage {
            nodes,
            observations,
            ..
        } = self.storage.view_mut();
        nearest::rebuild(
            nodes.get_mut(..n).unwrap_or(&mut []),
            observations.get(..committed).unwrap_or(&[]),
            &self.grid,
        );
    }

    /// The window's end on one side of the evidence edge `edge` (`right`: towards the last
    /// node): the first margin, doubled from `margin`, whose gain bound brings
    /// `residual` below `tau` (module `window`), and that margin. `None` when the margin
    /// outgrows the chain. `curved` is how many nodes beyond the edge have their observation
    /// curvature written in this re-solve; the bound of a margin writes the rest of its own.
    #[cfg_attr(feature = "no-panic", inline(always))]
    fn window_end(
        &mut self,
        edge: usize,
        margin: [usize; 2],
        residual: Lanes,
        tau: f64,
        right: bool,
        curved: &mut usize,
    ) -> Option<(usize, usize)> {
        let n = self.grid.n;
        let mut m = if right { margin[1] } else { margin[0] };
        while m <= n {
            let held = if right {
                edge.checked_add(m).filter(|&b| b < n)
            } else {
                edge.checked_sub(m)
            };
            let Some(held) = held else {
                // The margin reaches the chain's end: nothing to hold there.
                return Some((if right { n - 1 } else { 0 }, m));
            };
            if m > *curved {
                // The nodes at distances `curved + 1 ..= m` from the edge.
                let (first, last) = if right {
                    (edge + *curved + 1, held)
                } else {
                    (held, edge - *curved - 1)
                };
                self.observation_curvature(first, last);
                *curved = m;
            }
            let mut bound = GainBound::START;
            // From the held node towards the evidence: node j's shape informations on the
            // held side and on the evidence side.
            for step in 0..m {
                let (j, outer, inner) = if right {
                    let j = held - step;
                    (j, j, j.wrapping_sub(1))
                } else {
                    let j = held + step;
                    (j, j.wrapping_sub(1), j)
                };
                let observed = self.nodes_slice().get(j).map_or(0.0, |s| s.curvature);
                let k = self.anchor_information;
                bound.step(
                    self.shape_information(outer),
                    self.shape_information(inner),
                    [k, k + observed],
                );
            }
            if bound.within(residual, tau) {
                return Some((if right { held - 1 } else { held + 1 }, m));
            }
            m = m.saturating_mul(2);
        }
        None
    }

    /// The along and lateral shape information of segment `i` (joining nodes `i` and
    /// `i + 1`) at the current envelope bookkeeping; 0 for a segment that does not exist.
    #[cfg_attr(feature = "no-panic", inline(always))]
    fn shape_information(&self, i: usize) -> Lanes {
        let nodes = self.nodes_slice();
        match (nodes.get(i), nodes.get(i.wrapping_add(1))) {
            (Some(a), Some(b)) => {
                let f = shape_factor(&self.envelope, &self.shape_model(), a, b);
                [f.information.m11, f.information.m22]
            }
            _ => [0.0, 0.0],
        }
    }

    #[cfg_attr(feature = "no-panic", inline(always))]
    const fn shape_model(&self) -> ShapeModel {
        self.shape
    }

    /// The store's node capacity and bend capacity.
    fn capacity(&self) -> (usize, usize) {
        let view = self.storage.view();
        (view.node_capacity(), view.bend_capacity())
    }

    #[cfg_attr(feature = "no-panic", inline(always))]
    fn estimate_at(&self, i: usize) -> Option<Vector2<f64>> {
        self.storage.view().estimate.get(i).copied()
    }

    /// Writes the observation curvature of the nodes of the run's factors `factors` (a block
    /// of consecutive nodes), so that a node the run's next re-association leaves without
    /// factors keeps the curvature of the last re-solve in which it had some, as every
    /// node does (it is read only if a window's bound reaches it).
    #[cfg_attr(feature = "no-panic", inline(always))]
    fn run_curvature(&mut self, factors: (usize, usize)) {
        let view = self.storage.view();
        let node = |f: usize| view.factors.get(f).map(|s| s.node);
        if let (Some(first), Some(last)) = (node(factors.0), node(factors.1.wrapping_sub(1))) {
            self.observation_curvature(first.min(last), first.max(last));
        }
    }

    /// Writes the lateral observation curvature at the current estimate (module `window`)
    /// of the nodes `first..=last` that have observation factors into their slots,
    /// O(nodes + their factors): `W (ρ'(s) + 2ρ''(s) W e_y²)` summed over the node's
    /// observation factors in the order they were added, negative terms (outliers of a
    /// Cauchy kernel) counted as 0. A node without factors keeps its value: 0 if it never
    /// had one, else that of the last re-solve that wrote it.
    #[cfg_attr(feature = "no-panic", inline(always))]
    fn observation_curvature(&mut self, first: usize, last: usize) {
        let kernel = self.config.kernel();
        let RouteStorage {
            nodes,
            estimate,
            factors,
            ..
        } = self.storage.view_mut();
        let sources = factors.get(..self.factors).unwrap_or(&[]);
        let nodes = nodes.get_mut(first..=last).unwrap_or(&mut []);
        let estimate = estimate.get(first..=last).unwrap_or(&[]);
        for (s, x) in nodes.iter_mut().zip(estimate) {
            if s.first_factor == NO_FACTOR {
                continue;
            }
            let mut curvature = 0.0;
            for (_, f) in node_factors(sources, s) {
                let w = f.information;
                let e = Vector2::new(x.x - s.prior.along_m, x.y - f.lateral_m);
                let (weight, beta) = kernel.weight_curvature(w * e.norm_squared(), true);
                curvature += w * (weight + beta * w * e.y * e.y).max(0.0);
            }
            s.curvature = curvature;
        }
    }

    /// `R` of the module `window`: per lane, the largest residual at the current estimate of
    /// the evidence's observation factors and of its shape factors.
    #[cfg_attr(feature = "no-panic", inline(always))]
    fn evidence_residual(&self, evidence: &Evidence) -> Lanes {
        let nodes = self.nodes_slice();
        let estimate = self
            .storage
            .view()
            .estimate
            .get(..self.grid.n)
            .unwrap_or(&[]);
        let mut r = [0.0_f64, 0.0_f64];
        let run_factors = self
            .storage
            .view()
            .factors
            .get(evidence.factors.0..evidence.factors.1)
            .unwrap_or(&[]);
        for f in run_factors {
            if let (Some(s), Some(x)) = (nodes.get(f.node), estimate.get(f.node)) {
                r[0] = r[0].max(libm::fabs(s.prior.along_m - x.x));
                r[1] = r[1].max(libm::fabs(f.lateral_m - x.y));
            }
        }
        let first = evidence.lo;
        let pairs = nodes
            .get(first..=evidence.hi)
            .unwrap_or(&[])
            .windows(2)
            .zip(estimate.get(first..=evidence.hi).unwrap_or(&[]).windows(2));
        for (s, x) in pairs {
            if let ([a, b], [xa, xb]) = (s, x) {
                let e = xb - xa - prior_delta(a, b);
                r[0] = r[0].max(libm::fabs(e.x));
                r[1] = r[1].max(libm::fabs(e.y));
            }
        }
        // NaN would pass every `<=` test as false: count it as unbounded.
        r.map(|v| if v.is_nan() { f64::INFINITY } else { v })
    }

    /// Solves nodes `lo..=hi` (`lo < hi`) with `solver`, their outside neighbours held at
    /// their estimates; `0..=n-1` is the full solve. O(hi - lo) per iteration plus
    /// O(hi - lo + F_w) for the `F_w` observation factors on the window's nodes.
    #[cfg_attr(feature = "no-panic", inline(always))]
    fn solve_range(
        &mut self,
        lo: usize,
        hi: usize,
        solver: &Solver,
    ) -> Result<SolveReport, RouteError> {
        let n = self.grid.n;
        let w = hi.saturating_sub(lo) + 1;
        let shape = self.shape_model();
        let RouteStorage {
            nodes,
            estimate,
            covariance,
            between,
            factors,
            unary,
            workspace,
            bend,
            bend_workspace,
            ..
        } = self.storage.view_mut();
        let nodes = nodes.get_mut(..n).ok_or(too_small(n))?;
        let estimate = estimate.get_mut(..n).ok_or(too_small(n))?;
        // The window's shape factors and the two that join it to its held neighbours.
        let segments = lo.saturating_sub(1)..(hi + 1).min(n - 1);
        for (i, f) in between
            .iter_mut()
            .enumerate()
            .take(segments.end)
            .skip(segments.start)
        {
            if let (Some(a), Some(b)) = (nodes.get(i), nodes.get(i + 1)) {
                *f = shape_factor(&self.envelope, &shape, a, b);
            }
        }
        let between_all = &*between;
        let window_between = between_all.get(lo..hi).ok_or(too_small(n))?;
        // A held neighbour's shape factor, as a unary factor on the window's end node:
        // e = x_lo - (x_{lo-1} + δ) and e = x_hi - (x_{hi+1} - δ).
        let mut used = 0;
        if let (Some(b), Some(f), Some(slot)) = (
            lo.checked_sub(1).and_then(|i| estimate.get(i)),
            lo.checked_sub(1).and_then(|i| between_all.get(i)),
            unary.get_mut(0),
        ) {
            *slot = Unary::new(0, b + f.delta, f.information);
            used = 1;
        }
        let sources = factors.get(..self.factors).unwrap_or(&[]);
        used += scatter_unary(
            nodes.get(lo..=hi).ok_or(too_small(n))?,
            sources,
            unary.get_mut(used..).unwrap_or(&mut []),
            self.anchor_information,
            self.config.kernel(),
        );
        if let (Some(b), Some(f), Some(slot)) = (
            estimate.get(hi + 1),
            between_all.get(hi).filter(|_| hi + 1 < n),
            unary.get_mut(used),
        ) {
            *slot = Unary::new(w - 1, b - f.delta, f.information);
            used += 1;
        }
        let unary = unary.get(..used).ok_or(too_small(n))?;
        // The window's bend factors (a bent map's window is the whole chain, `resolve`).
        let window_bend: &[Bend] = if shape.is_bent() {
            let count = w.saturating_sub(2);
            let window_bend = bend.get_mut(..count).ok_or(too_small(n))?;
            for (k, f) in window_bend.iter_mut().enumerate() {
                let i = lo + k;
                if let (Some(a), Some(b), Some(c)) =
                    (nodes.get(i), nodes.get(i + 1), nodes.get(i + 2))
                {
                    *f = bend_factor(&shape, a, b, c);
                }
            }
            window_bend
        } else {
            &[]
        };
        let problem = ChainProblem::try_new_bent(w, window_between, window_bend, unary)?;
        let estimate = estimate.get_mut(lo..=hi).ok_or(too_small(n))?;
        let workspace = workspace.get_mut(..w).ok_or(too_small(n))?;
        let bend_workspace = if shape.is_bent() {
            bend_workspace.get_mut(..w).ok_or(too_small(n))?
        } else {
            &mut []
        };
        let report = solver.solve_decoupled(
            &problem,
            estimate,
            &mut Workspace::with_bend(workspace, bend_workspace),
        )?;
        let covariance = covariance.get_mut(lo..=hi).ok_or(too_small(n))?;
        #[cfg(feature = "marginals")]
        let marginals = marginal_covariances(
            &problem,
            estimate,
            &mut Workspace::with_bend(workspace, bend_workspace),
            covariance,
        )
        .is_ok();
        // Without the feature the window's marginals are unknown: infinite, as when they
        // cannot be computed.
        #[cfg(not(feature = "marginals"))]
        let marginals = false;
        if !marginals {
            covariance.fill(Matrix2::new(f64::INFINITY, 0.0, 0.0, f64::INFINITY));
        }
        Ok(SolveReport {
            solver: report,
            observation_factors: self.factors,
            accepted_observations: self.committed,
            marginals,
            window_start: lo,
            window_len: w,
        })
    }

    /// The estimated route's lateral offset `y_c` at `x_c = along_m`: linear interpolation of
    /// the node estimates between the two nodes around it (by their prior `x_c`, which the
    /// along-track shape sigma keeps them at). `None` outside the route or for NaN. O(1).
    #[must_use]
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn lateral_m(&self, along_m: f64) -> Option<f64> {
        if !self.on_route(along_m) {
            return None;
        }
        self.lateral_in_cell_m(self.grid.cell(self.nodes_slice(), along_m), along_m)
    }

    /// The envelope at `x_c = along_m`: `sigma(d)` with `d` the along-route distance to the
    /// nearest accepted observation, clamped to `[sigma_min, sigma_max]`; `sigma_max` without
    /// observations or for NaN. O(1) (see [`nearest`](super) in the module docs for the one
    /// case where `d` is overestimated by less than half a spacing).
    #[must_use]
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn sigma_m(&self, along_m: f64) -> f64 {
        self.sigma_at_distance_m(nearest::distance_m(self.nodes_slice(), &self.grid, along_m))
    }

    /// `(lateral_m(x), sigma_m(x))` at `x_c = along_m`, `None` where [`Self::lateral_m`] is
    /// (outside the route, NaN): both answers with the node interval around `x` looked up
    /// once ([`Self::lateral_m`] and [`Self::sigma_m`] each look it up). The same values as
    /// the two calls, bit for bit: on the route the envelope's distance is found in the same
    /// interval and `x` needs no clamping. O(1). What a corridor asks at every point it is
    /// probed.
    #[must_use]
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn lateral_and_sigma_m(&self, along_m: f64) -> Option<(f64, f64)> {
        if !self.on_route(along_m) {
            return None;
        }
        let nodes = self.nodes_slice();
        let cell = self.grid.cell(nodes, along_m);
        let lateral_m = self.lateral_in_cell_m(cell, along_m)?;
        let sigma_m = self.sigma_at_distance_m(nearest::distance_in_cell_m(nodes, cell, along_m));
        Some((lateral_m, sigma_m))
    }

    /// Whether `along_m` lies on the route, `first <= x <= last` (false for NaN).
    fn on_route(&self, along_m: f64) -> bool {
        along_m >= self.grid.first_m && along_m <= self.grid.last_m
    }

    /// [`Self::lateral_m`] at `along_m` (on the route) in its node interval `cell`:
    /// `y = y_i + t (y_{i+1} - y_i)`, `t = clamp((x - x_i) / (x_{i+1} - x_i), 0, 1)`.
    fn lateral_in_cell_m(&self, cell: usize, along_m: f64) -> Option<f64> {
        let nodes = self.nodes_slice();
        let estimate = self.storage.view().estimate;
        let (a, b) = (nodes.get(cell)?, nodes.get(cell + 1)?);
        let (ya, yb) = (estimate.get(cell)?.y, estimate.get(cell + 1)?.y);
        let dx = b.prior.along_m - a.prior.along_m;
        let t = ((along_m - a.prior.along_m) / dx).clamp(0.0, 1.0);
        Some(ya + t * (yb - ya))
    }

    /// `sigma(d)` for the distance `d` to the nearest observation, `sigma_max` without one.
    fn sigma_at_distance_m(&self, distance_m: Option<f64>) -> f64 {
        match distance_m {
            Some(d) => self.envelope.sigma_m(d),
            None => self.envelope.limits().max_m(),
        }
    }

    /// The nodes, in order of increasing `x_c`.
    pub fn nodes(&self) -> impl Iterator<Item = RouteNode> + '_ {
        let n = self.grid.n;
        let slices = self.storage.view();
        self.nodes_slice()
            .iter()
            .zip(slices.estimate.iter().take(n))
            .zip(slices.covariance.iter().take(n))
            .map(|((slot, x), c)| RouteNode {
                prior: slot.prior,
                estimate: CablePoint::new(x.x, x.y),
                sigma_m: match nearest::node_distance_m(slot) {
                    Some(d) => self.envelope.sigma_m(d),
                    None => self.envelope.limits().max_m(),
                },
                marginal_std_m: libm::sqrt(c.m22),
            })
    }

    /// The accepted observations (envelope sources) as `(position, time_s)`, run by run, each
    /// run sorted by `x_c`.
    pub fn observations(&self) -> impl Iterator<Item = (CablePoint, f64)> + '_ {
        self.storage
            .view()
            .observations
            .iter()
            .take(self.committed)
            .map(|o| (o.point, o.time_s))
    }

    /// Makes the updated route and envelope the prior of a follow-up survey (the paper's
    /// hand-over): every prior node takes its estimate's `y_c` (keeping its `x_c`, so the
    /// nodes stay evenly spaced), the accepted observations stay as envelope sources (so the
    /// envelope and the shape allowances are kept) but their factors are dropped (their
    /// information is now in the prior; keeping them would count it twice), and the filter
    /// starts afresh. [`Self::continue_follow_up`] keeps the factors and the prior instead.
    ///
    /// # Errors
    /// [`RouteError::Solver`] if the marginals cannot be recomputed (not expected).
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn start_follow_up(&mut self) -> Result<(), RouteError> {
        let n = self.grid.n;
        let RouteStorage {
            nodes, estimate, ..
        } = self.storage.view_mut();
        for (slot, x) in nodes.iter_mut().zip(estimate.iter_mut()).take(n) {
            slot.prior.normal_m = x.y;
            slot.curvature = 0.0;
            *x = Vector2::new(slot.prior.along_m, slot.prior.normal_m);
        }
        index::clear(nodes.get_mut(..n).unwrap_or(&mut []));
        self.factors = 0;
        self.run = None;
        self.evidence = None;
        self.solve_full().map(|_| ())
    }

    /// Number of accepted observations (including those kept from earlier surveys).
    #[must_use]
    pub fn accepted_count(&self) -> usize {
        self.committed
    }

    /// Observations in the current run (0 after [`Self::end_run`]), and whether it is accepted.
    #[must_use]
    pub fn current_run(&self) -> (usize, bool) {
        self.run.map_or((0, false), |r| (r.len, r.accepted))
    }

    /// Number of nodes `n`.
    #[must_use]
    pub fn len(&self) -> usize {
        self.grid.n
    }

    /// Whether the map holds no route: only an idle one ([`Self::idle`]) does, as a route
    /// has at least two nodes.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.grid.n < 2
    }

    /// Node spacing `h` along `x_c`, m.
    #[must_use]
    pub fn spacing_m(&self) -> f64 {
        self.grid.spacing_m
    }

    /// The route's extent along `x_c`: first and last node.
    #[must_use]
    pub fn interval(&self) -> SurveyInterval {
        self.interval
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &RouteMapConfig {
        &self.config
    }

    /// The catenary envelope.
    #[must_use]
    pub fn envelope(&self) -> &Envelope<E> {
        &self.envelope
    }

    /// The information `1 / (m sigma_anchor^2)` of each node's anchor (1/m^2).
    #[must_use]
    pub fn anchor_information(&self) -> f64 {
        self.anchor_information
    }

    fn nodes_slice(&self) -> &[NodeSlot] {
        self.storage.view().nodes.get(..self.grid.n).unwrap_or(&[])
    }

    #[cfg_attr(feature = "no-panic", inline(always))]
    fn start_run(&mut self, slot: ObservationSlot) -> Result<FilterOutcome, RouteError> {
        let start = self.committed;
        let RouteStorage { observations, .. } = self.storage.view_mut();
        let capacity = observations.len();
        let target = observations
            .get_mut(start)
            .ok_or(RouteError::CapacityExhausted {
                what: Capacity::Observations,
                capacity,
            })?;
        *target = slot;
        self.run = Some(Run {
            start,
            len: 1,
            accepted: false,
            factor_start: self.factors,
            last: slot.point,
        });
        Ok(FilterOutcome::NewRun)
    }

    #[cfg_attr(feature = "no-panic", inline(always))]
    fn extend_run(&mut self, run: Run, slot: ObservationSlot) -> Result<FilterOutcome, RouteError> {
        let RouteStorage { observations, .. } = self.storage.view_mut();
        let capacity = observations.len();
        let exhausted = RouteError::CapacityExhausted {
            what: Capacity::Observations,
            capacity,
        };
        let end = run.start + run.len;
        // The free slot the run grows into, put back if the observation is refused, so that a
        // refusal leaves even the storage's unused slots as they were.
        let displaced = observations.get(end).copied();
        let run_slots = observations.get_mut(run.start..=end).ok_or(exhausted)?;
        let position = insert_sorted(run_slots, slot);
        let span_m = match (run_slots.first(), run_slots.last()) {
            (Some(a), Some(b)) => b.point.along_m - a.point.along_m,
            _ => 0.0,
        };
        let len = run.len + 1;
        let extended = Run {
            len,
            last: slot.point,
            ..run
        };
        // The filter: `N_obs` observations that also span the minimum along the route.
        let complete = len >= self.config.n_obs() && span_m >= self.config.min_run_span_m();
        if !(run.accepted || complete) {
            self.run = Some(extended);
            return Ok(FilterOutcome::Pending { run_len: len });
        }
        let accepted = Run {
            accepted: true,
            ..extended
        };
        let count = self.associate_run(&accepted, false);
        let n = self.grid.n;
        let factor_capacity = self.storage.view().factor_capacity(n);
        if run.factor_start + count > factor_capacity {
            self.remove_slot(&accepted, position, displaced);
            return Err(RouteError::CapacityExhausted {
                what: Capacity::Factors,
                capacity: factor_capacity,
            });
        }
        let saved = (self.committed, self.factors, self.run, self.evidence);
        let previous_count = self.factors.saturating_sub(run.factor_start);
        // The run's factors are the last ones: its old block comes off the node lists before
        // it is overwritten, and the new one goes on.
        self.index_factors(run.factor_start, self.factors, false);
        self.associate_run(&accepted, true);
        self.index_factors(run.factor_start, run.factor_start + count, true);
        self.committed = accepted.start + len;
        self.factors = run.factor_start + count;
        self.run = Some(accepted);
        self.evidence =
            Some(self.record_evidence(&accepted, position, run.accepted, previous_count, count));
        match self.solve() {
            Ok(report) => Ok(FilterOutcome::Accepted {
                run_len: len,
                report,
            }),
            Err(e) => {
                // Put everything back as it was, derived bookkeeping included.
                self.remove_slot(&accepted, position, displaced);
                (self.committed, self.factors, self.run, self.evidence) = saved;
                self.index_factors(run.factor_start, run.factor_start + count, false);
                if run.accepted {
                    self.associate_run(&run, true);
                    self.index_factors(run.factor_start, run.factor_start + previous_count, true);
                }
                self.rebuild_nearest();
                Err(e)
            }
        }
    }

    /// Adds the accepted run's new observations to the envelope bookkeeping (all of them when
    /// the run was just accepted, else the one at `position`) and returns the evidence they
    /// make: the nodes whose observation factors changed (interpolation changes only between
    /// the new observation's neighbours in the run, unless the run is, or was, shorter than a
    /// spacing and has one factor at its mean) and those whose shape factors can change
    /// (within the envelope's table length of the new observations).
    #[cfg_attr(feature = "no-panic", inline(always))]
    fn record_evidence(
        &mut self,
        run: &Run,
        position: usize,
        was_accepted: bool,
        previous_count: usize,
        count: usize,
    ) -> Evidence {
        let n = self.grid.n;
        let h = self.grid.spacing_m;
        let reach_m = self.envelope.covered_m() + 2.0 * h;
        let RouteStorage {
            nodes,
            observations,
            ..
        } = self.storage.view_mut();
        let slots = observations
            .get(run.start..run.start + run.len)
            .unwrap_or(&[]);
        let along = |i: usize| slots.get(i).map(|o| o.point.along_m);
        let whole = !was_accepted || previous_count <= 1 || count <= 1;
        let (first, last, inserted) = if whole {
            (along(0), along(run.len.saturating_sub(1)), slots)
        } else {
            (
                along(position.saturating_sub(1)),
                along(position + 1).or(along(position)),
                slots.get(position..=position).unwrap_or(&[]),
            )
        };
        let (first, last) = (first.unwrap_or(0.0), last.unwrap_or(0.0));
        let nodes = nodes.get_mut(..n).unwrap_or(&mut []);
        nearest::insert(nodes, inserted, &self.grid, reach_m);
        let lo = self.grid.cell(nodes, first - h - reach_m);
        let hi = (self.grid.cell(nodes, last + h + reach_m) + 1).min(n - 1);
        Evidence {
            lo,
            hi,
            factors: (run.factor_start, self.factors),
        }
    }

    /// Counts (and with `write`, writes) the observation factors of `run`.
    #[cfg_attr(feature = "no-panic", inline(always))]
    fn associate_run(&mut self, run: &Run, write: bool) -> usize {
        let n = self.grid.n;
        let RouteStorage {
            nodes,
            factors,
            observations,
            ..
        } = self.storage.view_mut();
        let nodes = nodes.get(..n).unwrap_or(&[]);
        let slots = observations
            .get(run.start..run.start + run.len)
            .unwrap_or(&[]);
        let mut targets = factors.iter_mut().skip(run.factor_start);
        associate(slots, nodes, &self.grid, |node, lateral_m, sigma_m| {
            if write && let Some(f) = targets.next() {
                // The node index links it (`index_factors`).
                *f = FactorSlot {
                    node,
                    lateral_m,
                    information: 1.0 / (sigma_m * sigma_m),
                    next: NO_FACTOR,
                };
            }
        })
    }

    /// Adds (`add`) the factors `start..end` to the node index, or removes them (the last
    /// ones on the lists; module `index`).
    #[cfg_attr(feature = "no-panic", inline(always))]
    fn index_factors(&mut self, start: usize, end: usize, add: bool) {
        let n = self.grid.n;
        let RouteStorage { nodes, factors, .. } = self.storage.view_mut();
        let nodes = nodes.get_mut(..n).unwrap_or(&mut []);
        if add {
            index::link(nodes, factors, start, end);
        } else {
            index::unlink(nodes, factors, start, end);
        }
    }

    /// Removes the observation at `position` of the (extended) run's slots and puts
    /// `displaced` back into the slot that frees (what it held before the run grew into it).
    #[cfg_attr(feature = "no-panic", inline(always))]
    fn remove_slot(&mut self, run: &Run, position: usize, displaced: Option<ObservationSlot>) {
        // `rotate_left(1)` asserts `1 <= len`. The tail is never empty here (`position` is
        // inside the run), but the compiler cannot see that, so the check says it.
        let RouteStorage { observations, .. } = self.storage.view_mut();
        let end = run.start + run.len;
        if let Some(tail) = observations.get_mut(run.start + position..end)
            && !tail.is_empty()
        {
            tail.rotate_left(1);
        }
        if let (Some(freed), Some(slot)) = (observations.get_mut(end.wrapping_sub(1)), displaced) {
            *freed = slot;
        }
    }
}

/// A route map that owns its storage, for a `static` on a microcontroller: envelope table
/// `E`, `NODES` nodes, `OBS` observations ([`RouteBuffers`](super::RouteBuffers)).
pub type OwnedRouteMap<const E: usize, const NODES: usize, const OBS: usize> =
    RouteMap<'static, E, super::RouteBuffers<NODES, OBS>>;

/// Writes the solver's unary factors of the window's nodes `nodes` sorted by node, numbered
/// from 0 at the first: each node's anchor towards its prior, then its observation factors
/// (from the node index into `sources`, in the order they were added), `e = x_k - z_k` with
/// `z_k = (x_c,k, y'_obs)` and its own isotropic information. O(w + F_w) for `w` nodes and
/// the `F_w` factors on them. Returns how many were written.
#[cfg_attr(feature = "no-panic", inline(always))]
fn scatter_unary(
    nodes: &[NodeSlot],
    sources: &[FactorSlot],
    unary: &mut [Unary],
    anchor_information: f64,
    kernel: Kernel,
) -> usize {
    let w = anchor_information;
    let mut slots = unary.iter_mut();
    let mut written = 0;
    for (k, s) in nodes.iter().enumerate() {
        let Some(u) = slots.next() else {
            break;
        };
        let target = Vector2::new(s.prior.along_m, s.prior.normal_m);
        *u = Unary::new(k, target, Matrix2::new(w, 0.0, 0.0, w));
        written += 1;
        for (_, f) in node_factors(sources, s) {
            let Some(u) = slots.next() else {
                break;
            };
            let target = Vector2::new(s.prior.along_m, f.lateral_m);
            let v = f.information;
            *u = Unary::new(k, target, Matrix2::new(v, 0.0, 0.0, v)).with_kernel(kernel);
            written += 1;
        }
    }
    written
}

/// Puts `slot` into the last entry of `run_slots` and moves it to keep the slots sorted by
/// `x_c` (after equal ones); returns its position.
fn insert_sorted(run_slots: &mut [ObservationSlot], slot: ObservationSlot) -> usize {
    let len = run_slots.len().saturating_sub(1);
    if let Some(last) = run_slots.last_mut() {
        *last = slot;
    }
    let position = run_slots
        .iter()
        .take(len)
        .position(|o| o.point.along_m > slot.point.along_m)
        .unwrap_or(len);
    // `rotate_right(1)` asserts `1 <= len`: the tail holds at least the new slot unless
    // `run_slots` is empty, which the compiler cannot rule out.
    if let Some(tail) = run_slots.get_mut(position..)
        && !tail.is_empty()
    {
        tail.rotate_right(1);
    }
    position
}

/// The prior's step from node `a` to node `b`, the shape factor's `δ`.
#[cfg_attr(feature = "no-panic", inline(always))]
fn prior_delta(a: &NodeSlot, b: &NodeSlot) -> Vector2<f64> {
    Vector2::new(
        b.prior.along_m - a.prior.along_m,
        b.prior.normal_m - a.prior.normal_m,
    )
}

/// What the shape factors are made of besides the envelope: the along-track information,
/// the heading allowance (0 for the paper's shape factor) and the curvature shape prior
/// (none for the paper's).
#[derive(Clone, Copy, Debug, PartialEq)]
struct ShapeModel {
    along_information: f64,
    heading_allowance_rad: f64,
    /// `1 / sigma_b^2` of a bend factor, 1/m^2; 0 without a curvature shape prior.
    bend_information: f64,
    /// With a curvature shape prior, the first-difference factors' lateral allowance, m:
    /// `psi_max h`, the shift over one spacing of a cable at the envelope's heading
    /// allowance; 0 without one.
    bent_lateral_allowance_m: f64,
}

impl ShapeModel {
    /// An idle map's: no route, so nothing reads it.
    const PAPER_IDLE: Self = ShapeModel {
        along_information: 0.0,
        heading_allowance_rad: 0.0,
        bend_information: 0.0,
        bent_lateral_allowance_m: 0.0,
    };

    /// The model of `config` over `envelope` for nodes `spacing_m` apart, computed once when
    /// a route is installed (a square root for the heading allowance), not per shape factor.
    ///
    /// The curvature shape prior: a cable that seabed friction holds against a sideways pull
    /// bends with curvature at most `1 / R0 = mu_n w / T0` (its lay radius), so the second
    /// difference of its lateral offset over a spacing `h`, `y_{i+2} - 2 y_{i+1} + y_i ~
    /// y'' h^2`, changes from the prior's by about `h^2 / R0`; the bend factor's standard
    /// deviation is `sigma_b = curvature_scale h^2 / R0`.
    fn new<const E: usize>(
        config: &RouteMapConfig,
        envelope: &Envelope<E>,
        spacing_m: f64,
    ) -> Self {
        let a = config.along_sigma_m();
        let (bend_information, bent_lateral_allowance_m) = if config.is_bent() {
            let sigma_b = config.curvature_scale() * spacing_m * spacing_m
                / envelope.params().initial_radius_m();
            (
                1.0 / (sigma_b * sigma_b),
                envelope.heading_allowance_rad() * spacing_m,
            )
        } else {
            (0.0, 0.0)
        };
        ShapeModel {
            along_information: 1.0 / (a * a),
            heading_allowance_rad: if config.free_heading() {
                envelope.heading_allowance_rad()
            } else {
                0.0
            },
            bend_information,
            bent_lateral_allowance_m,
        }
    }

    /// Whether the shape has bend factors.
    #[cfg_attr(feature = "no-panic", inline(always))]
    fn is_bent(&self) -> bool {
        self.bend_information > 0.0
    }
}

/// The shape factor between consecutive nodes `a` and `b`: the lateral allowance
///
/// ```text
/// a_lat = max( y(d + h) - y(d),  psi_max h )      (psi_max = 0: the paper's)
/// a_lat = psi_max h                               (with a curvature shape prior)
/// ```
///
/// where `y(d + h) - y(d)` is the lateral shift the catenary allows over one spacing at the
/// segment's distance `d` from the nearest observation (or a whole spacing with none: the
/// catenary's own rule beyond its table), and `psi_max h` the shift of a cable that crosses
/// the segment at the largest heading relative to the prior it can have
/// ([`Envelope::heading_allowance_rad`]). The envelope's profile grows from a point where
/// the cable is parallel to the prior; an observation says where the cable is, not which
/// way it runs, so without the second term a cable that crosses the prior at an angle cannot
/// be followed: next to every observation the estimate keeps the prior's direction. With a
/// curvature shape prior the bend factors ([`bend_factor`]) hold the shape, and the first
/// difference only holds the heading relative to the prior, to the heading allowance,
/// whatever the distance to an observation: without it nothing but the anchors would set
/// the heading of a route seen at one place, and they tilt it back towards the prior away
/// from that place.
#[cfg_attr(feature = "no-panic", inline(always))]
fn shape_factor<const E: usize>(
    envelope: &Envelope<E>,
    shape: &ShapeModel,
    a: &NodeSlot,
    b: &NodeSlot,
) -> Between {
    let delta = prior_delta(a, b);
    let a_lat = if shape.is_bent() {
        shape.bent_lateral_allowance_m
    } else {
        let d = nearest::segment_distance_m(a, b).unwrap_or(f64::INFINITY);
        envelope
            .segment_allowance_m(d, delta.x)
            .max(shape.heading_allowance_rad * delta.x)
    };
    Between::new(
        delta,
        Matrix2::new(shape.along_information, 0.0, 0.0, 1.0 / (a_lat * a_lat)),
    )
}

/// The bend factor on consecutive nodes `a`, `b`, `c`: the estimate's second difference held
/// to the prior's, `e = (x_c - 2 x_b + x_a) - (x0_c - 2 x0_b + x0_a)`, with information
/// `I / sigma_b^2` ([`ShapeModel::new`]).
#[cfg_attr(feature = "no-panic", inline(always))]
fn bend_factor(shape: &ShapeModel, a: &NodeSlot, b: &NodeSlot, c: &NodeSlot) -> Bend {
    let kappa = prior_delta(b, c) - prior_delta(a, b);
    let w = shape.bend_information;
    Bend::new(kappa, Matrix2::new(w, 0.0, 0.0, w))
}

/// Whether `next` continues the run whose last observation is `last`: within `d_obs` of it
/// (the paper), or with a run gap within `d_obs` across the route and the gap along it.
#[cfg_attr(feature = "no-panic", inline(always))]
fn continues_run(last: &CablePoint, next: &CablePoint, config: &RouteMapConfig) -> bool {
    let d_obs_m = config.d_obs_m();
    let gap_m = config.run_gap_m();
    if gap_m > 0.0 {
        libm::fabs(next.normal_m - last.normal_m) <= d_obs_m
            && libm::fabs(next.along_m - last.along_m) <= gap_m
    } else {
        distance_m(last, next) <= d_obs_m
    }
}

fn distance_m(a: &CablePoint, b: &CablePoint) -> f64 {
    libm::hypot(a.along_m - b.along_m, a.normal_m - b.normal_m)
}

fn too_small(n: usize) -> RouteError {
    RouteError::StorageTooSmall {
        what: Capacity::Nodes,
        required: n,
        provided: 0,
    }
}

/// Validates the prior and returns its grid.
fn check_prior(prior: &[CablePoint]) -> Result<Grid, RouteError> {
    let n = prior.len();
    let (Some(first), Some(last)) = (prior.first(), prior.last()) else {
        return Err(RouteError::TooFewNodes);
    };
    if n < 2 {
        return Err(RouteError::TooFewNodes);
    }
    if let Some(index) = prior
        .iter()
        .position(|p| !(p.is_finite() && within_coordinate_range(p)))
    {
        return Err(RouteError::NonFinitePrior { index });
    }
    let spacing_m = (last.along_m - first.along_m) / (n - 1) as f64;
    let scale = libm::fmax(libm::fabs(first.along_m), libm::fabs(last.along_m));
    let tolerance = SPACING_TOLERANCE * spacing_m + 1e-12 * scale;
    for (i, pair) in prior.windows(2).enumerate() {
        if let [a, b] = pair {
            let d = b.along_m - a.along_m;
            // `!(d > 0)` also catches an overflowed difference.
            if !(d > 0.0 && d.is_finite()) {
                return Err(RouteError::PriorNotIncreasing { index: i + 1 });
            }
        }
    }
    for (i, pair) in prior.windows(2).enumerate() {
        if let [a, b] = pair
            && libm::fabs(b.along_m - a.along_m - spacing_m) > tolerance
        {
            return Err(RouteError::PriorNotEvenlySpaced { index: i + 1 });
        }
    }
    Ok(Grid {
        first_m: first.along_m,
        last_m: last.along_m,
        spacing_m,
        n,
    })
}
