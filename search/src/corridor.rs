//! The corridor abstraction: an estimated route `centre(x_c)` and the half width
//! `sigma(x_c)` of the envelope about it, over a finite along range.
//!
//! The zig-zag planner and the return-to-route logic only ever ask "where is the route,
//! and how wide is the envelope, at this `x_c`?", so they take any [`Corridor`]. The
//! tracker implements it over the cable-graph route map (`lateral_m` and `sigma_m`); this
//! file also has two small implementations, a straight uniform corridor and a sampled one
//! over caller-provided slices, for tests, benchmarks and simple missions.

use cable_frame::CablePoint;

use crate::clamp::{max_f64, min_f64};
use crate::error::Error;

/// An estimated route and the search envelope about it, in the cable frame.
///
/// Contract (the planners check it and return [`Error::InvalidCorridor`] when it is
/// broken, rather than trusting it):
/// - `along_range()` is `(first, last)` with both finite and `first < last`;
/// - `centre_m(x)` is `Some(finite)` for every `x` in that closed range, `None` outside;
/// - `half_width_m(x)` is finite and `>= 0` in the range.
pub trait Corridor {
    /// The estimated route's lateral offset `y_c` at `x_c = along_m`, m; `None` outside
    /// the along range.
    fn centre_m(&self, along_m: f64) -> Option<f64>;
    /// The envelope half width `sigma(x_c)`, m.
    fn half_width_m(&self, along_m: f64) -> f64;
    /// The first and last `x_c` of the corridor, m.
    fn along_range(&self) -> (f64, f64);

    /// `(centre_m(x), half_width_m(x))` at `x_c = along_m`, m, `None` outside the along
    /// range: what the planners ask of a corridor at every point they probe. A corridor
    /// whose centre and half width share work (the tracker's local corridor intersects two
    /// bands for both) answers both at once; the result is the same as the two calls'.
    fn centre_and_half_width_m(&self, along_m: f64) -> Option<(f64, f64)> {
        Some((self.centre_m(along_m)?, self.half_width_m(along_m)))
    }

    /// The route's angle `theta` relative to `+x_c` at `x_c = along_m`, rad, in
    /// `(-pi/2, pi/2)`: a central difference of the centre over `baseline_m`, one-sided
    /// near the ends of the range,
    ///
    /// ```text
    /// x_lo = max(x - b/2, first),  x_hi = min(x + b/2, last)
    /// theta = atan((centre(x_hi) - centre(x_lo)) / (x_hi - x_lo))
    /// ```
    ///
    /// `None` when `x_hi <= x_lo` (outside the range, NaN, a baseline that is not
    /// positive), when the centre is missing at either end, or when the slope is not finite.
    ///
    /// ```
    /// use cable_frame::CablePoint;
    /// use cable_search::{Corridor, SampledCorridor};
    /// let nodes = [CablePoint::new(0.0, 0.0), CablePoint::new(10.0, 10.0)];
    /// let c = SampledCorridor::try_new(&nodes, &[3.0, 3.0])?;
    /// let theta = c.tangent_rad(5.0, 2.0).ok_or(cable_search::Error::InvalidCorridor)?;
    /// assert!((theta - core::f64::consts::FRAC_PI_4).abs() < 1e-12);
    /// assert_eq!(c.tangent_rad(11.0, 2.0), None);
    /// # Ok::<(), cable_search::Error>(())
    /// ```
    fn tangent_rad(&self, along_m: f64, baseline_m: f64) -> Option<f64> {
        tangent_slope(self, along_m, baseline_m).map(libm::atan)
    }
}

