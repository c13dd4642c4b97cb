//! The tracker's error type.
//!
//! The guidance pieces of this crate have their own [`crate::Error`]; the tracker names the
//! settings field it refuses ([`Field`]), adds the failures of its own inputs and wraps the
//! errors of the crates it builds on. A step that returns an error has changed nothing.

use core::fmt;

/// A [`TrackerSettings`](super::TrackerSettings) field, for [`TrackerError::InvalidConfig`]:
/// its `Display` is the field's path in the settings and the range it must lie in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum Field {
    /// `guidance.waypoint_distance_m`, `L_wp`: finite and positive.
    WaypointDistance,
    /// `guidance.los.lookahead_m`, the LOS lookahead `Delta`: finite and positive.
    LosLookahead,
    /// `guidance.los.kappa_mps`, the ILOS gain `kappa`: finite and non-negative.
    IlosGain,
    /// `guidance.zigzag.beta_min_rad`: in `(0, pi/2)` and at most `beta_max_rad`.
    BetaMin,
    /// `guidance.zigzag.beta_max_rad`: in `(0, pi/2)`.
    BetaMax,
    /// `guidance.ret.threshold_m`: finite and non-negative.
    ReturnThreshold,
    /// `guidance.ret.tangent_baseline_m`: finite and positive.
    TangentBaseline,
    /// `improvements.route_bearing_sigma_rad`: positive (infinity allowed), not NaN.
    RouteBearingSigma,
    /// `improvements.local_search_m`, `D_trust`: finite and non-negative.
    LocalSearch,
    /// `improvements.follow_miss_frames`: at least 1.
    FollowMissFrames,
    /// `improvements.acquisition.beta_rad`: in `(0, pi/2)`.
    AcquisitionAngle,
    /// `envelope_step_m`: finite and positive.
    EnvelopeStep,
    /// `navigation.max_speed_mps`: finite and positive.
    MaxSpeed,
    /// `navigation.jump_margin_m`: finite and non-negative.
    JumpMargin,
    /// `navigation.confirm_poses`: at least 1.
    ConfirmPoses,
    /// `navigation.done_distance_m`: finite and non-negative.
    DoneDistance,
    /// `speed.slow_after_s`: finite and positive.
    SlowAfter,
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::WaypointDistance => {
                "`guidance.waypoint_distance_m` (L_wp) must be finite and positive"
            }
            Self::LosLookahead => "`guidance.los.lookahead_m` (Delta) must be finite and positive",
            Self::IlosGain => "`guidance.los.kappa_mps` (kappa) must be finite and non-negative",
            Self::BetaMin => {
                "`guidance.zigzag.beta_min_rad` must lie in (0, pi/2) and not exceed beta_max"
            }
            Self::BetaMax => "`guidance.zigzag.beta_max_rad` must lie in (0, pi/2)",
            Self::ReturnThreshold => "`guidance.ret.threshold_m` must be finite and non-negative",
            Self::TangentBaseline => {
                "`guidance.ret.tangent_baseline_m` must be finite and positive"
            }
            Self::RouteBearingSigma => {
                "`improvements.route_bearing_sigma_rad` must be positive (or infinite)"
            }
            Self::LocalSearch => "`improvements.local_search_m` must be finite and non-negative",
            Self::FollowMissFrames => "`improvements.follow_miss_frames` must be at least 1",
            Self::AcquisitionAngle => "`improvements.acquisition.beta_rad` must lie in (0, pi/2)",
            Self::EnvelopeStep => "`envelope_step_m` must be finite and positive",
            Self::MaxSpeed => "`navigation.max_speed_mps` must be finite and positive",
            Self::JumpMargin => "`navigation.jump_margin_m` must be finite and non-negative",
            Self::ConfirmPoses => "`navigation.confirm_poses` must be at least 1",
            Self::DoneDistance => "`navigation.done_distance_m` must be finite and non-negative",
            Self::SlowAfter => "`speed.slow_after_s` must be finite and positive",
        })
    }
}

