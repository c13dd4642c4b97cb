#![doc = include_str!("../README.md")]
#![no_std]
#![forbid(unsafe_code)]

mod camera;
mod error;
mod fit;
mod grid;
mod project;
#[cfg(feature = "serde")]
mod serde_impls;

pub use camera::{BodyPoint, Camera};
pub use error::Error;
pub use fit::{BodyObservation, Detection, DetectorConfig, FitQuality};
pub use grid::TileGrid;
pub use project::{CableObservation, SurveyDirection, waypoint};
