//! The scenario file: every parameter of one simulated survey, read from TOML.
//!
//! Every table rejects unknown fields (`deny_unknown_fields`), so a misspelt key is an error
//! that names it rather than a silently ignored default. The field trial is embedded in the
//! binary (`include_str!` of `scenarios/field-trial.toml`). Geometry is given in *site
//! coordinates*: `along_m` from the true cable's start along its nominal heading and
//! `across_m` to the right of it (the world frame is NED; see `world.rs`). A scenario whose
//! prior is a polyline (`[prior] rpl` or `geojson`, or a `[cable]` polyline) gives them as
//! KP and DCC of the prior's route frame instead (see `world.rs`).
//!
//! Route files (`[prior] rpl`, `[prior] geojson`, `[cable] rpl`) are read when the scenario
//! is ([`Scenario::from_file`] resolves them against the scenario file's folder,
//! [`Scenario::from_toml`] against the working directory); an error names the key.

use std::path::{Path, PathBuf};

use cable_search::{Improvement, ImprovementSet};
use serde::Deserialize;

use crate::route_file::{self, Route};

use crate::camera::CameraModel;
use crate::tracker;

/// The embedded default scenario: the paper's field trial.
pub const FIELD_TRIAL_TOML: &str = include_str!("../scenarios/field-trial.toml");

/// One complete scenario.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// A short name, used in reports and file names.
    pub name: String,
    /// Free text: what this scenario reproduces.
    #[serde(default)]
    pub description: String,
    /// The default seed (overridden by `--seed`).
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// The simulation.
    pub sim: SimConfig,
    /// The true cable.
    pub cable: CableConfig,
    /// The prior route handed to the vehicle.
    pub prior: PriorConfig,
    /// Where the local frame of a geodetic scenario is.
    #[serde(default)]
    pub site: SiteConfig,
    /// Seabed substrates; the first is the background.
    pub substrate: Vec<SubstrateConfig>,
    /// Linear seabed features that cause correlated false positives.
    #[serde(default)]
    pub feature: Vec<FeatureConfig>,
    /// Water current.
    #[serde(default)]
    pub current: CurrentConfig,
    /// Vehicle kinematics.
    pub vehicle: VehicleConfig,
    /// Navigation error model.
    pub navigation: NavigationConfig,
    /// Camera and classifier timing.
    pub camera: CameraConfig,
    /// Detector (per-image or per-tile) defaults.
    pub detector: DetectorModelConfig,
    /// Tracker parameters.
    pub tracker: TrackerParams,
    /// What surveys to run.
    pub survey: SurveyConfig,
    /// The lawnmower baseline.
    pub lawnmower: LawnmowerConfig,
    /// Metric settings.
    #[serde(default)]
    pub metrics: MetricsConfig,
    /// Output settings.
    #[serde(default)]
    pub output: OutputConfig,
    /// Injected faults (none by default).
    #[serde(default)]
    pub faults: FaultsConfig,
    /// The route files named by `[prior]` and `[cable]`, as read.
    #[serde(skip)]
    pub routes: RouteFiles,
}

/// The route files of a scenario, read when it is loaded.
#[derive(Clone, Debug, Default)]
pub struct RouteFiles {
    /// `[prior] rpl` or `[prior] geojson`.
    pub prior: Option<Route>,
    /// `[cable] rpl`.
    pub cable: Option<Route>,
}

/// The origin of the local frame (north, east metres) of a scenario with positions in
/// latitude and longitude. Both keys or neither; default: the prior's first point (the true
/// cable's without a prior file).
#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SiteConfig {
    /// WGS84 latitude of the local origin, degrees.
    pub origin_lat_deg: Option<f64>,
    /// WGS84 longitude of the local origin, degrees.
    pub origin_lon_deg: Option<f64>,
    /// Lay the world out straight: every true-cable vertex at its KP and DCC in the prior's
    /// route frame becomes `along` and `across` of a straight site, the prior the straight
    /// line from KP 0 to its length, and the site coordinates (substrates, features) are
    /// read on that straight site. The same world without its bends, to compare a curved
    /// scenario against (needs a polyline prior; default false).
    #[serde(default)]
    pub straightened: bool,
}

fn default_seed() -> u64 {
    1
}

/// Simulation settings.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimConfig {
    /// Integration and control step, seconds.
    pub dt_s: f64,
    /// A survey is stopped (and reported as timed out) after this many times the time the
    /// vehicle would need to drive the survey interval once at surge speed.
    pub max_time_factor: f64,
}

