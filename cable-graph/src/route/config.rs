//! The route map's validated configuration.

use super::error::{ConfigField, RouteError};
use crate::Kernel;

/// How the per-node anchors towards the prior share the prior's uncertainty `sigma_anchor`.
///
/// The prior route's error is mostly a lay offset: it is strongly correlated along the route,
/// not independent from node to node. `n` independent anchors of `sigma_anchor` each would
/// claim that the mean offset of the route is known to `sigma_anchor / sqrt(n)` (1.4 m for the
/// trial's 100 nodes and 14.14 m), which contradicts the `sigma_max` envelope, and on the
/// trial's geometry they hold a 7.5 m-offset route at about 40 % of the way to a 3 m
/// observation run (the paper's map moved all the way). See the module docs of
/// [`route`](super) for the numbers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum AnchorCorrelation {
    /// Every node's anchor has information `1 / sigma_anchor^2`: the literal reading.
    Independent,
    /// The nodes within one catenary length `L` (the along-route distance at which the
    /// envelope reaches `sigma_max`, or the table's length if it never does) share one
    /// `sigma_anchor` measurement: per-node information `1 / (m sigma_anchor^2)` with
    /// `m = clamp(round(L / spacing), 1, n)`. A route shorter than `L` then carries about the
    /// information of one `sigma_max` fix, a longer one one fix per catenary length.
    #[default]
    CatenaryLength,
}

/// The smallest standard deviation the route map takes, m, for an observation, the anchors
/// (the envelope's `sigma_max` or [`RouteMapConfig::anchor_sigma_m`]) and the along-track
/// shape (a micrometre: far below any detector's accuracy, and large enough that the
/// information `1 / sigma^2` and the solver's products of it cannot overflow).
pub const MIN_SIGMA_M: f64 = 1e-6;

/// The largest standard deviation the route map takes, m (the same quantities as
/// [`MIN_SIGMA_M`]; a million kilometres, [`MAX_COORDINATE_M`]): the information
/// `1 / sigma^2` stays at least `1e-18`, a normal number, where a larger sigma would round it
/// to a subnormal or to 0 and make the problem singular.
pub const MAX_SIGMA_M: f64 = 1e9;

/// Whether `sigma_m` lies in `[MIN_SIGMA_M, MAX_SIGMA_M]` (false for NaN).
#[cfg_attr(feature = "no-panic", inline(always))]
pub(crate) fn sigma_in_range(sigma_m: f64) -> bool {
    (MIN_SIGMA_M..=MAX_SIGMA_M).contains(&sigma_m)
}

/// The largest cable-frame coordinate, `|x_c|` or `|y_c|`, a prior node or an observation may
/// have, m (a million kilometres: beyond any route on Earth). With it and
/// [`MIN_SIGMA_M`] every residual, its weighted square (at most about `1e31`) and
/// their sum over any storage stay finite, so a solve of a map that accepted its inputs
/// cannot fail on an overflow.
pub const MAX_COORDINATE_M: f64 = 1e9;

/// Whether `p` is finite and within [`MAX_COORDINATE_M`] on both axes.
#[cfg_attr(feature = "no-panic", inline(always))]
pub(crate) fn within_coordinate_range(p: &cable_frame::CablePoint) -> bool {
    libm::fabs(p.along_m) <= MAX_COORDINATE_M && libm::fabs(p.normal_m) <= MAX_COORDINATE_M
}

