//! The route map's error type.
//!
//! The crate's solver layer has its own [`crate::Error`]; the route map adds the failures of
//! its own inputs (observations, priors, storage, configuration) and wraps a solver error in
//! [`RouteError::Solver`]. Every `RouteError` is returned before anything the map holds was
//! changed, or after it was restored: a call that fails leaves the map exactly as it was.

use core::fmt;

/// Which storage slice or capacity an error refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum Capacity {
    /// Per-node slices (node slots, estimates, covariances, workspace, between factors).
    Nodes,
    /// Observation slots (accepted observations and the pending run).
    Observations,
    /// Observation factors (the unary slice beyond one anchor per node).
    Factors,
    /// Bend factors and their solver scratch, for a configuration with a curvature shape
    /// prior ([`RouteStorage::with_bend`](super::RouteStorage::with_bend)).
    Bend,
}

impl fmt::Display for Capacity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Nodes => "node storage",
            Self::Observations => "observation storage",
            Self::Factors => "observation factor storage",
            Self::Bend => "bend factor storage",
        })
    }
}

/// A [`RouteMapConfig`](super::RouteMapConfig) field, for error messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum ConfigField {
    /// Observation position standard deviation.
    ObservationSigma,
    /// Consecutive-filter distance `d_obs`.
    DObs,
    /// Consecutive-filter count `N_obs`.
    NObs,
    /// Robust kernel scale.
    KernelScale,
    /// Solver iteration limit.
    MaxIterations,
    /// Anchor standard deviation.
    AnchorSigma,
    /// Along-track standard deviation of a shape factor.
    AlongSigma,
    /// The along-route span a run must cover: finite and non-negative.
    MinRunSpan,
    /// The along-route gap of a run: finite and non-negative.
    RunGap,
    /// The envelope's `sigma_max`: it must be finite and positive (it is the anchor's
    /// default standard deviation).
    SigmaMax,
    /// The envelope table's step (in place: [`RouteMap::restart`](super::RouteMap::restart)).
    EnvelopeStep,
    /// The curvature shape prior's scale: finite and non-negative.
    CurvatureScale,
}

impl fmt::Display for ConfigField {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::ObservationSigma => "observation sigma",
            Self::DObs => "d_obs",
            Self::NObs => "N_obs",
            Self::KernelScale => "robust kernel scale",
            Self::MaxIterations => "solver iteration limit",
            Self::AnchorSigma => "anchor sigma",
            Self::AlongSigma => "along-track shape sigma",
            Self::MinRunSpan => "minimum run span",
            Self::RunGap => "run gap",
            Self::SigmaMax => "the envelope's sigma_max",
            Self::CurvatureScale => "curvature scale",
            Self::EnvelopeStep => "the envelope table's step",
        })
    }
}

/// Why a route map operation was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum RouteError {
    /// A configuration value out of its range.
    InvalidConfig(ConfigField),
    /// An observation coordinate or its time is NaN or infinite.
    NonFiniteObservation,
    /// An observation's standard deviation is not finite and positive.
    InvalidObservationSigma,
    /// An observation's `x_c` lies beyond the route's ends by more than one node spacing, or
    /// its `y_c` beyond [`MAX_COORDINATE_M`](super::MAX_COORDINATE_M).
    ObservationOffRoute,
    /// An observation's time is earlier than the previous observation's.
    TimeReversed,
    /// Fewer than two prior nodes.
    TooFewNodes,
    /// A prior node is NaN or infinite, or beyond [`MAX_COORDINATE_M`](super::MAX_COORDINATE_M).
    NonFinitePrior {
        /// Index of the node.
        index: usize,
    },
    /// The prior's `x_c` does not strictly increase at this node.
    PriorNotIncreasing {
        /// Index of the node.
        index: usize,
    },
    /// The prior's nodes are not evenly spaced along `x_c` (relative tolerance `1e-6`).
    PriorNotEvenlySpaced {
        /// Index of the first node whose spacing differs.
        index: usize,
    },
    /// Storage slices have inconsistent lengths, or are too small for the prior.
    StorageTooSmall {
        /// Which storage.
        what: Capacity,
        /// Entries required.
        required: usize,
        /// Entries provided.
        provided: usize,
    },
    /// Accepting the observation would need more storage than there is; the observation is
    /// refused and the map is unchanged. Nothing of the current run is lost: later
    /// observations that fit are still taken.
    CapacityExhausted {
        /// Which storage ran out.
        what: Capacity,
        /// Its capacity.
        capacity: usize,
    },
    /// The solver refused the problem (not expected for a validated map).
    Solver(crate::Error),
}

impl fmt::Display for RouteError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidConfig(field) => {
                write!(f, "route map configuration: {field} out of range")
            }
            Self::NonFiniteObservation => {
                f.write_str("an observation or its time is NaN or infinite")
            }
            Self::InvalidObservationSigma => {
                f.write_str("the observation's standard deviation is not finite and positive")
            }
            Self::ObservationOffRoute => {
                f.write_str("the observation lies beyond the ends of the route or far off it")
            }
            Self::TimeReversed => f.write_str("the observation is older than the previous one"),
            Self::TooFewNodes => f.write_str("a route needs at least two prior nodes"),
            Self::NonFinitePrior { index } => {
                write!(f, "prior node {index} is NaN, infinite or out of range")
            }
            Self::PriorNotIncreasing { index } => {
                write!(f, "prior node {index} does not advance along x_c")
            }
            Self::PriorNotEvenlySpaced { index } => {
                write!(f, "prior node {index} breaks the even spacing along x_c")
            }
            Self::StorageTooSmall {
                what,
                required,
                provided,
            } => write!(
                f,
                "{what}: {required} entries required, {provided} provided"
            ),
            Self::CapacityExhausted { what, capacity } => {
                write!(f, "{what} full ({capacity} entries)")
            }
            Self::Solver(e) => write!(f, "solver: {e}"),
        }
    }
}

impl core::error::Error for RouteError {}

impl From<crate::Error> for RouteError {
    fn from(e: crate::Error) -> Self {
        Self::Solver(e)
    }
}