/// The true cable: a straight site (`start_ne_m`, `heading_deg`, `length_m`) or a polyline
/// (`rpl` or `vertices_ne_m`), with a meander, burial and drags along it.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CableConfig {
    /// World position (north, east) of the cable's start, metres (straight site).
    pub start_ne_m: Option<[f64; 2]>,
    /// Nominal heading of the cable from its start, degrees from north towards east
    /// (straight site).
    pub heading_deg: Option<f64>,
    /// Along-site length of the cable, metres (straight site).
    pub length_m: Option<f64>,
    /// The nominal line as a Route Position List (CSV, latitude and longitude), relative to
    /// the scenario file: instead of the straight-site keys.
    pub rpl: Option<PathBuf>,
    /// The nominal line as local `[north, east]` metres from the site origin: instead of the
    /// straight-site keys.
    pub vertices_ne_m: Option<Vec<[f64; 2]>>,
    /// Polyline sampling interval, metres.
    pub sample_spacing_m: f64,
    /// Lateral meander of the true cable about its nominal line (sum of sines), along the
    /// site (straight) or along the nominal line's arc length (polyline).
    #[serde(default)]
    pub meander: Vec<MeanderConfig>,
    /// Buried (invisible) intervals, as arc length from the cable's start.
    #[serde(default)]
    pub buried: Vec<IntervalConfig>,
    /// Lateral drags of the true cable (anchor, trawl): each pulls it sideways into the
    /// friction catenary of the cable parameters below. The prior does not follow them.
    #[serde(default)]
    pub drag: Vec<DragConfig>,
    /// Immersed weight per metre, N/m (catenary).
    pub wet_weight_n_per_m: f64,
    /// Normal seabed friction coefficient.
    pub mu_normal: f64,
    /// Axial seabed friction coefficient.
    pub mu_axial: f64,
    /// Lay tension, N.
    pub lay_tension_n: f64,
    /// Minimum breaking load, N.
    pub mbl_n: f64,
}

/// One sine term of a lateral meander: `amplitude sin(2 pi along / wavelength + phase)`.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeanderConfig {
    /// Amplitude, metres.
    pub amplitude_m: f64,
    /// Wavelength along the site, metres.
    pub wavelength_m: f64,
    /// Phase, degrees.
    #[serde(default)]
    pub phase_deg: f64,
}

/// A lateral drag of the true cable: the cable leaves its as-laid line on both sides of the
/// load point along the lateral friction catenary of its parameters and reaches `offset_m`
/// at the load point.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DragConfig {
    /// The load point, site `along` from the cable's start, metres.
    pub at_m: f64,
    /// The lateral displacement at the load point, metres (> 0).
    pub offset_m: f64,
    /// Which way the cable is pulled, relative to its direction.
    pub side: DragSide,
}

/// Which way a drag pulls, relative to the cable's direction from its start.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum DragSide {
    /// To the right (positive `across`).
    Starboard,
    /// To the left (negative `across`).
    Port,
}

/// An interval `[from_m, to_m]`.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntervalConfig {
    /// Start, metres.
    pub from_m: f64,
    /// End, metres.
    pub to_m: f64,
}

/// The prior route: its own file, or the true cable's nominal line displaced and distorted.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PriorConfig {
    /// The prior as a Route Position List (CSV), relative to the scenario file; used as
    /// given, independent of the true cable.
    pub rpl: Option<PathBuf>,
    /// The prior as a GeoJSON `LineString` or `MultiLineString`, relative to the scenario
    /// file; used as given.
    pub geojson: Option<PathBuf>,
    /// Constant lateral offset of the prior from the true cable, metres, positive to the
    /// right of the cable's heading (default 0; a derived prior only).
    #[serde(default)]
    pub lateral_offset_m: f64,
    /// Rotation of the prior about the cable's mid-point, degrees (positive clockwise seen
    /// from above, i.e. from north towards east).
    #[serde(default)]
    pub rotation_deg: f64,
    /// Extra lateral distortion of the prior (sum of sines), metres.
    #[serde(default)]
    pub meander: Vec<MeanderConfig>,
    /// The prior's shape is its own: the nominal straight line plus `meander`, offset and
    /// rotation, without the true cable's `[cable] meander` (default false: the prior
    /// follows the true cable's meander).
    #[serde(default)]
    pub meander_independent: bool,
    /// Number of graph nodes the prior is resampled into (evenly spaced along `x_c`).
    pub nodes: usize,
}

