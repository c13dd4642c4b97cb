#![doc = include_str!("../README.md")]
#![no_std]
#![forbid(unsafe_code)]

pub mod closed_form;
mod envelope;
mod error;
mod integrator;
mod params;
#[cfg(feature = "serde")]
mod serde_impls;

pub use closed_form::{ProfileEnd, ProfileNode};
pub use envelope::{Envelope, MIN_ALLOWANCE_FRACTION, SigmaLimits};
pub use error::{Error, Parameter};
pub use integrator::ProfileIter;
pub use params::CableParams;
