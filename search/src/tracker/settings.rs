//! The tracker's settings: plain pub-field structs, grouped as the tracker uses them, built
//! into the validated [`TrackerConfig`] in one step ([`TrackerSettings::build`]).
//!
//! The settings are the control plane (what a mission file or a ground station sets); the
//! [`TrackerConfig`] they build is the data plane the tracker trusts at every step. Nothing
//! is checked when a field is set; [`TrackerSettings::build`] checks every field once and
//! names the first bad one ([`TrackerError::InvalidConfig`] with a [`Field`]).

use cable_catenary::{CableParams, SigmaLimits};
use cable_detect_tiles::{Camera, DetectorConfig};
use cable_graph::route::RouteMapSettings;

use super::config::TrackerConfig;
use super::error::{Field, TrackerError};
use super::improvement::ImprovementSet;
use super::nav_guard::NavigationSettings;
use super::speed::SpeedSettings;
use crate::{ReturnConfig, Side};

/// Everything the tracker needs, as plain settings (module docs).
///
/// ```
/// use cable_detect_tiles::Camera;
/// use cable_search::{Field, TrackerError, TrackerSettings};
/// let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0)?;
/// let mut settings = TrackerSettings::paper_trial(camera);
/// settings.guidance.waypoint_distance_m = 6.0;
/// let config = settings.build()?;
/// assert_eq!(config.waypoint_distance_m(), 6.0);
/// settings.guidance.waypoint_distance_m = 0.0;
/// assert_eq!(settings.build(), Err(TrackerError::InvalidConfig(Field::WaypointDistance)));
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct TrackerSettings {
    /// The paper's guidance: waypoint distance, LOS, zig-zag, return to route.
    pub guidance: GuidanceSettings,
    /// This workspace's changes to the paper's method (module docs of the tracker): which
    /// are in force and their parameters; `None` is the paper's method.
    pub improvements: Option<Improvements>,
    /// The route map.
    pub route: RouteMapSettings,
    /// The catenary envelope's limits `[sigma_min, sigma_max]`: the route map's envelope,
    /// the zig-zag's angle scale and the local search all read them from the envelope.
    pub limits: SigmaLimits,
    /// The cable, for the catenary envelope.
    pub cable: CableParams,
    /// The catenary envelope table's step `h`, m (finite, positive).
    pub envelope_step_m: f64,
    /// The camera.
    pub camera: Camera,
    /// The line detector's thresholds (e.g. [`DetectorConfig::for_camera`] for the grid size
    /// in use).
    pub detector: DetectorConfig,
    /// The tile grid size the detector's thresholds were made for: a tracker of another grid
    /// `N` refuses the settings ([`TrackerError::DetectorGridMismatch`]);
    /// [`Self::for_grid`] sets both (absent from a file: 3, the paper's).
    #[cfg_attr(feature = "serde", serde(default = "paper_grid"))]
    pub detector_grid: usize,
    /// Navigation faults: the speed bound on pose jumps and the distance past the end before
    /// Done (absent from a file: [`NavigationSettings::DEFAULT`]).
    #[cfg_attr(feature = "serde", serde(default))]
    pub navigation: NavigationSettings,
    /// When the command asks to slow down (absent from a file: [`SpeedSettings::DEFAULT`]).
    #[cfg_attr(feature = "serde", serde(default))]
    pub speed: SpeedSettings,
}

/// The paper's guidance settings.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct GuidanceSettings {
    /// `L_wp`: the distance from an observation to its cable-following waypoint along the
    /// followed bearing, m (finite, positive).
    pub waypoint_distance_m: f64,
    /// The LOS / ILOS steering law along a segment.
    pub los: LosSettings,
    /// The zig-zag search's angles.
    pub zigzag: ZigZagSettings,
    /// The return to route.
    pub ret: ReturnSettings,
}

/// LOS / ILOS steering settings ([`IlosConfig`](crate::IlosConfig)).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct LosSettings {
    /// `Delta`: the LOS lookahead distance along the segment, m (finite, positive).
    pub lookahead_m: f64,
    /// `kappa`: the ILOS integral gain, m/s (finite, non-negative; 0 is plain LOS used as a
    /// heading law).
    pub kappa_mps: f64,
}

/// Zig-zag angles ([`ZigZagConfig`](crate::ZigZagConfig)): `beta` grows from `beta_min` at
/// `sigma_min` to `beta_max` at `sigma_max`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ZigZagSettings {
    /// `beta_min`, rad, in `(0, pi/2)`, at most `beta_max`.
    pub beta_min_rad: f64,
    /// `beta_max`, rad, in `(0, pi/2)`.
    pub beta_max_rad: f64,
    /// The side a first leg takes from exactly on the estimated route, where neither side
    /// is more likely ([`ZigZag`](crate::ZigZag), "Sides"); absent from a file: `Positive`.
    #[cfg_attr(feature = "serde", serde(default = "positive_side"))]
    pub tie_side: Side,
}

