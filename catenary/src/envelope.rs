//! The search envelope `sigma(d)`: how far from the estimated route the cable can be, at
//! along-route distance `d` from the nearest accepted observation.
//!
//! ```text
//! sigma(d) = clamp(y(x = d), sigma_min, sigma_max)
//! ```
//!
//! `y(x)` is the friction catenary's lateral displacement. It is tabulated once at
//! `x_k = k h` by the RK4 integrator, and `sigma(d)` interpolates the table linearly: one
//! multiplication, one index, one interpolation, so a lookup costs the same wherever `d`
//! falls. Beyond the table (the profile ended, or the table is full) the catenary bounds
//! nothing and the envelope is `sigma_max`.
//!
//! # Accuracy
//! Linear interpolation between exact nodes errs by at most `h^2 / 8 max |y''|` on each
//! interval. Along the profile `y'' = (dpsi/dx) / cos^2 psi = mu_n w / (T cos^3 psi)`;
//! `psi` and `T` both grow with `x`, so on `[x_k, x_(k+1)]`
//! `|y''| <= mu_n w / (T_k cos^3 psi_(k+1))`. [`Envelope::interpolation_error_bound_m`]
//! is the largest such bound over the intervals where the clamp is not saturated at both
//! ends (clamping is 1-Lipschitz and exact where both ends saturate). The nodes themselves
//! carry the integrator's error, within 1e-6 m of the closed form for the paper's cable at a
//! 0.1 m step (tested).
//!
//! The envelope is non-decreasing in `d`: `psi` stays in `[0, pi/2)`, so `y` grows with `x`,
//! linear interpolation of a non-decreasing table is non-decreasing, and `sigma_max` beyond
//! the table is no smaller than any clamped value.

use crate::closed_form::ProfileEnd;
use crate::error::{Error, Parameter};
use crate::integrator::ProfileIter;
use crate::params::CableParams;

/// The limits `[sigma_min, sigma_max]` of the envelope, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SigmaLimits {
    min_m: f64,
    max_m: f64,
}

impl SigmaLimits {
    /// The paper's field-trial limits: `sigma_min = 3 m` (navigation uncertainty),
    /// `sigma_max = 14.14 m` (the prior route's uncertainty).
    pub const PAPER_TRIAL: Self = Self {
        min_m: 3.0,
        max_m: 14.14,
    };

    /// Validated limits. `sigma_max` may be infinite (no cap); `sigma_min` may be zero.
    ///
    /// ```
    /// use cable_catenary::SigmaLimits;
    /// let limits = SigmaLimits::try_new(3.0, 14.14)?;
    /// assert_eq!(limits.clamp_m(1.0), 3.0);
    /// assert_eq!(limits.clamp_m(20.0), 14.14);
    /// # Ok::<(), cable_catenary::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN (or an infinite `sigma_min`), [`Error::Negative`] for
    /// a negative limit, [`Error::SigmaMinAboveMax`] when `sigma_min > sigma_max`.
    pub fn try_new(min_m: f64, max_m: f64) -> Result<Self, Error> {
        if !min_m.is_finite() {
            return Err(Error::NonFinite(Parameter::SigmaMin));
        }
        if max_m.is_nan() {
            return Err(Error::NonFinite(Parameter::SigmaMax));
        }
        if min_m < 0.0 {
            return Err(Error::Negative(Parameter::SigmaMin));
        }
        if max_m < 0.0 {
            return Err(Error::Negative(Parameter::SigmaMax));
        }
        if min_m > max_m {
            return Err(Error::SigmaMinAboveMax);
        }
        Ok(Self { min_m, max_m })
    }

    /// `sigma_min`, m.
    #[must_use]
    pub fn min_m(&self) -> f64 {
        self.min_m
    }

    /// `sigma_max`, m.
    #[must_use]
    pub fn max_m(&self) -> f64 {
        self.max_m
    }

    /// `clamp(y, sigma_min, sigma_max)`; NaN gives `sigma_max`, the cautious answer.
    #[must_use]
    pub fn clamp_m(&self, lateral_m: f64) -> f64 {
        if lateral_m.is_nan() {
            self.max_m
        } else {
            // Not `f64::clamp`, which asserts `min <= max`: that was checked at construction.
            // Nor `f64::max` / `f64::min`, library calls (`fmax`, `fmin`) on a target without
            // a double-precision FPU: their comparisons for operands that are not NaN, so the
            // same bits as `lateral_m.max(min).min(max)`.
            let above_min = if lateral_m < self.min_m {
                self.min_m
            } else {
                lateral_m
            };
            if above_min < self.max_m {
                above_min
            } else {
                self.max_m
            }
        }
    }
}