/// The route map's settings as plain fields, built into a [`RouteMapConfig`] in one step
/// ([`RouteMapSettings::build`], or `RouteMapConfig::try_from`), which checks every field
/// and names the first bad one ([`RouteError::InvalidConfig`] with a [`ConfigField`]).
///
/// ```
/// use cable_graph::route::{ConfigField, RouteError, RouteMapConfig, RouteMapSettings};
/// let mut settings = RouteMapSettings::paper_trial();
/// assert_eq!(settings.build()?, RouteMapConfig::paper_trial());
/// settings.n_obs = 1;
/// assert_eq!(settings.build(), Err(RouteError::InvalidConfig(ConfigField::NObs)));
/// # Ok::<(), RouteError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct RouteMapSettings {
    /// Observation position standard deviation (both axes), m (within [`MIN_SIGMA_M`,
    /// `MAX_SIGMA_M`]).
    pub observation_sigma_m: f64,
    /// `d_obs`: the largest distance between consecutive observations of one run, m
    /// (finite, positive).
    pub d_obs_m: f64,
    /// `N_obs`: the number of consecutive observations that makes a run accepted (at least
    /// 2: an isolated detection must never be accepted).
    pub n_obs: usize,
    /// The robust kernel on observation factors (a finite, positive scale).
    pub kernel: Kernel,
    /// The solver's iteration limit (at least 1).
    pub max_iterations: u32,
    /// The anchor standard deviation, m (within [`MIN_SIGMA_M`, `MAX_SIGMA_M`]); `None` is
    /// the envelope's `sigma_max` (which the map then holds to the same range).
    pub anchor_sigma_m: Option<f64>,
    /// How the anchors share the anchor standard deviation.
    pub anchor_correlation: AnchorCorrelation,
    /// Along-track standard deviation of a shape factor, m (within [`MIN_SIGMA_M`,
    /// `MAX_SIGMA_M`]).
    pub along_sigma_m: f64,
    /// The along-route span a run must also cover, from its first to its last observation
    /// in `x_c`, before it is accepted, m (finite, non-negative; 0 is the paper's filter,
    /// `N_obs` observations alone). At a fast image rate a few frames of one patch of
    /// texture are `N_obs` observations within a few decimetres; a line is coherent along
    /// the route.
    #[cfg_attr(feature = "serde", serde(default))]
    pub min_run_span_m: f64,
    /// How far apart along the route two observations of one run may be, m (finite,
    /// non-negative). 0 is the paper's filter: the next observation continues the run when
    /// it lies within `d_obs` of the last one (Euclidean distance in the cable frame).
    /// Positive: it continues the run when it lies within `d_obs` of the last one *across*
    /// the route and within this gap along it (module docs, "The consecutive-observation
    /// filter").
    #[cfg_attr(feature = "serde", serde(default))]
    pub run_gap_m: f64,
    /// Whether the shape factors leave the cable's heading relative to the prior free up to
    /// the envelope's [`heading_allowance_rad`](cable_catenary::Envelope::heading_allowance_rad)
    /// (module docs, "The factors"); `false` is the paper's shape factor, whose catenary
    /// allowance holds the cable parallel to the prior next to every observation.
    #[cfg_attr(feature = "serde", serde(default))]
    pub free_heading: bool,
    /// The curvature shape prior, in lay curvatures (finite, non-negative; module docs, "The
    /// factors"). 0 leaves it out: the first-difference shape factors alone, the paper's
    /// form. Positive: a bend factor on every three consecutive nodes holds the second
    /// difference of the estimate to the prior's with lateral standard deviation
    /// `curvature_scale h^2 / R0` (`h` the node spacing, `R0 = T0 / (mu_n w)` the cable's
    /// lay radius, the tightest bend seabed friction holds it in at lay tension), and the
    /// first-difference factors hold the lateral shift per spacing to `psi_max h` (the
    /// envelope's heading allowance) instead of the catenary's allowance. The map then needs
    /// bend storage ([`RouteStorage::with_bend`](super::RouteStorage::with_bend)) and solves
    /// the whole chain at every re-solve (the window's bound holds for the first-difference
    /// shape only).
    #[cfg_attr(feature = "serde", serde(default))]
    pub curvature_scale: f64,
}

