//! The tracker's validated configuration, built once from [`TrackerSettings`].

use cable_catenary::{CableParams, SigmaLimits};
use cable_detect_tiles::{Camera, DetectorConfig};
use cable_graph::RouteMapConfig;
use core::f64::consts::FRAC_PI_2;

use super::error::{Field, TrackerError};
use super::improvement::{Improvement, ImprovementSet};
use super::nav_guard::NavigationSettings;
use super::settings::{Acquisition, Improvements, TrackerSettings, check};
use super::speed::SpeedSettings;
use crate::{IlosConfig, ReturnConfig, ZigZagConfig};

/// Everything the tracker needs, validated once: built from [`TrackerSettings`] by
/// [`TrackerSettings::build`] (or `TrackerConfig::try_from`), and trusted by every step.
///
/// ```
/// use cable_detect_tiles::Camera;
/// use cable_search::{TrackerConfig, TrackerSettings};
/// let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0)?;
/// let config = TrackerConfig::try_from(TrackerSettings::paper_trial(camera))?;
/// assert_eq!(config.waypoint_distance_m(), 12.0);
/// assert_eq!(config.ret().threshold_m(), 10.0);
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackerConfig {
    settings: TrackerSettings,
    /// The improvements' parameters in force: the paper's value for every switch that is
    /// off ([`Improvements::PAPER`] without any).
    improvements: Improvements,
    ilos: IlosConfig,
    zigzag: ZigZagConfig,
    route: RouteMapConfig,
    /// The along span of what one step can plan, `2 sigma_max / tan(beta_min) + L_wp`, m
    /// ([`Self::plan_span_m`]), kept so that a step needs no `tan`.
    plan_span_m: f64,
}

impl TryFrom<TrackerSettings> for TrackerConfig {
    type Error = TrackerError;

    fn try_from(settings: TrackerSettings) -> Result<Self, TrackerError> {
        let guidance = &settings.guidance;
        check(
            positive(guidance.waypoint_distance_m),
            Field::WaypointDistance,
        )?;
        // The guidance configurations say what is wrong, not which value: the field named
        // is the one out of its range.
        let los = &guidance.los;
        let ilos = IlosConfig::try_new(los.lookahead_m, los.kappa_mps).map_err(|_| {
            TrackerError::InvalidConfig(if positive(los.lookahead_m) {
                Field::IlosGain
            } else {
                Field::LosLookahead
            })
        })?;
        let given = settings.improvements.unwrap_or(Improvements::PAPER);
        let on = |i: Improvement| given.enabled.contains(i);
        // Switched off, integral LOS is plain LOS: the gain was checked above, then dropped.
        let ilos = if on(Improvement::IntegralLos) {
            ilos
        } else {
            IlosConfig::try_new(los.lookahead_m, 0.0)
                .map_err(|_| TrackerError::InvalidConfig(Field::LosLookahead))?
        };
        // Checked here, kept in the settings ([`Self::ret`] rebuilds it from them).
        let ret = &guidance.ret;
        ReturnConfig::try_new(ret.threshold_m)
            .and_then(|c| c.with_tangent_baseline_m(ret.tangent_baseline_m))
            .map_err(|_| {
                TrackerError::InvalidConfig(
                    if ret.threshold_m.is_finite() && ret.threshold_m >= 0.0 {
                        Field::TangentBaseline
                    } else {
                        Field::ReturnThreshold
                    },
                )
            })?;
        check(
            !(given.route_bearing_sigma_rad.is_nan() || given.route_bearing_sigma_rad <= 0.0),
            Field::RouteBearingSigma,
        )?;
        check(
            given.local_search_m.is_finite() && given.local_search_m >= 0.0,
            Field::LocalSearch,
        )?;
        check(given.follow_miss_frames >= 1, Field::FollowMissFrames)?;
        check(
            given.acquisition.is_none_or(|a| quarter_turn(a.beta_rad)),
            Field::AcquisitionAngle,
        )?;
        let mut route = settings.route;
        if !on(Improvement::RobustKernel) {
            route = route.without_robust_kernel();
        }
        if !on(Improvement::RouteAnchor) {
            route = route.without_prior_anchor();
        }
        // Off, the paper's filter whatever the route settings say; on, their span, or the
        // tracker's when they leave it at the paper's 0.
        if !on(Improvement::RunSpan) {
            route.min_run_span_m = 0.0;
        } else if route.min_run_span_m == 0.0 {
            route.min_run_span_m = Improvements::MIN_RUN_SPAN_M;
        }
        route.free_heading = on(Improvement::FreeHeading);
        // As for the span: off, no curvature prior; on, the settings' scale or the tracker's.
        if !on(Improvement::Curvature) {
            route.curvature_scale = 0.0;
        } else if route.curvature_scale == 0.0 {
            route.curvature_scale = Improvements::CURVATURE_SCALE;
        }
        // As for the span: off, the paper's distance test; on, the settings' gap or the
        // tracker's.
        if !on(Improvement::LateralRuns) {
            route.run_gap_m = 0.0;
        } else if route.run_gap_m == 0.0 {
            route.run_gap_m = Improvements::RUN_GAP_M;
        }
        let route = route.build()?;
        let paper = Improvements::PAPER;
        let improvements = Improvements {
            enabled: given.enabled,
            route_bearing_sigma_rad: if on(Improvement::BearingFusion) {
                given.route_bearing_sigma_rad
            } else {
                paper.route_bearing_sigma_rad
            },
            local_search_m: if on(Improvement::LocalSearch) {
                given.local_search_m
            } else {
                paper.local_search_m
            },
            follow_miss_frames: if on(Improvement::MissBudget) {
                given.follow_miss_frames
            } else {
                paper.follow_miss_frames
            },
            acquisition: if on(Improvement::AcquisitionSweep) {
                given.acquisition
            } else {
                paper.acquisition
            },
        };
        let zigzag = &guidance.zigzag;
        let zigzag = ZigZagConfig::try_new(zigzag.beta_min_rad, zigzag.beta_max_rad)
            .map(|c| c.with_tie_side(zigzag.tie_side))
            .map_err(|_| {
                TrackerError::InvalidConfig(
                    if quarter_turn(zigzag.beta_min_rad) && !quarter_turn(zigzag.beta_max_rad) {
                        Field::BetaMax
                    } else {
                        Field::BetaMin
                    },
                )
            })?;
        check(positive(settings.envelope_step_m), Field::EnvelopeStep)?;
        settings.navigation.validate()?;
        settings.speed.validate()?;
        let plan_span_m = plan_span_m(
            settings.limits,
            zigzag,
            settings.guidance.waypoint_distance_m,
        );
        Ok(Self {
            settings,
            improvements,
            ilos,
            zigzag,
            route,
            plan_span_m,
        })
    }
}