/// A seabed substrate and its classifier error rates.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SubstrateConfig {
    /// Name, e.g. "sediment".
    pub name: String,
    /// False-positive rate per *image* (paper Table: 0.78 % sediment); converted to a
    /// per-tile rate (see README). Give this or `fp_per_tile`.
    pub fp_per_image: Option<f64>,
    /// False-positive rate per tile. Give this or `fp_per_image`.
    pub fp_per_tile: Option<f64>,
    /// Per-tile false-negative rate on this substrate; default `detector.cable_fn_per_tile`
    /// (or the one derived from `detector.cable_recall_per_image`).
    pub fn_per_tile: Option<f64>,
    /// Along-site extent `[from, to]`, metres; with `across_m` a rectangle (band).
    pub along_m: Option<[f64; 2]>,
    /// Across-site extent `[from, to]`, metres; default unlimited.
    pub across_m: Option<[f64; 2]>,
    /// A polygon of site points `[along, across]` instead of a band.
    pub polygon: Option<Vec<[f64; 2]>>,
}

/// A linear seabed feature (rock ridge, rope, trawl scar): tiles it crosses are marked
/// as cable with their own probability.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FeatureConfig {
    /// Name, e.g. "rope".
    pub name: String,
    /// Polyline of site points `[along, across]`, metres.
    pub points: Vec<[f64; 2]>,
    /// Probability that a tile the feature crosses is marked as cable.
    pub tile_detect_probability: f64,
}

/// A constant current plus a slow sinusoidal variation of its speed.
#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurrentConfig {
    /// Mean current speed, m/s.
    #[serde(default)]
    pub speed_m_s: f64,
    /// Direction the current flows towards, degrees from north.
    #[serde(default)]
    pub direction_deg: f64,
    /// Amplitude of the speed variation, m/s.
    #[serde(default)]
    pub variation_m_s: f64,
    /// Period of the variation, seconds (0: none).
    #[serde(default)]
    pub variation_period_s: f64,
}

/// Vehicle kinematics.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleConfig {
    /// Surge speed through the water, m/s (the cruise speed).
    pub surge_m_s: f64,
    /// Surge speed when the tracker asks to slow down, m/s (default half of `surge_m_s`;
    /// above the current, at most `surge_m_s`).
    #[serde(default)]
    pub slow_surge_m_s: Option<f64>,
    /// Largest turn rate, degrees per second.
    pub max_turn_rate_deg_s: f64,
    /// Heading controller gain: commanded turn rate per radian of heading error, 1/s.
    pub heading_gain_per_s: f64,
    /// Altitude above the seabed, metres.
    pub altitude_m: f64,
}

/// Navigation error: a first-order Gauss-Markov position error per axis.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NavigationConfig {
    /// Stationary standard deviation of the position error per axis, metres (the bound
    /// that USBL fixes keep the DVL-INS drift within).
    pub position_sigma_m: f64,
    /// Correlation time of the error, seconds (how slowly it wanders).
    pub correlation_time_s: f64,
    /// Constant heading bias of the estimate, degrees.
    #[serde(default)]
    pub heading_bias_deg: f64,
    /// The dead reckoning integrates the velocity with the biased heading, so the bias
    /// feeds the position error (a cross-track drift of `speed sin(bias)`, held by the same
    /// Gauss-Markov pull as the noise). Default false: the bias turns the heading only, as
    /// the shipped scenarios were measured.
    #[serde(default)]
    pub heading_bias_drives_drift: bool,
    /// The navigation reports its position covariance with each image,
    /// `position_sigma_m^2` per axis (the error model's stationary variance), which the
    /// tracker then uses as the observation's uncertainty where it exceeds the configured
    /// observation sigma. Default false: no covariance, as the shipped scenarios were
    /// measured.
    #[serde(default)]
    pub report_covariance: bool,
}

impl VehicleConfig {
    /// The slow surge speed, m/s: `slow_surge_m_s`, or half the cruise speed.
    pub fn slow_surge_m_s(&self) -> f64 {
        self.slow_surge_m_s.unwrap_or(0.5 * self.surge_m_s)
    }
}

/// Camera geometry and timing.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraConfig {
    /// Horizontal (athwartships) field of view, degrees.
    pub hfov_deg: f64,
    /// Vertical (fore-aft) field of view, degrees.
    pub vfov_deg: f64,
    /// One image is taken every this many seconds (inspection imagery).
    pub capture_period_s: f64,
    /// The classifier needs this long per image; it always takes the latest image.
    pub processing_period_s: f64,
}