/// The slope `(centre(x_hi) - centre(x_lo)) / (x_hi - x_lo)` of [`Corridor::tangent_rad`]
/// (dimensionless), before its `atan`; `None` where that is.
pub(crate) fn tangent_slope<C: Corridor + ?Sized>(
    corridor: &C,
    along_m: f64,
    baseline_m: f64,
) -> Option<f64> {
    let (first, last) = corridor.along_range();
    let half = 0.5 * baseline_m;
    let lo = max_f64(along_m - half, first);
    let hi = min_f64(along_m + half, last);
    if hi.is_nan() || lo.is_nan() || hi <= lo {
        return None;
    }
    let slope = (corridor.centre_m(hi)? - corridor.centre_m(lo)?) / (hi - lo);
    slope.is_finite().then_some(slope)
}

/// A straight corridor: constant centre `y_c` and constant half width over an along range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UniformCorridor {
    start_m: f64,
    end_m: f64,
    centre_m: f64,
    half_width_m: f64,
}

impl UniformCorridor {
    /// The corridor `[start_m, end_m] x [centre_m - half_width_m, centre_m + half_width_m]`.
    ///
    /// ```
    /// use cable_search::{Corridor, UniformCorridor};
    /// let c = UniformCorridor::try_new(0.0, 120.0, 7.5, 14.14)?;
    /// assert_eq!(c.centre_m(60.0), Some(7.5));
    /// assert_eq!(c.centre_m(121.0), None);
    /// # Ok::<(), cable_search::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN / infinity, [`Error::InvalidCorridor`] unless
    /// `start_m < end_m` and `half_width_m >= 0`.
    pub fn try_new(
        start_m: f64,
        end_m: f64,
        centre_m: f64,
        half_width_m: f64,
    ) -> Result<Self, Error> {
        if !(start_m.is_finite()
            && end_m.is_finite()
            && centre_m.is_finite()
            && half_width_m.is_finite())
        {
            return Err(Error::NonFinite);
        }
        if start_m >= end_m || half_width_m < 0.0 {
            return Err(Error::InvalidCorridor);
        }
        Ok(Self {
            start_m,
            end_m,
            centre_m,
            half_width_m,
        })
    }
}

impl Corridor for UniformCorridor {
    fn centre_m(&self, along_m: f64) -> Option<f64> {
        (along_m >= self.start_m && along_m <= self.end_m).then_some(self.centre_m)
    }

    fn half_width_m(&self, _along_m: f64) -> f64 {
        self.half_width_m
    }

    fn along_range(&self) -> (f64, f64) {
        (self.start_m, self.end_m)
    }
}

/// A corridor sampled at nodes: the centre and the half width are interpolated linearly
/// between nodes (strictly increasing `x_c`), and the half width is held at the end
/// values outside the range. Lookup is a binary search, O(log n).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampledCorridor<'a> {
    nodes: &'a [CablePoint],
    half_widths_m: &'a [f64],
}

impl<'a> SampledCorridor<'a> {
    /// A corridor over `nodes` (centre points) with the half width `half_widths_m[i]` at
    /// node `i`.
    ///
    /// ```
    /// use cable_frame::CablePoint;
    /// use cable_search::{Corridor, SampledCorridor};
    /// let nodes = [CablePoint::new(0.0, 0.0), CablePoint::new(10.0, 2.0)];
    /// let sigma = [3.0, 5.0];
    /// let c = SampledCorridor::try_new(&nodes, &sigma)?;
    /// assert_eq!(c.centre_m(5.0), Some(1.0));
    /// assert_eq!(c.half_width_m(5.0), 4.0);
    /// # Ok::<(), cable_search::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN / infinite value, [`Error::InvalidCorridor`] for
    /// fewer than two nodes, mismatched lengths, `x_c` not strictly increasing or a
    /// negative half width.
    pub fn try_new(nodes: &'a [CablePoint], half_widths_m: &'a [f64]) -> Result<Self, Error> {
        if nodes.len() < 2 || nodes.len() != half_widths_m.len() {
            return Err(Error::InvalidCorridor);
        }
        if !nodes.iter().all(CablePoint::is_finite) || !half_widths_m.iter().all(|w| w.is_finite())
        {
            return Err(Error::NonFinite);
        }
        if half_widths_m.iter().any(|w| *w < 0.0) {
            return Err(Error::InvalidCorridor);
        }
        if nodes.windows(2).any(|w| match w {
            [a, b] => b.along_m <= a.along_m,
            _ => true,
        }) {
            return Err(Error::InvalidCorridor);
        }
        Ok(Self {
            nodes,
            half_widths_m,
        })
    }

