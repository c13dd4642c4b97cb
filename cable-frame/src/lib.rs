#![doc = include_str!("../README.md")]
#![no_std]
#![forbid(unsafe_code)]

mod angle;
mod error;
mod frame;
mod pose;
mod resample;

pub use angle::wrap_angle_rad;
pub use error::Error;
pub use frame::{CableFrame, CablePoint, CablePose};
pub use pose::{BodyOffset, Pose2};
pub use resample::SurveyInterval;