/// Why the tracker refused its settings, a construction or a step.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum TrackerError {
    /// A time, pose or observation is NaN or infinite (or overflows in the cable frame).
    NonFinite,
    /// A finite pose beyond the documented range: farther than
    /// [`MAX_RANGE_M`](super::MAX_RANGE_M) from the frame's origin, along or across.
    OutOfRange,
    /// The detector's thresholds were made for another tile grid than the tracker's `N`
    /// ([`TrackerSettings::detector_grid`](super::TrackerSettings::detector_grid)).
    DetectorGridMismatch {
        /// The grid size the settings' detector was made for.
        configured: usize,
        /// The tracker's grid size `N`.
        grid: usize,
    },
    /// The envelope table (`E` entries at `envelope_step_m`) ends before the catenary
    /// envelope reaches `sigma_max`: beyond it the envelope would jump to `sigma_max`.
    EnvelopeTableTooSmall,
    /// The frame's navigation covariance is not a covariance: the fault says why (module
    /// `nav_covariance` of the tracker).
    NavCovariance(super::CovarianceFault),
    /// The step's time is earlier than the previous step's.
    TimeReversed,
    /// `start_follow_up` or `resume` outside [`Mode::Done`](super::Mode::Done).
    NotDone,
    /// The planned survey interval reaches beyond the route's first or last node.
    IntervalOutsideRoute,
    /// A tracker setting is out of its range: the field says which, and its range.
    InvalidConfig(Field),
    /// A step of an idle tracker, which has no route yet
    /// ([`Tracker::idle`](super::Tracker::idle); [`Tracker::restart`](super::Tracker::restart)
    /// gives it one).
    NoRoute,
    /// The route map refused its settings (the [`RouteError::InvalidConfig`] field says
    /// which), its prior or its storage.
    ///
    /// [`RouteError::InvalidConfig`]: cable_graph::RouteError::InvalidConfig
    Route(cable_graph::RouteError),
    /// The catenary refused the cable parameters or the envelope.
    Catenary(cable_catenary::Error),
    /// The cable frame could not be fitted to the prior route, or the prior could not be
    /// resampled into it ([`Tracker::from_prior`](super::Tracker::from_prior)).
    Frame(cable_frame::Error),
}

impl fmt::Display for TrackerError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite => f.write_str("a time, pose or observation is NaN or infinite"),
            Self::OutOfRange => {
                f.write_str("a pose is beyond the tracker's range (MAX_RANGE_M from the origin)")
            }
            Self::DetectorGridMismatch { configured, grid } => write!(
                f,
                "the detector's thresholds are for a {configured} x {configured} tile grid, the tracker's is {grid} x {grid}"
            ),
            Self::EnvelopeTableTooSmall => f.write_str(
                "the envelope table ends before the envelope reaches sigma_max (raise E or the step)",
            ),
            Self::NavCovariance(fault) => write!(f, "the frame's navigation covariance: {fault}"),
            Self::TimeReversed => f.write_str("the step's time is earlier than the previous one"),
            Self::NotDone => {
                f.write_str("a survey can only be followed up or resumed once it is done")
            }
            Self::IntervalOutsideRoute => {
                f.write_str("the survey interval reaches beyond the route's nodes")
            }
            Self::NoRoute => f.write_str("the tracker has no route yet: restart it from a prior"),
            Self::InvalidConfig(field) => write!(f, "tracker settings: {field}"),
            Self::Route(e) => write!(f, "route map: {e}"),
            Self::Catenary(e) => write!(f, "catenary: {e}"),
            Self::Frame(e) => write!(f, "cable frame: {e}"),
        }
    }
}

impl core::error::Error for TrackerError {}

impl From<cable_graph::RouteError> for TrackerError {
    fn from(e: cable_graph::RouteError) -> Self {
        Self::Route(e)
    }
}

impl From<cable_frame::Error> for TrackerError {
    fn from(e: cable_frame::Error) -> Self {
        Self::Frame(e)
    }
}

impl From<cable_catenary::Error> for TrackerError {
    fn from(e: cable_catenary::Error) -> Self {
        Self::Catenary(e)
    }
}