/// Detector defaults.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DetectorModelConfig {
    /// Paper-style cable recall per image (0.133 in the trial); converted to a per-tile
    /// false-negative rate. Give this or `cable_fn_per_tile`.
    pub cable_recall_per_image: Option<f64>,
    /// Per-tile false-negative rate on tiles with visible cable.
    pub cable_fn_per_tile: Option<f64>,
}

/// Tracker parameters (the paper's unless stated).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackerParams {
    /// The waypoint distance `L_wp`, metres (the tracker settings'
    /// `guidance.waypoint_distance_m`).
    pub look_ahead_m: f64,
    /// Smallest zig-zag angle, degrees.
    pub beta_min_deg: f64,
    /// Largest zig-zag angle, degrees.
    pub beta_max_deg: f64,
    /// Return threshold beyond the envelope, metres.
    pub return_threshold_m: f64,
    /// Envelope floor `sigma_min`, metres.
    pub sigma_min_m: f64,
    /// Envelope ceiling `sigma_max`, metres.
    pub sigma_max_m: f64,
    /// Observation position uncertainty, metres (standard deviation).
    pub observation_sigma_m: f64,
    /// Consecutive filter distance `d_obs`, metres.
    pub d_obs_m: f64,
    /// Consecutive filter count `N_obs`.
    pub n_obs: usize,
    /// The along-route span a run must also cover before it is accepted, metres (the
    /// `run_span` improvement; absent: the tracker's default).
    #[serde(default)]
    pub min_run_span_m: Option<f64>,
    /// The tracker's rules: this crate's (the default) or the paper's alone.
    #[serde(default)]
    pub method: TrackerMethod,
    /// The improvements in force, by name (`cable_search::Improvement::name`, listed in the
    /// tracker's module docs); absent: all of them with the default method, none with
    /// `method = "paper"`, which takes no list.
    #[serde(default)]
    pub improvements: Option<Vec<String>>,
}

impl TrackerParams {
    /// The improvements in force.
    ///
    /// # Errors
    /// A message naming an unknown improvement, or a list given with `method = "paper"`.
    pub fn improvement_set(&self) -> Result<ImprovementSet, String> {
        match (&self.improvements, self.method) {
            (None, TrackerMethod::Improved) => Ok(ImprovementSet::DEFAULT),
            (None, TrackerMethod::Paper) => Ok(ImprovementSet::NONE),
            (Some(_), TrackerMethod::Paper) => Err(
                "tracker.improvements: method = \"paper\" flies none; give the list without it"
                    .into(),
            ),
            (Some(names), TrackerMethod::Improved) => names
                .iter()
                .map(|name| {
                    Improvement::from_name(name).ok_or_else(|| {
                        let known: Vec<&str> = Improvement::ALL.iter().map(|i| i.name()).collect();
                        format!(
                            "tracker.improvements: unknown improvement '{name}' (known: {})",
                            known.join(", ")
                        )
                    })
                })
                .collect(),
        }
    }
}

/// Which rules the tracker flies by.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum TrackerMethod {
    /// `TrackerSettings::paper_trial`: the paper's parameters with the `search` crate's
    /// improvements (its tracker module docs).
    #[default]
    Improved,
    /// `TrackerSettings::paper_method`: the paper's method end to end, no improvement.
    Paper,
}

/// Which surveys to run.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurveyConfig {
    /// Direction of the initial survey along `x_c`.
    pub direction: Direction,
    /// Run the follow-up survey back along the route.
    pub follow_up: bool,
}

/// A survey direction along `x_c`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Towards increasing `x_c`.
    Increasing,
    /// Towards decreasing `x_c`.
    Decreasing,
}

/// The lawnmower baseline.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LawnmowerConfig {
    /// Run it.
    pub enabled: bool,
    /// Track spacing as a fraction of the footprint width (1.0: edge to edge).
    pub swath_fraction: f64,
}

/// Metric settings.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MetricsConfig {
    /// Number `N` of evenly spaced true-cable points (the paper: 100).
    pub inspection_points: usize,
}

impl Default for MetricsConfig {
    fn default() -> Self {
        Self {
            inspection_points: 100,
        }
    }
}

/// Output settings.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputConfig {
    /// Trajectory CSV/SVG sampling period, seconds.
    pub trajectory_period_s: f64,
}

impl Default for OutputConfig {
    fn default() -> Self {
        Self {
            trajectory_period_s: 1.0,
        }
    }
}