    /// The nodes.
    #[must_use]
    pub fn nodes(&self) -> &'a [CablePoint] {
        self.nodes
    }

    /// Index `i` of the segment `[node i, node i+1]` holding `along_m`, and the fraction
    /// along it, for `along_m` inside the range.
    fn locate(&self, along_m: f64) -> Option<(usize, f64)> {
        let (first, last) = self.along_range();
        if !(along_m >= first && along_m <= last) {
            return None;
        }
        // First node strictly beyond along_m; the segment starts one before it.
        let upper = self.nodes.partition_point(|p| p.along_m <= along_m);
        let i = upper
            .saturating_sub(1)
            .min(self.nodes.len().saturating_sub(2));
        let a = self.nodes.get(i)?;
        let b = self.nodes.get(i + 1)?;
        let t = ((along_m - a.along_m) / (b.along_m - a.along_m)).clamp(0.0, 1.0);
        Some((i, t))
    }
}

fn lerp(a: f64, b: f64, t: f64) -> f64 {
    a + (b - a) * t
}

impl Corridor for SampledCorridor<'_> {
    fn centre_m(&self, along_m: f64) -> Option<f64> {
        let (i, t) = self.locate(along_m)?;
        let a = self.nodes.get(i)?;
        let b = self.nodes.get(i + 1)?;
        Some(lerp(a.normal_m, b.normal_m, t))
    }

    fn half_width_m(&self, along_m: f64) -> f64 {
        let first = self.half_widths_m.first().copied().unwrap_or(0.0);
        let last = self.half_widths_m.last().copied().unwrap_or(0.0);
        let (lo, hi) = self.along_range();
        if along_m.is_nan() || along_m <= lo {
            return first;
        }
        if along_m >= hi {
            return last;
        }
        match self.locate(along_m) {
            Some((i, t)) => match (self.half_widths_m.get(i), self.half_widths_m.get(i + 1)) {
                (Some(a), Some(b)) => lerp(*a, *b, t),
                _ => last,
            },
            None => last,
        }
    }

    fn along_range(&self) -> (f64, f64) {
        let first = self.nodes.first().map_or(0.0, |p| p.along_m);
        let last = self.nodes.last().map_or(0.0, |p| p.along_m);
        (first, last)
    }
}

/// The checked view of a corridor at one `x_c`: `(centre, sigma)`.
///
/// # Errors
/// [`Error::OutsideCorridor`] when the centre is `None`, [`Error::InvalidCorridor`] when
/// the corridor breaks its contract (non-finite centre, negative or non-finite half width).
pub(crate) fn sample(corridor: &impl Corridor, along_m: f64) -> Result<(f64, f64), Error> {
    let (centre, sigma) = corridor
        .centre_and_half_width_m(along_m)
        .ok_or(Error::OutsideCorridor)?;
    if !centre.is_finite() || !sigma.is_finite() || sigma < 0.0 {
        return Err(Error::InvalidCorridor);
    }
    Ok((centre, sigma))
}

/// The checked along range.
///
/// # Errors
/// [`Error::InvalidCorridor`] unless both ends are finite and `first < last`.
pub(crate) fn checked_range(corridor: &impl Corridor) -> Result<(f64, f64), Error> {
    let (first, last) = corridor.along_range();
    if first.is_finite() && last.is_finite() && first < last {
        Ok((first, last))
    } else {
        Err(Error::InvalidCorridor)
    }
}