impl RouteMapSettings {
    /// The paper's field trial: observation sigma 3 m, `d_obs = 2 m`, `N_obs = 3`, Cauchy
    /// scale 1 (whitened units), 50 solver iterations, anchors of the envelope's `sigma_max`
    /// shared over a catenary length, along-track shape sigma 0.01 m.
    #[must_use]
    pub const fn paper_trial() -> Self {
        Self {
            observation_sigma_m: 3.0,
            d_obs_m: 2.0,
            n_obs: 3,
            kernel: Kernel::Cauchy { c: 1.0 },
            max_iterations: 50,
            anchor_sigma_m: None,
            anchor_correlation: AnchorCorrelation::CatenaryLength,
            along_sigma_m: 0.01,
            min_run_span_m: 0.0,
            run_gap_m: 0.0,
            free_heading: false,
            curvature_scale: 0.0,
        }
    }

    /// The anchor standard deviation of the paper's cost function, m: the paper's `F(X)` has
    /// shape and observation factors only, which leave the route's position free (every
    /// shape factor constrains a difference of neighbours) until a run is accepted. An
    /// independent anchor of 10 km on every node fixes that gauge and nothing else: over
    /// the trial's 100 nodes it is `1e-6 m^-2` of information in all, against `0.33 m^-2`
    /// for one run of three observations at 3 m, so a run moves the route 99.97 % of the
    /// way (the shared `sigma_max` anchors of [`Self::paper_trial`]: about 95 %). A hundred
    /// times weaker moves no node by a millimetre (`tests/route_paper_method.rs`), and in
    /// the workspace's simulator it left the paper's rules' 20-seed inspection figures on the
    /// field trial, its GPU variant and the earlier simulation's rates unchanged to the last
    /// digit (survey efficiency within 1e-6 points, route error within 4 micrometres).
    pub const WELL_POSED_ANCHOR_SIGMA_M: f64 = 1.0e4;

    /// The paper's cost function: [`Self::paper_trial`] with plain least squares
    /// ([`Kernel::Quadratic`]) on the observation factors and only the anchor that keeps
    /// the problem well posed ([`Self::WELL_POSED_ANCHOR_SIGMA_M`] on every node,
    /// [`AnchorCorrelation::Independent`]). The tracker's `robust_kernel` and `route_anchor`
    /// improvements are these two fields.
    ///
    /// ```
    /// use cable_graph::Kernel;
    /// use cable_graph::route::RouteMapSettings;
    /// let paper = RouteMapSettings::paper_method();
    /// assert_eq!(paper.kernel, Kernel::Quadratic);
    /// assert_eq!(paper.anchor_sigma_m, Some(RouteMapSettings::WELL_POSED_ANCHOR_SIGMA_M));
    /// assert!(paper.build().is_ok());
    /// ```
    #[must_use]
    pub const fn paper_method() -> Self {
        Self::paper_trial()
            .without_robust_kernel()
            .without_prior_anchor()
    }

    /// The same with plain least squares on the observation factors (the paper's).
    #[must_use]
    pub const fn without_robust_kernel(self) -> Self {
        Self {
            kernel: Kernel::Quadratic,
            ..self
        }
    }

    /// The same with only the anchor that keeps the problem well posed
    /// ([`Self::WELL_POSED_ANCHOR_SIGMA_M`], independent on every node).
    #[must_use]
    pub const fn without_prior_anchor(self) -> Self {
        Self {
            anchor_sigma_m: Some(Self::WELL_POSED_ANCHOR_SIGMA_M),
            anchor_correlation: AnchorCorrelation::Independent,
            ..self
        }
    }

    /// Checks every field once and builds the validated configuration.
    ///
    /// # Errors
    /// [`RouteError::InvalidConfig`] naming the first field out of its range.
    pub fn build(&self) -> Result<RouteMapConfig, RouteError> {
        RouteMapConfig::try_from(*self)
    }
}

impl TryFrom<RouteMapSettings> for RouteMapConfig {
    type Error = RouteError;