/// Faults injected between the world and the pilot (see `faults.rs`); every key is optional
/// and off when absent.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FaultsConfig {
    /// Mean interval between navigation outliers (Poisson arrivals), seconds.
    pub nav_outlier_interval_s: Option<f64>,
    /// Magnitude of an outlier, metres (random direction; one step only).
    pub nav_outlier_m: Option<f64>,
    /// Mean interval between navigation resets (Poisson arrivals), seconds.
    pub nav_reset_interval_s: Option<f64>,
    /// Magnitude of a reset's persistent jump, metres (random direction).
    pub nav_reset_m: Option<f64>,
    /// Mean interval between classifier stalls (Poisson arrivals), seconds.
    pub classifier_stall_interval_s: Option<f64>,
    /// Length of a stall, seconds.
    pub classifier_stall_s: Option<f64>,
    /// Fraction of classifier results delivered twice (again at the next step).
    pub duplicate_frame_fraction: Option<f64>,
    /// Fraction of classifier results delivered after the next one.
    pub out_of_order_frame_fraction: Option<f64>,
    /// Standard deviation of the jitter of the time handed to the pilot, seconds.
    pub time_jitter_s: Option<f64>,
}

impl FaultsConfig {
    /// Whether any fault is configured.
    pub fn any(&self) -> bool {
        *self != Self::default()
    }

    fn validate(&self, dt_s: f64) -> Result<(), ScenarioError> {
        let f = |v: Option<f64>| v.is_none_or(|v| v.is_finite() && v >= 0.0);
        for (key, v) in [
            ("nav_outlier_m", self.nav_outlier_m),
            ("nav_reset_m", self.nav_reset_m),
            ("classifier_stall_s", self.classifier_stall_s),
            ("time_jitter_s", self.time_jitter_s),
        ] {
            check(f(v), &format!("faults.{key} must be finite and >= 0"))?;
        }
        for (key, v) in [
            ("duplicate_frame_fraction", self.duplicate_frame_fraction),
            (
                "out_of_order_frame_fraction",
                self.out_of_order_frame_fraction,
            ),
        ] {
            check(
                v.is_none_or(is_prob),
                &format!("faults.{key} must be in [0, 1]"),
            )?;
        }
        for (interval, i, magnitude, m) in [
            (
                "nav_outlier_interval_s",
                self.nav_outlier_interval_s,
                "nav_outlier_m",
                self.nav_outlier_m,
            ),
            (
                "nav_reset_interval_s",
                self.nav_reset_interval_s,
                "nav_reset_m",
                self.nav_reset_m,
            ),
            (
                "classifier_stall_interval_s",
                self.classifier_stall_interval_s,
                "classifier_stall_s",
                self.classifier_stall_s,
            ),
        ] {
            check(
                i.is_none_or(|i| i.is_finite() && i >= dt_s),
                &format!("faults.{interval} must be finite and at least sim.dt_s (a control step)"),
            )?;
            check(
                i.is_some() == m.is_some(),
                &format!(
                    "faults.{interval} and faults.{magnitude} go together: give both or neither"
                ),
            )?;
        }
        Ok(())
    }
}

/// A scenario that could not be read.
#[derive(Debug)]
pub enum ScenarioError {
    /// The scenario file, or a route file it names, could not be read.
    Read {
        /// The key naming the route file (`prior.rpl`, ...); `None` for the scenario itself.
        key: Option<&'static str>,
        /// The file, as opened.
        path: PathBuf,
        /// What went wrong (the reader's error, which names the place in the file).
        message: String,
    },
    /// TOML syntax or schema error (the message names the field).
    Parse(String),
    /// A value out of range.
    Invalid(String),
}

impl std::fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Read {
                key: Some(key),
                path,
                message,
            } => write!(f, "{key} = \"{}\": {message}", path.display()),
            Self::Read {
                key: None,
                path,
                message,
            } => write!(f, "cannot read {}: {message}", path.display()),
            Self::Parse(m) => write!(f, "scenario does not parse: {m}"),
            Self::Invalid(m) => write!(f, "invalid scenario: {m}"),
        }
    }
}

impl std::error::Error for ScenarioError {}

fn check(ok: bool, what: &str) -> Result<(), ScenarioError> {
    if ok {
        Ok(())
    } else {
        Err(ScenarioError::Invalid(what.to_string()))
    }
}

fn is_prob(p: f64) -> bool {
    (0.0..=1.0).contains(&p)
}

impl Scenario {
    /// Parses and validates a scenario.
    ///
    /// # Errors
    /// [`ScenarioError::Parse`] with toml's message (which names the offending key and
    /// line) for syntax, type and unknown-field errors; [`ScenarioError::Invalid`] naming
    /// the field for values out of range.
    pub fn from_toml(text: &str) -> Result<Self, ScenarioError> {
        Self::from_toml_in(text, Path::new(""))
    }

