//! The one error type of this crate.

use core::fmt;

/// A named cable or envelope parameter, for error messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum Parameter {
    /// Immersed (wet) weight per metre, N/m.
    WetWeight,
    /// Normal (lateral) seabed friction coefficient.
    MuNormal,
    /// Axial seabed friction coefficient.
    MuAxial,
    /// Lay tension `T0`, N.
    LayTension,
    /// Minimum breaking load `T_MBL`, N.
    MinimumBreakingLoad,
    /// Integration step along `x`, m.
    Step,
    /// Largest along-route distance to integrate to, m.
    MaxX,
    /// Lower envelope limit `sigma_min`, m.
    SigmaMin,
    /// Upper envelope limit `sigma_max`, m.
    SigmaMax,
    /// Node spacing of a route segment, m.
    Spacing,
}

impl fmt::Display for Parameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::WetWeight => "wet weight",
            Self::MuNormal => "normal friction coefficient",
            Self::MuAxial => "axial friction coefficient",
            Self::LayTension => "lay tension",
            Self::MinimumBreakingLoad => "minimum breaking load",
            Self::Step => "integration step",
            Self::MaxX => "maximum along-route distance",
            Self::SigmaMin => "sigma_min",
            Self::SigmaMax => "sigma_max",
            Self::Spacing => "node spacing",
        })
    }
}

/// Why cable parameters or an envelope request were rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum Error {
    /// The parameter is NaN (or infinite where only a finite value makes sense).
    NonFinite(Parameter),
    /// The parameter must be greater than zero.
    NotPositive(Parameter),
    /// The parameter must not be negative.
    Negative(Parameter),
    /// The lay tension is not below the minimum breaking load.
    LayTensionAtOrAboveMbl,
    /// `sigma_min > sigma_max`.
    SigmaMinAboveMax,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite(p) => write!(f, "{p} is not finite"),
            Self::NotPositive(p) => write!(f, "{p} must be greater than zero"),
            Self::Negative(p) => write!(f, "{p} must not be negative"),
            Self::LayTensionAtOrAboveMbl => {
                f.write_str("lay tension must be below the minimum breaking load")
            }
            Self::SigmaMinAboveMax => f.write_str("sigma_min is greater than sigma_max"),
        }
    }
}

impl core::error::Error for Error {}
