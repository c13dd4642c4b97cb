#![doc = include_str!("../README.md")]
#![no_std]
#![forbid(unsafe_code)]

mod clamp;
mod corridor;
mod error;
pub mod lawnmower;
pub mod los;
pub mod recovery;
#[cfg(feature = "serde")]
mod serde_impls;
pub mod tracker;
pub mod zigzag;

/// The `nalgebra` that the crates below this one are written in (a prior's
/// [`Point2`](nalgebra::Point2), say), re-exported so that a caller does not pin the same
/// version by hand.
pub use cable_frame::nalgebra;

pub use corridor::{Corridor, SampledCorridor, UniformCorridor};
pub use error::Error;
pub use lawnmower::{Lawnmower, LawnmowerCommand, LawnmowerFollower};
pub use los::{Ilos, IlosConfig, Los, LosOutput, PathSegment, TrackErrors};
pub use recovery::{ReturnCommand, ReturnConfig, ReturnToRoute};
pub use tracker::{
    Acquisition, Command, CovarianceFault, Field, FrameCounts, FrameRefusal, FrameResult,
    GuidanceSettings, Improvement, ImprovementSet, Improvements, LosSettings, MAX_RANGE_M, Mode,
    NavigationSettings, OwnedTracker, POSE_HISTORY, PoseCheck, ReturnSettings, RouteCorridor,
    RouteStorageLengths, SpeedRequest, SpeedSettings, StepInput, StepReport, Tracker,
    TrackerConfig, TrackerError, TrackerSettings, ZigZagSettings,
};
pub use zigzag::{Leg, LegEnd, Side, ZigZag, ZigZagConfig};