    /// Reads, parses and validates a scenario file; the route files it names are relative
    /// to its folder.
    ///
    /// # Errors
    /// [`ScenarioError::Read`] when the file cannot be read; otherwise as
    /// [`Scenario::from_toml_in`].
    pub fn from_file(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Read {
            key: None,
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Self::from_toml_in(&text, path.parent().unwrap_or(Path::new("")))
    }

    /// Parses and validates a scenario whose route files are relative to `dir`.
    ///
    /// # Errors
    /// As [`Scenario::from_toml`], and [`ScenarioError::Read`] naming the key of a route
    /// file that cannot be read or is malformed.
    pub fn from_toml_in(text: &str, dir: &Path) -> Result<Self, ScenarioError> {
        let mut s: Scenario =
            toml::from_str(text).map_err(|e| ScenarioError::Parse(e.to_string()))?;
        s.read_routes(dir)?;
        s.validate()?;
        Ok(s)
    }

    /// Reads the route files the scenario names (relative to `dir`) into [`Scenario::routes`].
    fn read_routes(&mut self, dir: &Path) -> Result<(), ScenarioError> {
        type Reader = fn(&Path) -> Result<Route, route_file::RouteFileError>;
        let read = |key: &'static str, path: &Path, reader: Reader| {
            let path = dir.join(path);
            reader(&path).map_err(|e| ScenarioError::Read {
                key: Some(key),
                path,
                message: e.to_string(),
            })
        };
        let p = &self.prior;
        self.routes.prior = match (&p.rpl, &p.geojson) {
            (Some(_), Some(_)) => {
                return Err(ScenarioError::Invalid(
                    "prior.rpl and prior.geojson: give one of them, not both".into(),
                ));
            }
            (Some(f), None) => Some(read("prior.rpl", f, route_file::read_rpl)?),
            (None, Some(f)) => Some(read("prior.geojson", f, route_file::read_geojson)?),
            (None, None) => None,
        };
        self.routes.cable = match &self.cable.rpl {
            Some(f) => Some(read("cable.rpl", f, route_file::read_rpl)?),
            None => None,
        };
        Ok(())
    }

    /// The embedded field trial.
    ///
    /// # Errors
    /// Only if the embedded file were broken (a test guards against that).
    pub fn field_trial() -> Result<Self, ScenarioError> {
        Self::from_toml(FIELD_TRIAL_TOML)
    }

