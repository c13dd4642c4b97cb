#![doc = include_str!("../README.md")]
#![no_std]
#![forbid(unsafe_code)]

mod angle;
mod error;
mod frame;
pub mod geodesy;
mod pose;
mod resample;
pub mod route_frame;
#[cfg(feature = "serde")]
mod serde_impls;
mod track_frame;

/// The `nalgebra` that this crate's API is written in ([`Point2`](nalgebra::Point2),
/// [`Vector2`](nalgebra::Vector2), [`Isometry2`](nalgebra::Isometry2)), re-exported so that a
/// caller builds a prior without pinning the same version by hand.
pub use nalgebra;

pub use angle::wrap_angle_rad;
pub use error::Error;
pub use frame::{CableFrame, CablePoint, CablePose};
pub use pose::{BodyOffset, Pose2};
pub use resample::SurveyInterval;
pub use route_frame::{KpHint, RouteFrame, RouteVertex};
pub use track_frame::{TrackFrame, TrackPose};