/// The search envelope: the catenary profile tabulated at `N` nodes, clamped to its limits.
///
/// Memory: `8 N` bytes of table plus a few scalars; the paper's cable needs about 1,290
/// nodes at a 0.1 m step, or 260 at 0.5 m, to reach the end of its profile (128.5 m).
#[derive(Clone, Debug)]
pub struct Envelope<const N: usize> {
    params: CableParams,
    limits: SigmaLimits,
    step_m: f64,
    len: usize,
    lateral_m: [f64; N],
    end: ProfileEnd,
    error_bound_m: f64,
}

impl<const N: usize> Envelope<N> {
    /// Integrates the profile of `params` with step `step_m` and tabulates up to `N` nodes.
    ///
    /// Time: `N` RK4 steps, once. Stack: the returned value (`8 N` bytes and change); to
    /// build a large table where it will live instead, [`Self::rebuild`] it in place.
    ///
    /// ```
    /// use cable_catenary::{CableParams, Envelope, SigmaLimits};
    /// let envelope =
    ///     Envelope::<2048>::try_new(CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.1)?;
    /// assert_eq!(envelope.sigma_m(0.0), 3.0);
    /// assert!((envelope.sigma_m(49.0) - 10.0).abs() < 0.5);
    /// assert_eq!(envelope.sigma_m(1e6), 14.14);
    /// # Ok::<(), cable_catenary::Error>(())
    /// ```
    ///
    /// # Errors
    /// Those of [`ProfileIter::try_new`] for the step.
    pub fn try_new(params: CableParams, limits: SigmaLimits, step_m: f64) -> Result<Self, Error> {
        let mut envelope = Self::empty();
        envelope.rebuild(params, limits, step_m)?;
        Ok(envelope)
    }

    /// An envelope with an empty table, for a `static` initialiser (then [`Self::rebuild`]
    /// it in place): `sigma_max` everywhere, of the paper trial's limits
    /// ([`SigmaLimits::PAPER_TRIAL`]), for the paper trial's cable.
    ///
    /// ```
    /// use cable_catenary::{CableParams, Envelope, SigmaLimits};
    /// static mut ENVELOPE: Envelope<2048> = Envelope::empty();
    /// let mut envelope = Envelope::<2048>::empty();
    /// assert_eq!((envelope.table().len(), envelope.sigma_m(0.0)), (0, 14.14));
    /// envelope.rebuild(CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.1)?;
    /// assert_eq!(envelope.sigma_m(0.0), 3.0);
    /// # Ok::<(), cable_catenary::Error>(())
    /// ```
    #[must_use]
    pub const fn empty() -> Self {
        const { assert!(N >= 2, "an envelope table needs at least two nodes") };
        Self {
            params: CableParams::PAPER_TRIAL,
            limits: SigmaLimits::PAPER_TRIAL,
            step_m: 1.0,
            len: 0,
            lateral_m: [0.0; N],
            end: ProfileEnd::Truncated,
            error_bound_m: 0.0,
        }
    }

    /// Whether a table of `N` nodes at `step_m` holds the profile of `params` until it
    /// reaches `limits.max_m` or ends (breaking load, right angle): if not, the envelope
    /// [`Self::try_new`] builds would be cut short and jump to `sigma_max` at its end. The
    /// same integration as the table's, with nothing stored: `N` RK4 steps at most, a few
    /// hundred bytes of stack.
    ///
    /// ```
    /// use cable_catenary::{CableParams, Envelope, SigmaLimits};
    /// let limits = SigmaLimits::PAPER_TRIAL;
    /// assert!(Envelope::<320>::table_holds(CableParams::PAPER_TRIAL, limits, 0.5)?);
    /// assert!(!Envelope::<4>::table_holds(CableParams::PAPER_TRIAL, limits, 0.5)?);
    /// # Ok::<(), cable_catenary::Error>(())
    /// ```
    ///
    /// # Errors
    /// Those of [`ProfileIter::try_new`] for the step.
    pub fn table_holds(
        params: CableParams,
        limits: SigmaLimits,
        step_m: f64,
    ) -> Result<bool, Error> {
        let mut profile = ProfileIter::try_new(params, step_m, f64::INFINITY)?;
        let mut nodes = 0;
        for node in profile.by_ref().take(N) {
            if node.y_m >= limits.max_m {
                return Ok(true);
            }
            nodes += 1;
        }
        Ok(nodes < N || profile.end().is_some())
    }

