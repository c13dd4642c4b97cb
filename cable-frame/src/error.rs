//! The one error type of this crate.

use core::fmt;

/// Why a pose, an offset, a prior route, a resampling request or a geodetic input was rejected.
///
/// Every fallible function of this crate returns this type and leaves its inputs and any
/// caller storage as they were when it fails.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum Error {
    /// A coordinate, heading, range or interval bound was NaN or infinite.
    NonFinite,
    /// A range (a length) was negative.
    NegativeLength,
    /// The prior route has fewer than two points.
    TooFewPoints,
    /// Every point of the prior route is the same point: it defines no direction.
    CoincidentPoints,
    /// The prior route does not advance strictly along `x_c`: point `index` is not beyond
    /// point `index - 1`. The cable frame assumes each along-route distance has one lateral
    /// offset: a curved route belongs in a [`RouteFrame`](crate::RouteFrame) (KP and DCC
    /// along the polyline; for a tracker, `Tracker::from_route_prior` of `cable-search`).
    DoublesBack {
        /// Index of the first prior point that does not advance along `x_c`.
        index: usize,
    },
    /// Fewer than two nodes were asked for.
    TooFewNodes,
    /// More nodes were asked for than the storage holds.
    CapacityExceeded {
        /// Nodes asked for.
        requested: usize,
        /// Nodes the storage holds.
        capacity: usize,
    },
    /// The survey interval's end is not beyond its start.
    EmptyInterval,
    /// The survey interval reaches beyond the first or last prior point along `x_c`.
    IntervalOutsidePrior,
    /// A geodetic latitude lies beyond +/-90 degrees.
    LatitudeOutOfRange,
    /// A geodetic longitude lies beyond +/-180 degrees (longitudes are rejected, not wrapped).
    LongitudeOutOfRange,
    /// A point lies outside the domain where a map projection keeps its stated accuracy
    /// (more than [`TransverseMercator::MAX_EASTING_M`](crate::geodesy::TransverseMercator::MAX_EASTING_M)
    /// from the central meridian).
    OutsideProjection,
    /// A projection's scale factor lies outside the accepted range.
    ScaleOutOfRange,
    /// A route is too wide for one projection: its worst point scale error would exceed
    /// [`RouteProjection::MAX_SCALE_ERROR`](crate::geodesy::RouteProjection::MAX_SCALE_ERROR).
    /// Split it into sections, each with its own projection.
    RouteTooWide,
    /// The route turns straight back on itself at prior point `index`: an alter course of
    /// more than [`RouteFrame::MAX_TURN_RAD`](crate::RouteFrame::MAX_TURN_RAD) (179 degrees)
    /// leaves the route frame no bisector there. Spread the turn over two or more points.
    Reversal {
        /// Index of the prior point where the route turns back.
        index: usize,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite => f.write_str("a value is NaN or infinite"),
            Self::NegativeLength => f.write_str("a length is negative"),
            Self::TooFewPoints => f.write_str("the prior route has fewer than two points"),
            Self::CoincidentPoints => f.write_str("all prior route points coincide"),
            Self::DoublesBack { index } => write!(
                f,
                "prior point {index} does not advance along the cable frame's x_c axis \
                 (a curved route needs a route frame)"
            ),
            Self::TooFewNodes => f.write_str("at least two nodes are needed"),
            Self::CapacityExceeded {
                requested,
                capacity,
            } => write!(
                f,
                "{requested} nodes requested but the storage holds {capacity}"
            ),
            Self::EmptyInterval => f.write_str("the survey interval's end is not beyond its start"),
            Self::IntervalOutsidePrior => {
                f.write_str("the survey interval reaches beyond the prior route")
            }
            Self::LatitudeOutOfRange => f.write_str("a latitude lies beyond +/-90 degrees"),
            Self::LongitudeOutOfRange => f.write_str("a longitude lies beyond +/-180 degrees"),
            Self::OutsideProjection => {
                f.write_str("a point lies outside the projection's domain of stated accuracy")
            }
            Self::ScaleOutOfRange => f.write_str("a projection scale factor is out of range"),
            Self::RouteTooWide => {
                f.write_str("the route is too wide for one projection's scale error bound")
            }
            Self::Reversal { index } => write!(
                f,
                "the route turns back on itself at prior point {index} (more than 179 degrees)"
            ),
        }
    }
}

impl core::error::Error for Error {}