#[cfg(feature = "serde")]
fn paper_grid() -> usize {
    3
}

#[cfg(feature = "serde")]
fn positive_side() -> Side {
    Side::Positive
}

/// Return-to-route settings ([`ReturnConfig`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ReturnSettings {
    /// Return when more than this far beyond the envelope, m (finite, non-negative).
    pub threshold_m: f64,
    /// The baseline of the route-direction estimate, m (finite, positive).
    pub tangent_baseline_m: f64,
}

/// This workspace's changes to the paper's method: the switches in force and the
/// parameters of changes 2 to 4 and 6 (module docs of the tracker; change 5's gain is
/// [`LosSettings::kappa_mps`], changes 7 and 8 are the route map's
/// [`RouteMapSettings`] anchor and kernel, change 9 the detector's line checks).
///
/// A change is in force when its switch is in [`Self::enabled`]; a switch that is off
/// gives the paper's value whatever the parameter says (the observed bearing alone, no local
/// search, no miss budget, no acquisition sweep, plain LOS, the paper's cost function of
/// [`RouteMapSettings::paper_method`], the detector without line checks, and a first
/// `L_wp` leg along the route from outside the corridor's range).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Improvements {
    /// The switches in force (a list of names in a file; absent: all of them).
    #[cfg_attr(feature = "serde", serde(default))]
    pub enabled: ImprovementSet,
    /// Change 2: the standard deviation of the cable's direction about the estimated
    /// route's tangent, the prior of the bearing fusion, rad (positive, not NaN;
    /// `f64::INFINITY` follows the observed bearing alone).
    pub route_bearing_sigma_rad: f64,
    /// Change 3: the local-search distance `D_trust` along the route from the last
    /// confirmed observation, m (finite, non-negative; 0 is none).
    pub local_search_m: f64,
    /// Change 4: consecutive classified frames without a line after which a follow is given
    /// up (at least 1; `u32::MAX` only at the segment's end).
    pub follow_miss_frames: u32,
    /// Change 6: the acquisition sweep of a survey that starts with no accepted observation;
    /// `None` flies the paper's zig-zag from the start.
    pub acquisition: Option<Acquisition>,
}

/// The acquisition sweep (change 6 of the tracker's module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Acquisition {
    /// The fixed zig angle of the acquisition legs, rad, in `(0, pi/2)`.
    pub beta_rad: f64,
    /// How many completed legs the sweep lasts (0: none).
    pub legs: u32,
}

impl TrackerSettings {
    /// LOS lookahead distance `Delta` of the paper-trial settings, m: about one and a half
    /// footprint lengths, so that a vehicle a footprint off the segment turns back at about
    /// 35 degrees.
    pub const PAPER_LOS_LOOKAHEAD_M: f64 = 3.0;

    /// The paper's field trial: `L_wp = 12 m`, zig-zag 30 to 50 degrees, return threshold
    /// 10 m (tangent baseline 2 m), LOS lookahead [`Self::PAPER_LOS_LOOKAHEAD_M`], the
    /// route map's [`RouteMapSettings::paper_trial`], the envelope limits
    /// [`SigmaLimits::PAPER_TRIAL`] (3 to 14.14 m), the trial cable, a 0.1 m envelope step, and the detector thresholds of [`DetectorConfig::for_camera`] for the paper's
    /// 3 x 3 tiles, the navigation checks of [`NavigationSettings::DEFAULT`]; with this crate's [`Improvements::DEFAULT`] and ILOS gain
    /// [`Improvements::DEFAULT_ILOS_GAIN_MPS`], which [`Self::paper_method`] turns off.
    ///
    /// ```
    /// use cable_detect_tiles::Camera;
    /// use cable_search::TrackerSettings;
    /// let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0)?;
    /// let settings = TrackerSettings::paper_trial(camera);
    /// assert_eq!(settings.guidance.waypoint_distance_m, 12.0);
    /// assert_eq!(settings.guidance.ret.threshold_m, 10.0);
    /// assert!(settings.build().is_ok());
    /// # Ok::<(), cable_detect_tiles::Error>(())
    /// ```
    #[must_use]
    pub fn paper_trial(camera: Camera) -> Self {
        Self {
            guidance: GuidanceSettings {
                waypoint_distance_m: 12.0,
                los: LosSettings {
                    lookahead_m: Self::PAPER_LOS_LOOKAHEAD_M,
                    kappa_mps: Improvements::DEFAULT_ILOS_GAIN_MPS,
                },
                zigzag: ZigZagSettings {
                    beta_min_rad: 30f64.to_radians(),
                    beta_max_rad: 50f64.to_radians(),
                    tie_side: Side::Positive,
                },
                ret: ReturnSettings {
                    threshold_m: ReturnConfig::PAPER_THRESHOLD_M,
                    tangent_baseline_m: ReturnConfig::DEFAULT_TANGENT_BASELINE_M,
                },
            },
            improvements: Some(Improvements::DEFAULT),
            route: RouteMapSettings::paper_trial(),
            limits: SigmaLimits::PAPER_TRIAL,
            cable: CableParams::PAPER_TRIAL,
            envelope_step_m: 0.1,
            camera,
            detector: DetectorConfig::for_camera::<3>(&camera),
            detector_grid: 3,
            navigation: NavigationSettings::DEFAULT,
            speed: SpeedSettings::DEFAULT,
        }
    }