    /// Integrates the profile of `params` with step `step_m` into this envelope's own table,
    /// as [`Self::try_new`] does into a new one: no envelope is built on the stack.
    ///
    /// Time: `N` RK4 steps. Stack: the integrator's state, a few hundred bytes whatever `N`.
    ///
    /// # Errors
    /// Those of [`ProfileIter::try_new`] for the step, checked before anything is written:
    /// on error the envelope is exactly as it was.
    pub fn rebuild(
        &mut self,
        params: CableParams,
        limits: SigmaLimits,
        step_m: f64,
    ) -> Result<(), Error> {
        const { assert!(N >= 2, "an envelope table needs at least two nodes") };
        let mut profile = ProfileIter::try_new(params, step_m, f64::INFINITY)?;
        // Validated: from here on nothing fails.
        let mut len = 0;
        let mut error_bound_m: f64 = 0.0;
        let mut previous: Option<(f64, f64)> = None;
        for (slot, node) in self.lateral_m.iter_mut().zip(profile.by_ref()) {
            *slot = node.y_m;
            len += 1;
            if let Some((y0, t0)) = previous {
                let saturated = (y0 <= limits.min_m && node.y_m <= limits.min_m)
                    || (y0 >= limits.max_m && node.y_m >= limits.max_m);
                if !saturated {
                    let cos = libm::cos(node.psi_rad);
                    let curvature =
                        params.mu_normal() * params.wet_weight_n_per_m() / (t0 * cos * cos * cos);
                    error_bound_m = error_bound_m.max(step_m * step_m / 8.0 * curvature);
                }
            }
            previous = Some((node.y_m, node.tension_n));
        }
        // The rest of the table is never read (`table()` stops at `len`); zeroed anyway, so
        // that an envelope's contents depend only on its inputs.
        if let Some(rest) = self.lateral_m.get_mut(len..) {
            rest.fill(0.0);
        }
        self.params = params;
        self.limits = limits;
        self.step_m = step_m;
        self.len = len;
        self.end = profile.end().unwrap_or(ProfileEnd::Truncated);
        self.error_bound_m = error_bound_m;
        Ok(())
    }

    /// The envelope `sigma(d)` at along-route distance `distance_m` from the nearest
    /// accepted observation. The distance's sign is ignored (the envelope grows both ways);
    /// NaN gives `sigma_max`. O(1), no branches on the table's contents.
    #[must_use]
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn sigma_m(&self, distance_m: f64) -> f64 {
        self.limits.clamp_m(self.unclamped_lateral_m(distance_m))
    }

    /// The catenary's lateral displacement `y(x = |d|)`, linearly interpolated, or
    /// `sigma_max` beyond the table (and for NaN), unclamped below.
    #[must_use]
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn unclamped_lateral_m(&self, distance_m: f64) -> f64 {
        let position = libm::fabs(distance_m) / self.step_m;
        // `position` is finite and non-negative here, so the cast truncates towards zero;
        // huge values saturate at usize::MAX and fall off the table below.
        if !position.is_finite() {
            return self.limits.max_m;
        }
        let index = position as usize;
        let fraction = position - index as f64;
        match (
            self.table().get(index),
            self.table().get(index.saturating_add(1)),
        ) {
            (Some(a), Some(b)) => a + fraction * (b - a),
            (Some(a), None) if fraction == 0.0 => *a,
            _ => self.limits.max_m,
        }
    }

    /// The lateral shift the catenary allows over one route segment of length
    /// `spacing_m` whose nearer end is `distance_m` from the nearest observation:
    ///
    /// ```text
    /// a(d) = clamp(y(|d| + spacing) - y(|d|), MIN_ALLOWANCE_FRACTION * spacing, spacing)
    /// ```
    ///
    /// The route graph uses it as the standard deviation of a shape factor's lateral
    /// residual. Beyond the table it is `spacing` (the catenary constrains nothing there);
    /// the floor keeps the information finite at `d = 0`, where `y' = 0`. A non-positive or
    /// non-finite spacing gives the floor of a unit spacing; validate spacings at setup.
    #[must_use]
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn segment_allowance_m(&self, distance_m: f64, spacing_m: f64) -> f64 {
        let spacing = if spacing_m.is_finite() && spacing_m > 0.0 {
            spacing_m
        } else {
            1.0
        };
        let near = libm::fabs(distance_m);
        let far = near + spacing;
        let floor = MIN_ALLOWANCE_FRACTION * spacing;
        let inside_table = far / self.step_m < self.len.saturating_sub(1) as f64;
        if !inside_table {
            return spacing;
        }
        let shift = self.raw_lateral_m(far) - self.raw_lateral_m(near);
        if shift.is_nan() {
            spacing
        } else {
            shift.max(floor).min(spacing)
        }
    }