impl TrackerConfig {
    /// The configuration of an idle tracker, which has no route yet and refuses to step
    /// ([`Tracker::idle`](super::Tracker::idle)): the paper's method with plain LOS of a 1 m
    /// lookahead and a placeholder camera ([`Camera::SQUARE_90_DEG`]), every part one the
    /// checks of `try_from` accept, built in `const` context. A restart replaces it.
    pub(crate) const IDLE: Self = {
        let camera = Camera::SQUARE_90_DEG;
        let detector = match DetectorConfig::try_new(2, 0.0, 1.0) {
            Ok(detector) => detector,
            // Evaluated at compile time: this arm cannot be reached at run time.
            Err(_) => panic!("a valid detector configuration"),
        };
        let zigzag = ZigZagConfig::paper_trial();
        let ret = ReturnConfig::paper_trial();
        let route = cable_graph::route::RouteMapSettings::paper_trial();
        Self {
            settings: TrackerSettings {
                guidance: super::settings::GuidanceSettings {
                    waypoint_distance_m: 1.0,
                    los: super::settings::LosSettings {
                        lookahead_m: 1.0,
                        kappa_mps: 0.0,
                    },
                    zigzag: super::settings::ZigZagSettings {
                        beta_min_rad: zigzag.beta_min_rad(),
                        beta_max_rad: zigzag.beta_max_rad(),
                        tie_side: crate::Side::Positive,
                    },
                    ret: super::settings::ReturnSettings {
                        threshold_m: ret.threshold_m(),
                        tangent_baseline_m: ret.tangent_baseline_m(),
                    },
                },
                improvements: None,
                route,
                limits: SigmaLimits::PAPER_TRIAL,
                cable: CableParams::PAPER_TRIAL,
                envelope_step_m: 1.0,
                camera,
                detector,
                detector_grid: 3,
                navigation: super::nav_guard::NavigationSettings::DEFAULT,
                speed: super::speed::SpeedSettings::DEFAULT,
            },
            improvements: Improvements::PAPER,
            ilos: IlosConfig::PLAIN_UNIT,
            zigzag,
            route: RouteMapConfig::paper_method(),
            // `tan` is not a `const fn`: the idle tracker never steps (it has no route), and
            // a restart brings a checked configuration, which computes the span.
            plan_span_m: f64::INFINITY,
        }
    };
}

/// `2 sigma_max / tan(beta_min) + L_wp`, m: the longest zig-zag leg (across the widest
/// envelope at the shallowest angle) plus the waypoint distance.
fn plan_span_m(limits: SigmaLimits, zigzag: ZigZagConfig, waypoint_distance_m: f64) -> f64 {
    2.0 * limits.max_m() / libm::tan(zigzag.beta_min_rad()) + waypoint_distance_m
}

fn positive(value: f64) -> bool {
    value.is_finite() && value > 0.0
}

fn quarter_turn(angle_rad: f64) -> bool {
    angle_rad > 0.0 && angle_rad < FRAC_PI_2
}

impl TrackerConfig {
    /// The settings it was built from.
    #[must_use]
    pub fn settings(&self) -> &TrackerSettings {
        &self.settings
    }