    fn validate(&self) -> Result<(), ScenarioError> {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        check(pos(self.sim.dt_s), "sim.dt_s must be > 0")?;
        check(
            pos(self.sim.max_time_factor),
            "sim.max_time_factor must be > 0",
        )?;
        let c = &self.cable;
        self.validate_geometry_keys()?;
        // The nominal line (and with it the prior, the site and its projection) is built by
        // the world, once: it names the key it refuses.
        let layout = crate::site::Layout::new(self).map_err(ScenarioError::Invalid)?;
        let length_m = layout.nominal_length_m(c);
        check(pos(length_m), "cable.length_m must be > 0")?;
        check(
            pos(c.sample_spacing_m) && c.sample_spacing_m <= length_m,
            "cable.sample_spacing_m must be > 0 and at most the cable's length",
        )?;
        check(
            length_m / c.sample_spacing_m <= 5.0e6,
            "the cable's length / cable.sample_spacing_m must be at most 5e6",
        )?;
        for m in c.meander.iter().chain(self.prior.meander.iter()) {
            check(
                m.amplitude_m.is_finite() && pos(m.wavelength_m) && m.phase_deg.is_finite(),
                "meander: amplitude_m and phase_deg finite, wavelength_m > 0",
            )?;
        }
        for b in &c.buried {
            check(
                b.from_m.is_finite() && b.to_m.is_finite() && b.from_m < b.to_m,
                "cable.buried: from_m < to_m, both finite",
            )?;
        }
        for (i, d) in c.drag.iter().enumerate() {
            check(
                d.at_m.is_finite() && (0.0..=length_m).contains(&d.at_m),
                &format!("cable.drag[{i}].at_m must be finite and in [0, the cable's length]"),
            )?;
            check(
                d.offset_m.is_finite() && d.offset_m > 0.0,
                &format!("cable.drag[{i}].offset_m must be finite and > 0"),
            )?;
        }
        crate::world::drag_shapes(c).map_err(ScenarioError::Invalid)?;
        check(
            self.prior.lateral_offset_m.is_finite() && self.prior.rotation_deg.is_finite(),
            "prior.lateral_offset_m and prior.rotation_deg must be finite",
        )?;
        check(
            (2..=1_000_000).contains(&self.prior.nodes),
            "prior.nodes must be in 2..=1000000",
        )?;
        check(
            !self.substrate.is_empty(),
            "at least one [[substrate]] (the background) is needed",
        )?;
        for (i, s) in self.substrate.iter().enumerate() {
            let name = &s.name;
            check(
                s.fp_per_image.is_some() != s.fp_per_tile.is_some(),
                &format!("substrate '{name}': give exactly one of fp_per_image, fp_per_tile"),
            )?;
            let fp = s.fp_per_image.or(s.fp_per_tile).unwrap_or(f64::NAN);
            check(
                is_prob(fp),
                &format!("substrate '{name}': false-positive rate must be in [0, 1]"),
            )?;
            check(
                s.fn_per_tile.is_none_or(is_prob),
                &format!("substrate '{name}': fn_per_tile must be in [0, 1]"),
            )?;
            let has_region = s.along_m.is_some() || s.across_m.is_some() || s.polygon.is_some();
            if i == 0 {
                check(
                    !has_region,
                    &format!(
                        "substrate '{name}': the first substrate is the background and takes no region"
                    ),
                )?;
            } else {
                check(
                    has_region,
                    &format!("substrate '{name}': give along_m/across_m or polygon"),
                )?;
                check(
                    !(s.polygon.is_some() && (s.along_m.is_some() || s.across_m.is_some())),
                    &format!("substrate '{name}': polygon excludes along_m/across_m"),
                )?;
                for r in s.along_m.iter().chain(s.across_m.iter()) {
                    check(
                        r[0].is_finite() && r[1].is_finite() && r[0] < r[1],
                        &format!("substrate '{name}': ranges need from < to, finite"),
                    )?;
                }
                if let Some(p) = &s.polygon {
                    check(
                        p.len() >= 3 && p.iter().flatten().all(|v| v.is_finite()),
                        &format!("substrate '{name}': polygon needs >= 3 finite points"),
                    )?;
                }
            }
        }
        for f in &self.feature {
            check(
                f.points.len() >= 2 && f.points.iter().flatten().all(|v| v.is_finite()),
                &format!("feature '{}': points needs >= 2 finite points", f.name),
            )?;
            check(
                is_prob(f.tile_detect_probability),
                &format!("feature '{}': tile_detect_probability in [0, 1]", f.name),
            )?;
        }
        let cur = &self.current;
        check(
            cur.speed_m_s.is_finite()
                && cur.direction_deg.is_finite()
                && cur.variation_m_s.is_finite()
                && cur.variation_period_s.is_finite()
                && cur.variation_period_s >= 0.0,
            "current: finite values, variation_period_s >= 0",
        )?;
        let v = &self.vehicle;
        check(
            pos(v.surge_m_s) && pos(v.max_turn_rate_deg_s) && pos(v.heading_gain_per_s),
            "vehicle: surge_m_s, max_turn_rate_deg_s, heading_gain_per_s > 0",
        )?;
        check(
            (cur.speed_m_s.abs() + cur.variation_m_s.abs()) < v.surge_m_s,
            "current: speed + variation must stay below vehicle.surge_m_s",
        )?;
        check(
            v.slow_surge_m_s() <= v.surge_m_s
                && (cur.speed_m_s.abs() + cur.variation_m_s.abs()) < v.slow_surge_m_s(),
            "vehicle.slow_surge_m_s must exceed the current's speed + variation and not exceed surge_m_s",
        )?;
        check(pos(v.altitude_m), "vehicle.altitude_m must be > 0")?;
        let n = &self.navigation;
        check(
            n.position_sigma_m.is_finite() && n.position_sigma_m >= 0.0,
            "navigation.position_sigma_m must be >= 0",
        )?;
        check(
            pos(n.correlation_time_s),
            "navigation.correlation_time_s must be > 0",
        )?;
        check(
            n.heading_bias_deg.is_finite(),
            "navigation.heading_bias_deg must be finite",
        )?;
        let cam = &self.camera;
        check(
            !(n.heading_bias_drives_drift && n.heading_bias_deg.abs() >= 90.0),
            "navigation.heading_bias_deg must be below 90 degrees when it drives the drift",
        )?;
        check(
            cam.hfov_deg > 0.0
                && cam.hfov_deg < 180.0
                && cam.vfov_deg > 0.0
                && cam.vfov_deg < 180.0,
            "camera.hfov_deg and camera.vfov_deg must be in (0, 180)",
        )?;
        check(
            pos(cam.capture_period_s) && pos(cam.processing_period_s),
            "camera.capture_period_s and camera.processing_period_s must be > 0",
        )?;
        let d = &self.detector;
        check(
            d.cable_recall_per_image.is_some() != d.cable_fn_per_tile.is_some(),
            "detector: give exactly one of cable_recall_per_image, cable_fn_per_tile",
        )?;
        check(
            d.cable_recall_per_image.is_none_or(is_prob) && d.cable_fn_per_tile.is_none_or(is_prob),
            "detector: rates must be in [0, 1]",
        )?;
        check(
            pos(self.lawnmower.swath_fraction) && self.lawnmower.swath_fraction <= 2.0,
            "lawnmower.swath_fraction must be in (0, 2]",
        )?;
        check(
            (1..=1_000_000).contains(&self.metrics.inspection_points),
            "metrics.inspection_points must be in 1..=1000000",
        )?;
        check(
            pos(self.output.trajectory_period_s),
            "output.trajectory_period_s must be > 0",
        )?;
        self.faults.validate(self.sim.dt_s)?;
        // The cable and the tracker are checked by the libraries that use them, once: the
        // settings they are built into name the field they refuse.
        let camera = CameraModel::new(cam.hfov_deg, cam.vfov_deg, v.altitude_m)
            .map_err(|e| ScenarioError::Invalid(format!("camera: {e}")))?;
        tracker::settings(self, camera.camera)
            .map_err(ScenarioError::Invalid)?
            .build()
            .map_err(|e| ScenarioError::Invalid(format!("tracker: {e}")))?;
        Ok(())
    }

