//! Resampling of the prior route into nodes evenly spaced along `x_c`.
//!
//! Node `i` of `n` over the survey interval `[a, b]` sits at
//!
//! ```text
//! x_c,i = a + i (b - a) / (n - 1),      i = 0 .. n-1
//! y_c,i = y_k + (x_c,i - x_k) (y_{k+1} - y_k) / (x_{k+1} - x_k)
//! ```
//!
//! where `k` is the prior segment that contains `x_c,i`. Prior points are visited once, in
//! order, so resampling takes O(m + n) time for m prior points and n nodes, and writes only
//! into the caller's storage.

use nalgebra::Point2;

use crate::error::Error;
use crate::frame::{CableFrame, CablePoint};

/// The planned survey interval along `x_c`, in metres: `start_m < end_m`, both finite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurveyInterval {
    start_m: f64,
    end_m: f64,
}

impl SurveyInterval {
    /// The interval `[start_m, end_m]` along `x_c`.
    ///
    /// ```
    /// use cable_frame::SurveyInterval;
    /// let i = SurveyInterval::try_new(-60.0, 60.0)?;
    /// assert_eq!(i.length_m(), 120.0);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinite bounds, [`Error::EmptyInterval`] unless
    /// `start_m < end_m`.
    pub const fn try_new(start_m: f64, end_m: f64) -> Result<Self, Error> {
        if !(start_m.is_finite() && end_m.is_finite()) {
            return Err(Error::NonFinite);
        }
        if end_m <= start_m || !(end_m - start_m).is_finite() {
            return Err(Error::EmptyInterval);
        }
        Ok(Self { start_m, end_m })
    }

    /// First `x_c` of the interval.
    #[must_use]
    pub fn start_m(&self) -> f64 {
        self.start_m
    }

    /// Last `x_c` of the interval.
    #[must_use]
    pub fn end_m(&self) -> f64 {
        self.end_m
    }

    /// `end - start`.
    #[must_use]
    pub fn length_m(&self) -> f64 {
        self.end_m - self.start_m
    }

    /// Node spacing when the interval holds `n >= 2` evenly spaced nodes.
    #[must_use]
    pub fn spacing_m(&self, n: usize) -> f64 {
        self.length_m() / (n.max(2) - 1) as f64
    }
}

impl CableFrame {
    /// The interval from the first to the last prior point along `x_c`.
    ///
    /// # Errors
    /// Those of [`CableFrame::check_advances`], and [`Error::TooFewPoints`].
    pub fn prior_interval(&self, prior: &[Point2<f64>]) -> Result<SurveyInterval, Error> {
        self.check_advances(prior)?;
        match (prior.first(), prior.last()) {
            (Some(first), Some(last)) if prior.len() >= 2 => SurveyInterval::try_new(
                self.world_to_cable(first).along_m,
                self.world_to_cable(last).along_m,
            ),
            _ => Err(Error::TooFewPoints),
        }
    }

    /// Resamples `prior` into `n` nodes evenly spaced along `x_c` over `interval`, written
    /// to the first `n` entries of `out`; returns that filled part of `out`.
    ///
    /// ```
    /// use cable_frame::{CableFrame, CablePoint};
    /// use nalgebra::Point2;
    /// let prior = [Point2::new(0.0, 0.0), Point2::new(10.0, 1.0), Point2::new(20.0, 0.0)];
    /// let frame = CableFrame::fit(&prior)?;
    /// let interval = frame.prior_interval(&prior)?;
    /// let mut storage = [CablePoint::default(); 8];
    /// let nodes = frame.resample_into(&prior, interval, 5, &mut storage)?;
    /// assert_eq!(nodes.len(), 5);
    /// assert!((nodes[1].along_m - nodes[0].along_m - 5.0).abs() < 1e-9);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::TooFewNodes`] for `n < 2`, [`Error::CapacityExceeded`] for `n > out.len()`,
    /// [`Error::IntervalOutsidePrior`] when the interval is not within the prior's span
    /// along `x_c`, and those of [`CableFrame::check_advances`]. On error `out` is untouched.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn resample_into<'a>(
        &self,
        prior: &[Point2<f64>],
        interval: SurveyInterval,
        n: usize,
        out: &'a mut [CablePoint],
    ) -> Result<&'a mut [CablePoint], Error> {
        if n < 2 {
            return Err(Error::TooFewNodes);
        }
        if n > out.len() {
            return Err(Error::CapacityExceeded {
                requested: n,
                capacity: out.len(),
            });
        }
        let span = self.prior_interval(prior)?;
        if interval.start_m() < span.start_m() || interval.end_m() > span.end_m() {
            return Err(Error::IntervalOutsidePrior);
        }
        let spacing = interval.spacing_m(n);
        let nodes = out.get_mut(..n).ok_or(Error::CapacityExceeded {
            requested: n,
            capacity: 0,
        })?;
        let mut points = prior.iter().map(|p| self.world_to_cable(p));
        let (Some(mut a), Some(mut b)) = (points.next(), points.next()) else {
            return Err(Error::TooFewPoints);
        };
        for (i, node) in nodes.iter_mut().enumerate() {
            // The last node is exactly the interval's end; the others are capped by it, since
            // `start + i spacing` can round past the end for a large start and a short
            // interval (found by fuzzing).
            let along = if i + 1 == n {
                interval.end_m()
            } else {
                (interval.start_m() + i as f64 * spacing).min(interval.end_m())
            };
            while along > b.along_m {
                match points.next() {
                    Some(next) => (a, b) = (b, next),
                    None => break,
                }
            }
            let t = ((along - a.along_m) / (b.along_m - a.along_m)).clamp(0.0, 1.0);
            *node = CablePoint::new(along, a.normal_m + t * (b.normal_m - a.normal_m));
        }
        Ok(nodes)
    }

    /// Resamples `prior` into `n` nodes held in a fixed-capacity `heapless::Vec`.
    ///
    /// ```
    /// use cable_frame::CableFrame;
    /// use nalgebra::Point2;
    /// let prior = [Point2::new(0.0, 0.0), Point2::new(0.0, 120.0)];
    /// let frame = CableFrame::fit(&prior)?;
    /// let nodes = frame.resample::<100>(&prior, frame.prior_interval(&prior)?, 100)?;
    /// assert_eq!(nodes.len(), 100);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`CableFrame::resample_into`] with the capacity `N`.
    pub fn resample<const N: usize>(
        &self,
        prior: &[Point2<f64>],
        interval: SurveyInterval,
        n: usize,
    ) -> Result<heapless::Vec<CablePoint, N>, Error> {
        let mut nodes = heapless::Vec::new();
        nodes
            .resize_default(n.min(N))
            .map_err(|_| Error::CapacityExceeded {
                requested: n,
                capacity: N,
            })?;
        if n > N {
            return Err(Error::CapacityExceeded {
                requested: n,
                capacity: N,
            });
        }
        self.resample_into(prior, interval, n, &mut nodes)?;
        Ok(nodes)
    }
}
