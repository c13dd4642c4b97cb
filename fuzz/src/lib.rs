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

/// Route-map invariants and state comparison, shared by the route-map and tracker targets.
pub mod route {
    use cable_graph::RouteMap;

    /// The invariants after a successful operation. `marginals`: what the last solve reported.
    pub fn check<const N: usize>(map: &RouteMap<'_, N>, marginals: Option<bool>) {
        let limits = map.envelope().limits();
        let mut count = 0;
        for node in map.nodes() {
            count += 1;
            assert!(
                node.prior.is_finite() && node.estimate.is_finite(),
                "node {node:?}"
            );
            assert!(
                node.sigma_m >= limits.min_m() && node.sigma_m <= limits.max_m(),
                "node envelope {node:?} outside [{}, {}]",
                limits.min_m(),
                limits.max_m()
            );
            assert!(node.marginal_std_m > 0.0, "marginal std {node:?}");
            if marginals == Some(true) {
                assert!(node.marginal_std_m.is_finite(), "marginal std {node:?}");
            }
        }
        assert_eq!(count, map.len());
        let interval = map.interval();
        for x in [
            interval.start_m(),
            interval.end_m(),
            0.5 * (interval.start_m() + interval.end_m()),
        ] {
            let y = map.lateral_m(x);
            assert!(y.is_some_and(f64::is_finite), "lateral_m({x}) = {y:?}");
            let sigma = map.sigma_m(x);
            assert!(sigma >= limits.min_m() && sigma <= limits.max_m());
        }
        assert_eq!(map.lateral_m(f64::NAN), None);
        assert_eq!(map.sigma_m(f64::NAN).to_bits(), limits.max_m().to_bits());
        assert!(map.observations().count() == map.accepted_count());
        assert!(
            map.observations()
                .all(|(p, t)| p.is_finite() && t.is_finite())
        );
    }

    /// Everything observable about the map through its API, as bits, so that NaN and -0.0
    /// compare exactly (cheap: no formatting).
    pub fn fingerprint<const N: usize>(map: &RouteMap<'_, N>) -> Vec<u64> {
        let mut bits = Vec::new();
        for node in map.nodes() {
            bits.extend(
                [
                    node.prior.along_m,
                    node.prior.normal_m,
                    node.estimate.along_m,
                    node.estimate.normal_m,
                    node.sigma_m,
                    node.marginal_std_m,
                ]
                .map(f64::to_bits),
            );
        }
        for (p, t) in map.observations() {
            bits.extend([p.along_m, p.normal_m, t].map(f64::to_bits));
        }
        let (run_len, accepted) = map.current_run();
        bits.extend([
            map.accepted_count() as u64,
            run_len as u64,
            u64::from(accepted),
        ]);
        let interval = map.interval();
        bits.extend([interval.start_m(), interval.end_m(), map.spacing_m()].map(f64::to_bits));
        let probes = 16;
        for k in 0..=probes {
            let x = interval.start_m() + interval.length_m() * f64::from(k) / f64::from(probes);
            bits.push(map.sigma_m(x).to_bits());
            bits.push(map.lateral_m(x).map_or(u64::MAX, f64::to_bits));
        }
        bits
    }

    /// The whole internal state, storage and solver scratch included, as Debug shows it
    /// (shortest round-trip decimals, so every f64 but NaN payloads is exact). Costly (every
    /// table entry formatted): the targets compare it once per input, between the map and a
    /// twin that saw only the operations the map accepted, not once per operation.
    pub fn state<T: core::fmt::Debug>(value: &T) -> String {
        format!("{value:?}")
    }
}