    fn try_from(s: RouteMapSettings) -> Result<Self, RouteError> {
        // Within [MIN_SIGMA_M, MAX_SIGMA_M]: the information 1 / sigma^2 and the solver's
        // products of it stay finite and normal (a sigma beyond would break them only once an
        // observation is accepted, and a refused observation must not be where that is found).
        sigma(s.observation_sigma_m, ConfigField::ObservationSigma)?;
        positive(s.d_obs_m, ConfigField::DObs)?;
        if s.n_obs < 2 {
            return Err(RouteError::InvalidConfig(ConfigField::NObs));
        }
        if !s.kernel.is_valid() {
            return Err(RouteError::InvalidConfig(ConfigField::KernelScale));
        }
        if s.max_iterations == 0 {
            return Err(RouteError::InvalidConfig(ConfigField::MaxIterations));
        }
        if let Some(anchor_sigma_m) = s.anchor_sigma_m {
            sigma(anchor_sigma_m, ConfigField::AnchorSigma)?;
        }
        sigma(s.along_sigma_m, ConfigField::AlongSigma)?;
        if !(s.min_run_span_m.is_finite() && s.min_run_span_m >= 0.0) {
            return Err(RouteError::InvalidConfig(ConfigField::MinRunSpan));
        }
        if !(s.run_gap_m.is_finite() && s.run_gap_m >= 0.0) {
            return Err(RouteError::InvalidConfig(ConfigField::RunGap));
        }
        if !(s.curvature_scale.is_finite() && s.curvature_scale >= 0.0) {
            return Err(RouteError::InvalidConfig(ConfigField::CurvatureScale));
        }
        Ok(Self::from_checked(s))
    }
}

/// Validated settings of a [`RouteMap`](super::RouteMap).
///
/// Build from [`RouteMapSettings`] (or with [`RouteMapConfig::try_new`] /
/// [`RouteMapConfig::paper_trial`]) and refine with the `with_*` methods, each of which
/// validates its argument.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct RouteMapConfig {
    observation_sigma_m: f64,
    d_obs_m: f64,
    n_obs: usize,
    kernel: Kernel,
    max_iterations: u32,
    anchor_sigma_m: Option<f64>,
    anchor_correlation: AnchorCorrelation,
    along_sigma_m: f64,
    min_run_span_m: f64,
    run_gap_m: f64,
    free_heading: bool,
    curvature_scale: f64,
}

impl RouteMapConfig {
    /// A configuration with the given observation standard deviation, consecutive-filter
    /// distance `d_obs` and count `N_obs`; the rest at the defaults of
    /// [`RouteMapSettings::paper_trial`].
    ///
    /// ```
    /// use cable_graph::RouteMapConfig;
    /// let config = RouteMapConfig::try_new(3.0, 2.0, 3)?;
    /// assert_eq!(config, RouteMapConfig::paper_trial());
    /// # Ok::<(), cable_graph::RouteError>(())
    /// ```
    ///
    /// # Errors
    /// [`RouteError::InvalidConfig`] for a non-finite or non-positive sigma or `d_obs`,
    /// `N_obs < 2` (an isolated detection must never be accepted).
    pub fn try_new(
        observation_sigma_m: f64,
        d_obs_m: f64,
        n_obs: usize,
    ) -> Result<Self, RouteError> {
        RouteMapSettings {
            observation_sigma_m,
            d_obs_m,
            n_obs,
            ..RouteMapSettings::paper_trial()
        }
        .build()
    }

    /// The paper's field trial ([`RouteMapSettings::paper_trial`]): observation sigma 3 m,
    /// `d_obs = 2 m`, `N_obs = 3`, Cauchy scale 1, anchors of the envelope's `sigma_max`.
    ///
    /// ```
    /// use cable_graph::RouteMapConfig;
    /// let config = RouteMapConfig::paper_trial();
    /// assert_eq!(config.n_obs(), 3);
    /// assert_eq!(config.anchor_sigma_m(), None);
    /// ```
    #[must_use]
    pub const fn paper_trial() -> Self {
        // The paper's values pass every check of `try_from` (the doctest of `settings`
        // builds them through it and compares).
        Self::from_checked(RouteMapSettings::paper_trial())
    }