    /// The paper's method end to end: [`Self::paper_trial`] without this workspace's
    /// improvements (the observed bearing alone, the search always about the route map's
    /// corridor, the paper's zig-zag from the start, follows given up only at the follow
    /// segment's end, plain LOS, the paper's cost function
    /// ([`RouteMapSettings::paper_method`]: least squares, only the anchor that keeps the
    /// problem well posed), and the paper's detection rule of at least two tiles).
    ///
    /// ```
    /// use cable_detect_tiles::Camera;
    /// use cable_search::TrackerSettings;
    /// let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0)?;
    /// let config = TrackerSettings::paper_method(camera).build()?;
    /// assert!(config.route_bearing_sigma_rad().is_infinite());
    /// assert_eq!(config.local_search_m(), 0.0);
    /// assert_eq!((config.acquisition(), config.ilos().kappa_mps()), (None, 0.0));
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    #[must_use]
    pub fn paper_method(camera: Camera) -> Self {
        let mut settings = Self::paper_trial(camera);
        settings.improvements = None;
        settings.guidance.los.kappa_mps = 0.0;
        settings.route = RouteMapSettings::paper_method();
        settings.detector = settings.detector.with_line_checks(false);
        settings
    }

    /// The same settings with only the improvements of `enabled` in force, at this
    /// workspace's parameters where none were set ([`Improvements::DEFAULT`]). A switch only
    /// gates its parameter: start from [`Self::paper_trial`], whose ILOS gain, route kernel
    /// and anchors and detector line checks are this workspace's ([`Self::paper_method`]
    /// holds the paper's values there, which a switch turned on leaves as they are).
    ///
    /// ```
    /// use cable_detect_tiles::Camera;
    /// use cable_search::{Improvement, ImprovementSet, TrackerSettings};
    /// let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0)?;
    /// let all_but = ImprovementSet::DEFAULT.without(Improvement::LocalSearch);
    /// let config = TrackerSettings::paper_trial(camera).with_improvements(all_but).build()?;
    /// assert_eq!((config.improvements(), config.local_search_m()), (all_but, 0.0));
    /// let none = TrackerSettings::paper_trial(camera).with_improvements(ImprovementSet::NONE);
    /// assert_eq!(none.build()?.improvements(), ImprovementSet::NONE);
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    #[must_use]
    pub fn with_improvements(self, enabled: ImprovementSet) -> Self {
        let mut improvements = self.improvements.unwrap_or(Improvements::DEFAULT);
        improvements.enabled = enabled;
        Self {
            improvements: Some(improvements),
            ..self
        }
    }

    /// The same settings with the detector's thresholds for an `N` x `N` tile grid
    /// ([`DetectorConfig::for_camera`], the line checks kept as they were), for a
    /// `Tracker<N, _>`.
    ///
    /// ```
    /// use cable_detect_tiles::Camera;
    /// use cable_search::TrackerSettings;
    /// let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0)?;
    /// let settings = TrackerSettings::paper_trial(camera).for_grid::<5>();
    /// assert_eq!(settings.detector_grid, 5);
    /// # Ok::<(), cable_detect_tiles::Error>(())
    /// ```
    #[must_use]
    pub fn for_grid<const N: usize>(self) -> Self {
        let checks = self.detector.line_checks();
        Self {
            detector: DetectorConfig::for_camera::<N>(&self.camera).with_line_checks(checks),
            detector_grid: N,
            ..self
        }
    }