    /// The largest heading, relative to the route, that the cable can have anywhere while it
    /// stays inside the envelope's ceiling `sigma_max` and bends no tighter than its lay
    /// radius `R0 = T0 / (mu_n w)`, rad:
    ///
    /// ```text
    /// psi_max = min( sqrt(2 sigma_max / R0), 1 )
    /// ```
    ///
    /// A cable that turns from one side of the band towards the other at the tightest bend,
    /// `y'' = 1 / R0`, from `y = -sigma_max` with `y' = 0`, reaches `y' = sqrt(2 sigma_max /
    /// R0)` when it crosses the route (small angles); a cable that stays within `+/-sigma_max`
    /// cannot cross more steeply. The envelope's profile starts parallel to the route at the
    /// observation it grows from; this is how far from parallel the cable may be there. At
    /// most 1 (a slope of one: a whole spacing of lateral shift per spacing, the allowance
    /// beyond the table); infinite ceilings give 1. The trial cable (`R0` = 121.3 m,
    /// `sigma_max` = 14.14 m): 0.483 rad, 27.7 degrees.
    ///
    /// ```
    /// use cable_catenary::{CableParams, Envelope, SigmaLimits};
    /// let envelope =
    ///     Envelope::<2048>::try_new(CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.1)?;
    /// assert!((envelope.heading_allowance_rad() - 0.4829).abs() < 1e-4);
    /// # Ok::<(), cable_catenary::Error>(())
    /// ```
    #[must_use]
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn heading_allowance_rad(&self) -> f64 {
        let psi = libm::sqrt(2.0 * self.limits.max_m / self.params.initial_radius_m());
        if psi.is_nan() { 1.0 } else { psi.min(1.0) }
    }

    /// Linear interpolation of the table at `x_m >= 0` inside it; NaN outside.
    fn raw_lateral_m(&self, x_m: f64) -> f64 {
        let position = x_m / self.step_m;
        if !(position.is_finite() && position >= 0.0) {
            return f64::NAN;
        }
        let index = position as usize;
        let fraction = position - index as f64;
        match (self.table().get(index), self.table().get(index + 1)) {
            (Some(a), Some(b)) => a + fraction * (b - a),
            (Some(a), None) => *a,
            _ => f64::NAN,
        }
    }

    /// The smallest distance at which the envelope reaches `sigma_m`, found on the table
    /// by linear interpolation; `None` if it never does within the table.
    #[must_use]
    pub fn distance_to_reach_m(&self, sigma_m: f64) -> Option<f64> {
        let table = self.table();
        let mut previous: Option<(usize, f64)> = None;
        for (k, &y) in table.iter().enumerate() {
            let sigma = self.limits.clamp_m(y);
            if sigma >= sigma_m {
                return Some(match previous {
                    Some((j, sigma_prev)) if sigma > sigma_prev => {
                        (j as f64 + (sigma_m - sigma_prev) / (sigma - sigma_prev)) * self.step_m
                    }
                    _ => k as f64 * self.step_m,
                });
            }
            previous = Some((k, sigma));
        }
        None
    }

    /// The tabulated lateral displacements `y(k h)`.
    #[must_use]
    pub fn table(&self) -> &[f64] {
        self.lateral_m.get(..self.len).unwrap_or(&[])
    }

    /// The along-route distance the table covers, `(len - 1) h`, m.
    #[must_use]
    pub fn covered_m(&self) -> f64 {
        self.len.saturating_sub(1) as f64 * self.step_m
    }

    /// Why the table ends: the profile's end, or [`ProfileEnd::Truncated`] when `N` ran out.
    #[must_use]
    pub fn end(&self) -> ProfileEnd {
        self.end
    }

    /// The bound on the error of linear interpolation between nodes (see the module doc), m.
    #[must_use]
    pub fn interpolation_error_bound_m(&self) -> f64 {
        self.error_bound_m
    }

    /// The limits the envelope is clamped to.
    #[must_use]
    pub fn limits(&self) -> SigmaLimits {
        self.limits
    }

    /// The cable the profile was integrated for.
    #[must_use]
    pub fn params(&self) -> &CableParams {
        &self.params
    }

    /// The table's step along `x`, m.
    #[must_use]
    pub fn step_m(&self) -> f64 {
        self.step_m
    }
}

/// The smallest lateral allowance of a route segment, as a fraction of its length: it keeps
/// shape-factor information finite next to an observation, where the catenary's slope is 0.
pub const MIN_ALLOWANCE_FRACTION: f64 = 1e-4;