    /// `L_wp`, the distance from an observation to its waypoint, m.
    #[must_use]
    pub fn waypoint_distance_m(&self) -> f64 {
        self.settings.guidance.waypoint_distance_m
    }

    /// The ILOS configuration (`Delta`, `kappa`).
    #[must_use]
    pub fn ilos(&self) -> IlosConfig {
        self.ilos
    }

    /// The zig-zag configuration.
    #[must_use]
    pub fn zigzag(&self) -> ZigZagConfig {
        self.zigzag
    }

    /// The return-to-route configuration.
    #[must_use]
    pub fn ret(&self) -> ReturnConfig {
        let ret = &self.settings.guidance.ret;
        ReturnConfig::checked(ret.threshold_m, ret.tangent_baseline_m)
    }

    /// The route map configuration in force (least squares and the well-posedness anchor
    /// unless [`Improvement::RobustKernel`] and [`Improvement::RouteAnchor`] are on).
    #[must_use]
    pub fn route(&self) -> RouteMapConfig {
        self.route
    }

    /// The along span of what one step can plan, m: the longest zig-zag leg, across the
    /// widest envelope at the shallowest angle, plus `L_wp`,
    /// `2 sigma_max / tan(beta_min) + L_wp` (computed once, when the configuration is
    /// checked).
    #[must_use]
    pub fn plan_span_m(&self) -> f64 {
        self.plan_span_m
    }

    /// The catenary envelope's limits.
    #[must_use]
    pub fn limits(&self) -> SigmaLimits {
        self.settings.limits
    }

    /// The cable parameters.
    #[must_use]
    pub fn cable(&self) -> CableParams {
        self.settings.cable
    }

    /// The envelope table step, m.
    #[must_use]
    pub fn envelope_step_m(&self) -> f64 {
        self.settings.envelope_step_m
    }

    /// The detector configuration in force (the settings' thresholds; the line checks only
    /// with [`Improvement::LineChecks`] on).
    #[must_use]
    pub fn detector(&self) -> DetectorConfig {
        let detector = self.settings.detector;
        let checks = self.improvements.enabled.contains(Improvement::LineChecks);
        detector.with_line_checks(detector.line_checks() && checks)
    }

    /// The improvements in force.
    #[must_use]
    pub fn improvements(&self) -> ImprovementSet {
        self.improvements.enabled
    }

    /// Whether a vehicle outside the corridor's along range zig-zags at once
    /// ([`Improvement::ZigzagAtOnce`]) rather than first flying `L_wp` along the route.
    #[must_use]
    pub fn zigzag_at_once(&self) -> bool {
        self.improvements
            .enabled
            .contains(Improvement::ZigzagAtOnce)
    }

    /// Whether a follow-up survey keeps the first survey's observation factors in the route
    /// map ([`Improvement::KeptEvidence`]) rather than making the estimate its prior.
    #[must_use]
    pub fn keeps_evidence(&self) -> bool {
        self.improvements
            .enabled
            .contains(Improvement::KeptEvidence)
    }

    /// Whether the searched corridor stays at `sigma_max` until the accepted evidence is
    /// confirmed ([`Improvement::ConfirmedSpan`]).
    #[must_use]
    pub fn confirms_evidence(&self) -> bool {
        self.improvements
            .enabled
            .contains(Improvement::ConfirmedSpan)
    }

    /// The most classified frames without a line between two observations of one run
    /// ([`Improvement::LateralRuns`]); `None` with it off (the paper's filter counts no
    /// frames).
    #[must_use]
    pub fn run_gap_frames(&self) -> Option<u32> {
        self.improvements
            .enabled
            .contains(Improvement::LateralRuns)
            .then_some(super::Improvements::RUN_GAP_FRAMES)
    }

    /// The camera.
    #[must_use]
    pub fn camera(&self) -> Camera {
        self.settings.camera
    }

    /// The standard deviation of the cable's direction about the route's tangent, rad
    /// (infinite without the improvements: the observed bearing alone).
    #[must_use]
    pub fn route_bearing_sigma_rad(&self) -> f64 {
        self.improvements.route_bearing_sigma_rad
    }

    /// The local-search distance `D_trust`, m (0 without the improvements).
    #[must_use]
    pub fn local_search_m(&self) -> f64 {
        self.improvements.local_search_m
    }

    /// Consecutive classified frames without a line after which a follow is given up
    /// (`u32::MAX` without the improvements: only at the segment's end).
    #[must_use]
    pub fn follow_miss_frames(&self) -> u32 {
        self.improvements.follow_miss_frames
    }

    /// The navigation-fault settings (the speed bound and the distance past the end).
    #[must_use]
    pub fn navigation(&self) -> NavigationSettings {
        self.settings.navigation
    }

    /// When the command asks to slow down.
    #[must_use]
    pub fn speed(&self) -> SpeedSettings {
        self.settings.speed
    }

    /// The acquisition sweep, if any.
    #[must_use]
    pub fn acquisition(&self) -> Option<Acquisition> {
        self.improvements.acquisition
    }
}
