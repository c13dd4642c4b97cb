//! The tracker's error type.
//!
//! The guidance pieces of this crate have their own [`crate::Error`]; the tracker adds the
//! failures of its own inputs and wraps the errors of the crates it builds on. A step that
//! returns an error has changed nothing.

use core::fmt;

/// Why the tracker refused a configuration, a construction or a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TrackerError {
    /// A time, pose or observation is NaN or infinite (or overflows in the cable frame).
    NonFinite,
    /// The step's time is earlier than the previous step's.
    TimeReversed,
    /// `start_follow_up` outside [`Mode::Done`](super::Mode::Done).
    NotDone,
    /// The planned survey interval reaches beyond the route's first or last node.
    IntervalOutsideRoute,
    /// The look-ahead distance `L_wp` is not finite and positive.
    InvalidLookAhead,
    /// The envelope's step is not finite and positive.
    InvalidEnvelopeStep,
    /// The route-bearing standard deviation is NaN or not positive.
    InvalidBearingSigma,
    /// The local-search distance is not finite and non-negative.
    InvalidLocalSearch,
    /// A guidance parameter (LOS, zig-zag, return) was refused.
    Guidance(crate::Error),
    /// The route map refused its configuration, prior or storage.
    Route(cable_graph::RouteError),
    /// The catenary refused the cable parameters or the envelope.
    Catenary(catenary::Error),
}

impl fmt::Display for TrackerError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite => f.write_str("a time, pose or observation is NaN or infinite"),
            Self::TimeReversed => f.write_str("the step's time is earlier than the previous one"),
            Self::NotDone => {
                f.write_str("a follow-up survey can only start once the survey is done")
            }
            Self::IntervalOutsideRoute => {
                f.write_str("the survey interval reaches beyond the route's nodes")
            }
            Self::InvalidLookAhead => f.write_str("the look-ahead distance is not positive"),
            Self::InvalidEnvelopeStep => f.write_str("the envelope step is not positive"),
            Self::InvalidBearingSigma => {
                f.write_str("the route-bearing standard deviation is not positive")
            }
            Self::InvalidLocalSearch => {
                f.write_str("the local-search distance is not finite and non-negative")
            }
            Self::Guidance(e) => write!(f, "guidance: {e}"),
            Self::Route(e) => write!(f, "route map: {e}"),
            Self::Catenary(e) => write!(f, "catenary: {e}"),
        }
    }
}

impl core::error::Error for TrackerError {}

impl From<crate::Error> for TrackerError {
    fn from(e: crate::Error) -> Self {
        Self::Guidance(e)
    }
}

impl From<cable_graph::RouteError> for TrackerError {
    fn from(e: cable_graph::RouteError) -> Self {
        Self::Route(e)
    }
}

impl From<catenary::Error> for TrackerError {
    fn from(e: catenary::Error) -> Self {
        Self::Catenary(e)
    }
}
