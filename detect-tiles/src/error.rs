//! The one error type of this crate.

use core::fmt;

/// Why a grid, a camera, a detector configuration or a look-ahead distance was rejected.
///
/// Every fallible function of this crate returns this type; on failure nothing is built and
/// nothing the caller owns is changed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum Error {
    /// An altitude, field of view, offset, threshold or distance was NaN or infinite.
    NonFinite,
    /// The camera altitude was zero or negative.
    NonPositiveAltitude,
    /// A field of view was not in the open interval `(0, pi)`, or so close to `pi` that the
    /// footprint is not a finite positive number in `f32`.
    FovOutOfRange,
    /// A classifier score was NaN or infinite (a broken classifier, not "no cable").
    NonFiniteScore {
        /// Image row of the tile (0 is the top of the image).
        row: usize,
        /// Image column of the tile (0 is the left of the image).
        col: usize,
    },
    /// A tile index was outside the `N x N` grid.
    TileOutOfRange {
        /// Requested row.
        row: usize,
        /// Requested column.
        col: usize,
    },
    /// The minimum number of tiles for a line was below two: one tile has no direction.
    MinTilesTooSmall,
    /// The maximum RMS line residual was negative.
    NegativeResidual,
    /// The maximum eigenvalue ratio was outside `[0, 1]`.
    RatioOutOfRange,
    /// The look-ahead distance `L_wp` was zero or negative.
    NonPositiveLookAhead,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite => f.write_str("a value is NaN or infinite"),
            Self::NonPositiveAltitude => f.write_str("the camera altitude is not positive"),
            Self::FovOutOfRange => {
                f.write_str("a field of view is not in (0, pi) or gives no finite footprint")
            }
            Self::NonFiniteScore { row, col } => {
                write!(
                    f,
                    "the score of tile (row {row}, col {col}) is NaN or infinite"
                )
            }
            Self::TileOutOfRange { row, col } => {
                write!(f, "tile (row {row}, col {col}) is outside the grid")
            }
            Self::MinTilesTooSmall => f.write_str("a line needs a minimum of at least two tiles"),
            Self::NegativeResidual => f.write_str("the maximum line residual is negative"),
            Self::RatioOutOfRange => f.write_str("the maximum eigenvalue ratio is not in [0, 1]"),
            Self::NonPositiveLookAhead => f.write_str("the look-ahead distance is not positive"),
        }
    }
}

impl core::error::Error for Error {}
