//! Structured inputs shared by the fuzz targets.
//!
//! A plain `f64` from `arbitrary` is almost always a huge, tiny or NaN bit pattern, so nearly
//! every input would die at the first validation and the arithmetic behind it would never be
//! reached. [`Real`] mixes raw bit patterns (for the rejections) with values of physical size
//! (to get past them) and the edge values (zero, signed zero, NaN, infinities, extremes).

use arbitrary::Arbitrary;

/// Largest coordinate magnitude, m, for which the targets demand finite results: ten thousand
/// kilometres, beyond any survey on Earth. Above it the tests only demand "no panic", as a
/// sum of two coordinates near `f64::MAX` can overflow whatever the code does.
pub const PHYSICAL_M: f64 = 1e7;

/// A real number, as a fuzzer should produce one.
#[derive(Arbitrary, Debug, Clone, Copy)]
pub enum Real {
    /// Any `f64` bit pattern.
    Raw(f64),
    /// Fixed point with 1/16 resolution, in `[-2048, 2048)`: typical metres and radians.
    Small(i16),
    /// `mantissa * 10^(exponent mod 21 - 10)`: from 1e-10 to 1e10 in magnitude.
    Scaled(i16, u8),
    /// An edge value.
    Special(Special),
}

/// Edge values of `f64`.
#[derive(Arbitrary, Debug, Clone, Copy)]
pub enum Special {
    /// `0.0`.
    Zero,
    /// `-0.0`.
    NegZero,
    /// NaN.
    Nan,
    /// `+inf`.
    Inf,
    /// `-inf`.
    NegInf,
    /// `f64::MAX`.
    Max,
    /// `f64::MIN`.
    Min,
    /// The smallest positive normal `f64`.
    MinPositive,
    /// The smallest positive subnormal `f64`.
    Subnormal,
    /// `f64::EPSILON`.
    Epsilon,
    /// `1.0`.
    One,
    /// `-1.0`.
    MinusOne,
}

impl Real {
    /// The value as `f64`.
    #[must_use]
    pub fn get(self) -> f64 {
        match self {
            Self::Raw(x) => x,
            Self::Small(q) => f64::from(q) / 16.0,
            Self::Scaled(m, e) => f64::from(m) * 10f64.powi(i32::from(e % 21) - 10),
            Self::Special(s) => match s {
                Special::Zero => 0.0,
                Special::NegZero => -0.0,
                Special::Nan => f64::NAN,
                Special::Inf => f64::INFINITY,
                Special::NegInf => f64::NEG_INFINITY,
                Special::Max => f64::MAX,
                Special::Min => f64::MIN,
                Special::MinPositive => f64::MIN_POSITIVE,
                Special::Subnormal => f64::from_bits(1),
                Special::Epsilon => f64::EPSILON,
                Special::One => 1.0,
                Special::MinusOne => -1.0,
            },
        }
    }

    /// The value as `f32` (rounded; raw patterns are taken as `f32` bits, so that every `f32`,
    /// NaN payloads included, can occur).
    #[must_use]
    pub fn get_f32(self) -> f32 {
        match self {
            #[allow(clippy::cast_possible_truncation)]
            Self::Raw(x) => f32::from_bits(x.to_bits() as u32),
            #[allow(clippy::cast_possible_truncation)]
            other => other.get() as f32,
        }
    }
}

/// Whether `x` is finite and of physical size (see [`PHYSICAL_M`]).
#[must_use]
pub fn physical(x: f64) -> bool {
    x.is_finite() && x.abs() <= PHYSICAL_M
}

/// Bitwise equality of two `f64` slices (NaN-aware, sign-of-zero-aware): "left untouched".
#[must_use]
pub fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}