    /// The paper's cost function ([`RouteMapSettings::paper_method`]): the field trial's
    /// values with plain least squares and only the well-posedness anchor.
    ///
    /// ```
    /// use cable_graph::RouteMapConfig;
    /// use cable_graph::route::RouteMapSettings;
    /// assert_eq!(Ok(RouteMapConfig::paper_method()), RouteMapSettings::paper_method().build());
    /// ```
    #[must_use]
    pub const fn paper_method() -> Self {
        Self::from_checked(RouteMapSettings::paper_method())
    }

    /// The configuration of settings that have passed the checks of `try_from`.
    const fn from_checked(s: RouteMapSettings) -> Self {
        Self {
            observation_sigma_m: s.observation_sigma_m,
            d_obs_m: s.d_obs_m,
            n_obs: s.n_obs,
            kernel: s.kernel,
            max_iterations: s.max_iterations,
            anchor_sigma_m: s.anchor_sigma_m,
            anchor_correlation: s.anchor_correlation,
            along_sigma_m: s.along_sigma_m,
            min_run_span_m: s.min_run_span_m,
            run_gap_m: s.run_gap_m,
            free_heading: s.free_heading,
            curvature_scale: s.curvature_scale,
        }
    }

    /// The same with another robust kernel on observation factors.
    ///
    /// ```
    /// use cable_graph::{Kernel, RouteMapConfig};
    /// let config = RouteMapConfig::paper_trial().with_kernel(Kernel::Huber { c: 1.345 })?;
    /// assert_eq!(config.kernel(), Kernel::Huber { c: 1.345 });
    /// assert!(RouteMapConfig::paper_trial().with_kernel(Kernel::Cauchy { c: 0.0 }).is_err());
    /// # Ok::<(), cable_graph::RouteError>(())
    /// ```
    ///
    /// # Errors
    /// [`RouteError::InvalidConfig`] for a scale that is not finite and positive.
    pub fn with_kernel(self, kernel: Kernel) -> Result<Self, RouteError> {
        if !kernel.is_valid() {
            return Err(RouteError::InvalidConfig(ConfigField::KernelScale));
        }
        Ok(Self { kernel, ..self })
    }

    /// The same with another solver iteration limit (at least 1).
    ///
    /// # Errors
    /// [`RouteError::InvalidConfig`] for 0.
    pub fn with_max_iterations(self, max_iterations: u32) -> Result<Self, RouteError> {
        if max_iterations == 0 {
            return Err(RouteError::InvalidConfig(ConfigField::MaxIterations));
        }
        Ok(Self {
            max_iterations,
            ..self
        })
    }

    /// The same with another anchor standard deviation and sharing rule.
    ///
    /// ```
    /// use cable_graph::{AnchorCorrelation, RouteMapConfig};
    /// let literal = RouteMapConfig::paper_trial()
    ///     .with_anchor(14.14, AnchorCorrelation::Independent)?;
    /// assert_eq!(literal.anchor_correlation(), AnchorCorrelation::Independent);
    /// # Ok::<(), cable_graph::RouteError>(())
    /// ```
    ///
    /// # Errors
    /// [`RouteError::InvalidConfig`] for a sigma outside [`MIN_SIGMA_M`, `MAX_SIGMA_M`].
    pub fn with_anchor(
        self,
        anchor_sigma_m: f64,
        correlation: AnchorCorrelation,
    ) -> Result<Self, RouteError> {
        sigma(anchor_sigma_m, ConfigField::AnchorSigma)?;
        Ok(Self {
            anchor_sigma_m: Some(anchor_sigma_m),
            anchor_correlation: correlation,
            ..self
        })
    }

    /// The same with another along-track standard deviation of the shape factors.
    ///
    /// # Errors
    /// [`RouteError::InvalidConfig`] for a sigma outside [`MIN_SIGMA_M`, `MAX_SIGMA_M`].
    pub fn with_along_sigma_m(self, along_sigma_m: f64) -> Result<Self, RouteError> {
        sigma(along_sigma_m, ConfigField::AlongSigma)?;
        Ok(Self {
            along_sigma_m,
            ..self
        })
    }