    /// Which of the `[cable]`, `[prior]` and `[site]` keys go together: one nominal line,
    /// a prior file used as given, a site origin only where positions are geodetic.
    fn validate_geometry_keys(&self) -> Result<(), ScenarioError> {
        let c = &self.cable;
        let straight = [
            c.start_ne_m.is_some(),
            c.heading_deg.is_some(),
            c.length_m.is_some(),
        ];
        let lines = [
            straight.iter().any(|k| *k),
            c.rpl.is_some(),
            c.vertices_ne_m.is_some(),
        ];
        check(
            lines.iter().filter(|k| **k).count() == 1,
            "cable: give one nominal line: start_ne_m, heading_deg and length_m (a straight \
             site), or rpl, or vertices_ne_m",
        )?;
        if lines[0] {
            check(
                straight.iter().all(|k| *k),
                "cable: a straight site needs start_ne_m, heading_deg and length_m",
            )?;
            check(
                c.start_ne_m.iter().flatten().all(|v| v.is_finite())
                    && c.heading_deg.is_some_and(f64::is_finite),
                "cable.start_ne_m and cable.heading_deg must be finite",
            )?;
        }
        if let Some(v) = &c.vertices_ne_m {
            check(
                v.len() >= 2,
                &format!(
                    "cable.vertices_ne_m needs at least 2 points, has {}",
                    v.len()
                ),
            )?;
            if let Some(i) = v.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
                return Err(ScenarioError::Invalid(format!(
                    "cable.vertices_ne_m[{i}] must be finite"
                )));
            }
        }
        let p = &self.prior;
        if p.rpl.is_some() || p.geojson.is_some() {
            check(
                p.lateral_offset_m == 0.0
                    && p.rotation_deg == 0.0
                    && p.meander.is_empty()
                    && !p.meander_independent,
                "prior: a prior from rpl or geojson is used as given: lateral_offset_m, \
                 rotation_deg, meander and meander_independent are for a derived prior",
            )?;
        }
        let site = &self.site;
        check(
            !site.straightened
                || p.rpl.is_some()
                || p.geojson.is_some()
                || c.rpl.is_some()
                || c.vertices_ne_m.is_some(),
            "site.straightened needs a polyline prior ([prior] rpl or geojson, or a [cable] \
             polyline): a straight site is straight already",
        )?;
        check(
            site.origin_lat_deg.is_some() == site.origin_lon_deg.is_some(),
            "site.origin_lat_deg and site.origin_lon_deg go together: give both or neither",
        )?;
        check(
            site.origin_lat_deg.is_none()
                || self.routes.prior.is_some()
                || self.routes.cable.is_some(),
            "site.origin_lat_deg and site.origin_lon_deg need positions in latitude and \
             longitude ([prior] rpl or geojson, or [cable] rpl)",
        )?;
        Ok(())
    }
}
