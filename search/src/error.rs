//! The crate's error type: one small `Copy` enum, so that every fallible call can hand it
//! back by value from an embedded control loop.

use core::fmt;

/// What went wrong. Every fallible function leaves the state it was called on unchanged
/// when it returns one of these.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum Error {
    /// An input was NaN or infinite (pose, position, time step, parameter).
    NonFinite,
    /// The LOS lookahead distance `Delta` was not strictly positive.
    InvalidLookahead,
    /// The ILOS integral gain `kappa` was negative.
    InvalidGain,
    /// An angle was outside its allowed open interval (zig-zag `beta` and the ILOS crab
    /// limit must lie in `(0, pi/2)`).
    InvalidAngle,
    /// `beta_min > beta_max`.
    AngleOrder,
    /// The time step was negative.
    InvalidTimeStep,
    /// A path segment had (numerically) zero length.
    DegenerateSegment,
    /// A corridor was malformed: empty or non-finite along range, nodes out of order,
    /// a negative or non-finite half width, or storage of mismatched lengths.
    InvalidCorridor,
    /// The vehicle's along-route position lies outside the corridor's along range, so
    /// there is no route estimate to search about.
    OutsideCorridor,
    /// The vehicle is at (or beyond) the end of the corridor in the survey direction:
    /// there is no room left for another leg.
    CorridorEnd,
    /// The lawnmower swath was not strictly positive.
    InvalidSwath,
    /// The lawnmower half width was negative.
    InvalidHalfWidth,
    /// The lawnmower would need more tracks than [`crate::lawnmower::MAX_TRACKS`].
    TooManyTracks,
    /// The return-to-route threshold or tangent baseline was negative or zero where a
    /// positive value is needed.
    InvalidThreshold,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let text = match self {
            Self::NonFinite => "input is NaN or infinite",
            Self::InvalidLookahead => "LOS lookahead distance must be positive",
            Self::InvalidGain => "ILOS integral gain must be non-negative",
            Self::InvalidAngle => "angle must lie strictly between 0 and pi/2",
            Self::AngleOrder => "beta_min must not exceed beta_max",
            Self::InvalidTimeStep => "time step must be non-negative",
            Self::DegenerateSegment => "path segment has zero length",
            Self::InvalidCorridor => "corridor is malformed",
            Self::OutsideCorridor => "vehicle is outside the corridor's along range",
            Self::CorridorEnd => "vehicle is at the end of the corridor",
            Self::InvalidSwath => "swath must be positive",
            Self::InvalidHalfWidth => "half width must be non-negative",
            Self::TooManyTracks => "lawnmower needs too many tracks",
            Self::InvalidThreshold => "threshold must be non-negative (baseline positive)",
        };
        f.write_str(text)
    }
}

impl core::error::Error for Error {}