    /// The settings this configuration holds: [`RouteMapSettings::build`] of them gives it
    /// back.
    ///
    /// ```
    /// use cable_graph::RouteMapConfig;
    /// let config = RouteMapConfig::paper_trial();
    /// assert_eq!(config.settings().build(), Ok(config));
    /// ```
    #[must_use]
    pub fn settings(&self) -> RouteMapSettings {
        RouteMapSettings {
            observation_sigma_m: self.observation_sigma_m,
            d_obs_m: self.d_obs_m,
            n_obs: self.n_obs,
            kernel: self.kernel,
            max_iterations: self.max_iterations,
            anchor_sigma_m: self.anchor_sigma_m,
            anchor_correlation: self.anchor_correlation,
            along_sigma_m: self.along_sigma_m,
            min_run_span_m: self.min_run_span_m,
            run_gap_m: self.run_gap_m,
            free_heading: self.free_heading,
            curvature_scale: self.curvature_scale,
        }
    }

    /// Observation position standard deviation (both axes), m.
    #[must_use]
    pub fn observation_sigma_m(&self) -> f64 {
        self.observation_sigma_m
    }

    /// `d_obs`: the largest distance between consecutive observations of one run, m.
    #[must_use]
    pub fn d_obs_m(&self) -> f64 {
        self.d_obs_m
    }

    /// `N_obs`: the number of consecutive observations that makes a run accepted.
    #[must_use]
    pub fn n_obs(&self) -> usize {
        self.n_obs
    }

    /// The robust kernel on observation factors.
    #[must_use]
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// The solver's iteration limit.
    #[must_use]
    pub fn max_iterations(&self) -> u32 {
        self.max_iterations
    }

    /// The anchor standard deviation, m; `None` is the envelope's `sigma_max`.
    #[must_use]
    pub fn anchor_sigma_m(&self) -> Option<f64> {
        self.anchor_sigma_m
    }

    /// How the anchors share [`Self::anchor_sigma_m`].
    #[must_use]
    pub fn anchor_correlation(&self) -> AnchorCorrelation {
        self.anchor_correlation
    }

    /// Along-track standard deviation of a shape factor, m.
    #[must_use]
    pub fn along_sigma_m(&self) -> f64 {
        self.along_sigma_m
    }

    /// The along-route span a run must cover before it is accepted, m (0: `N_obs` alone).
    #[must_use]
    pub fn min_run_span_m(&self) -> f64 {
        self.min_run_span_m
    }

    /// The along-route gap over which an observation within `d_obs` across the route
    /// continues a run, m (0: the paper's Euclidean `d_obs`).
    #[must_use]
    pub fn run_gap_m(&self) -> f64 {
        self.run_gap_m
    }

    /// Whether the shape factors leave the cable's heading free up to the envelope's
    /// heading allowance (`false`: the paper's shape factor).
    #[must_use]
    pub fn free_heading(&self) -> bool {
        self.free_heading
    }

    /// The curvature shape prior's standard deviation, in lay curvatures (0: none).
    #[must_use]
    pub fn curvature_scale(&self) -> f64 {
        self.curvature_scale
    }

    /// Whether the shape has bend factors (a positive [`Self::curvature_scale`]).
    #[must_use]
    pub fn is_bent(&self) -> bool {
        self.curvature_scale > 0.0
    }
}

/// `Ok` for a standard deviation within [`MIN_SIGMA_M`, `MAX_SIGMA_M`], else `field` named.
fn sigma(value_m: f64, field: ConfigField) -> Result<(), RouteError> {
    if sigma_in_range(value_m) {
        Ok(())
    } else {
        Err(RouteError::InvalidConfig(field))
    }
}

fn positive(value: f64, field: ConfigField) -> Result<(), RouteError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(RouteError::InvalidConfig(field))
    }
}