    /// Checks every field once and builds the validated configuration.
    ///
    /// # Errors
    /// [`TrackerError::InvalidConfig`] naming the first field out of its range (the fields'
    /// docs give the ranges), [`TrackerError::Route`] with the route map's
    /// [`RouteError::InvalidConfig`](cable_graph::RouteError::InvalidConfig) for its
    /// settings.
    pub fn build(&self) -> Result<TrackerConfig, TrackerError> {
        TrackerConfig::try_from(*self)
    }
}

impl Improvements {
    /// Default standard deviation of the cable's direction about the estimated route's
    /// tangent, rad (8 degrees): the prior of the bearing fusion (change 2).
    pub const DEFAULT_ROUTE_BEARING_SIGMA_RAD: f64 = 8.0 * core::f64::consts::PI / 180.0;

    /// Default local-search distance `D_trust`, m (change 3).
    pub const DEFAULT_LOCAL_SEARCH_M: f64 = 24.0;

    /// Default miss budget of a follow, classified frames (change 4).
    pub const DEFAULT_FOLLOW_MISS_FRAMES: u32 = 20;

    /// Default ILOS integral gain `kappa`, m/s: the integral action that cancels the
    /// cross-track offset a cross current holds against plain LOS (change 5; it is a
    /// [`LosSettings`] field, 0 in the paper's method).
    pub const DEFAULT_ILOS_GAIN_MPS: f64 = 0.2;

    /// Default acquisition sweep: 85 degrees (nearly across the route), 2 legs (one sweep
    /// to an edge and one across the whole envelope to the other; change 6).
    pub const DEFAULT_ACQUISITION: Acquisition = Acquisition {
        beta_rad: 85.0 * core::f64::consts::PI / 180.0,
        legs: 2,
    };

    /// Change 11 (`run_span`): the along-route span a run must cover before it is accepted,
    /// m, when the route settings leave
    /// [`RouteMapSettings::min_run_span_m`](cable_graph::route::RouteMapSettings) at 0.
    pub const MIN_RUN_SPAN_M: f64 = 1.0;

    /// Change 12 (`confirmed_span`): how far along the route the accepted observations must
    /// reach before the searched corridor may close below `sigma_max`, m (module
    /// `evidence`).
    pub const CONFIRMED_SPAN_M: f64 = 5.0;

    /// Change 14 (`lateral_runs`): how far apart along the route two observations of one
    /// run may be, m, when the route settings leave
    /// [`RouteMapSettings::run_gap_m`](cable_graph::route::RouteMapSettings) at 0. Two
    /// results of the CPU classifier (4.5 s apart) on a cable followed at 0.5 m/s are 2.3 m
    /// apart: farther than `d_obs`, so the paper's distance test breaks the run between
    /// every pair; this gap lets a run go on over the few results in a row the classifier
    /// misses (the tracker's own count, [`Self::RUN_GAP_FRAMES`], bounds them).
    pub const RUN_GAP_M: f64 = 10.0;

    /// Change 15 (`curvature`): the bend factors' standard deviation, in lay curvatures
    /// `1 / R0`, when the route settings leave
    /// [`RouteMapSettings::curvature_scale`](cable_graph::route::RouteMapSettings) at 0.
    pub const CURVATURE_SCALE: f64 = 2.0;

    /// Change 14 (`lateral_runs`): the most classified frames without a line between two
    /// observations of one run; one more ends the run. A cable followed at the CPU rate
    /// gives a line in about one frame of three; isolated false positives at a fast image
    /// rate are tens of frames apart, and must not chain into a run across the gap.
    pub const RUN_GAP_FRAMES: u32 = 4;

    /// The default changes ([`ImprovementSet::DEFAULT`]) at their defaults.
    pub const DEFAULT: Self = Self {
        enabled: ImprovementSet::DEFAULT,
        route_bearing_sigma_rad: Self::DEFAULT_ROUTE_BEARING_SIGMA_RAD,
        local_search_m: Self::DEFAULT_LOCAL_SEARCH_M,
        follow_miss_frames: Self::DEFAULT_FOLLOW_MISS_FRAMES,
        acquisition: Some(Self::DEFAULT_ACQUISITION),
    };

    /// The paper's rules in the same terms: no switch on, the observed bearing alone, no
    /// local search, follows given up only at the segment's end, no acquisition sweep. A
    /// tracker without improvements (`None`) runs by these.
    pub const PAPER: Self = Self {
        enabled: ImprovementSet::NONE,
        route_bearing_sigma_rad: f64::INFINITY,
        local_search_m: 0.0,
        follow_miss_frames: u32::MAX,
        acquisition: None,
    };
}

/// Checks `ok` for `field`.
pub(super) fn check(ok: bool, field: Field) -> Result<(), TrackerError> {
    if ok {
        Ok(())
    } else {
        Err(TrackerError::InvalidConfig(field))
    }
}
