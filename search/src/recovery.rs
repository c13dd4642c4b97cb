//! Return to route: when the vehicle has strayed beyond the envelope (e.g. after following
//! a false detection), it heads straight back, normal to the estimated route.
//!
//! With `offset = y_v - centre(x_v)` the lateral distance from the estimated route:
//!
//! ```text
//! enter return  when |offset| > sigma(x_v) + threshold      (threshold 10 m by default)
//! leave return  when |offset| <= sigma(x_v)                 (back inside the envelope)
//! ```
//!
//! The gap between the two is the hysteresis: a vehicle hovering near the line
//! `sigma + threshold` does not flap between search and return, and once returning it
//! keeps going until it is back where the zig-zag can start a leg inside.
//!
//! The heading is normal to the route's *local* direction, not simply along `-y_c`: the
//! route angle relative to `x_c` is taken from a central difference of the centre over a
//! baseline `b` (2 m by default, one-sided near the ends of the range),
//!
//! ```text
//! theta = atan((centre(x_v + b/2) - centre(x_v - b/2)) / b),      n = (-sin theta, cos theta)
//! heading = atan2(-sign(offset) cos theta, sign(offset) sin theta)   (the direction -sign(offset) n)
//! ```
//!
//! where `n` is the unit normal pointing to the route's `+y_c` side; for a route parallel
//! to `x_c` (`theta = 0`) this is `-sign(offset) pi/2`, straight along `-+y_c`. The
//! command's target is the foot of the normal on the route's local tangent line,
//! `(x_v, y_v) - offset cos(theta) n`.

use cable_frame::CablePoint;

use crate::corridor::{Corridor, checked_range, sample};
use crate::error::Error;

/// Validated return-to-route parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReturnConfig {
    threshold_m: f64,
    tangent_baseline_m: f64,
}

impl ReturnConfig {
    /// The paper's threshold, 10 m beyond the envelope.
    pub const PAPER_THRESHOLD_M: f64 = 10.0;
    /// Default baseline of the route-direction estimate, m.
    pub const DEFAULT_TANGENT_BASELINE_M: f64 = 2.0;

    /// The paper's setting: threshold 10 m, baseline 2 m.
    ///
    /// ```
    /// use cable_search::ReturnConfig;
    /// assert_eq!(ReturnConfig::paper_trial().threshold_m(), 10.0);
    /// ```
    #[must_use]
    pub const fn paper_trial() -> Self {
        Self {
            threshold_m: Self::PAPER_THRESHOLD_M,
            tangent_baseline_m: Self::DEFAULT_TANGENT_BASELINE_M,
        }
    }

    /// The configuration of a threshold and a tangent baseline already checked as
    /// [`Self::try_new`] and [`Self::with_tangent_baseline_m`] check them (a tracker
    /// configuration keeps them in its settings).
    pub(crate) const fn checked(threshold_m: f64, tangent_baseline_m: f64) -> Self {
        Self {
            threshold_m,
            tangent_baseline_m,
        }
    }

    /// Return when more than `threshold_m` beyond the envelope (`0` returns as soon as the
    /// vehicle leaves it).
    ///
    /// ```
    /// use cable_search::ReturnConfig;
    /// let c = ReturnConfig::try_new(5.0)?.with_tangent_baseline_m(1.2)?;
    /// assert_eq!(c.tangent_baseline_m(), 1.2);
    /// assert!(ReturnConfig::try_new(-1.0).is_err());
    /// # Ok::<(), cable_search::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::InvalidThreshold`] for a negative threshold.
    pub fn try_new(threshold_m: f64) -> Result<Self, Error> {
        if !threshold_m.is_finite() {
            return Err(Error::NonFinite);
        }
        if threshold_m < 0.0 {
            return Err(Error::InvalidThreshold);
        }
        Ok(Self {
            threshold_m,
            tangent_baseline_m: Self::DEFAULT_TANGENT_BASELINE_M,
        })
    }

    /// The same with a route-direction baseline of `baseline_m`.
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::InvalidThreshold`] unless `baseline_m > 0`.
    pub fn with_tangent_baseline_m(self, baseline_m: f64) -> Result<Self, Error> {
        if !baseline_m.is_finite() {
            return Err(Error::NonFinite);
        }
        if baseline_m <= 0.0 {
            return Err(Error::InvalidThreshold);
        }
        Ok(Self {
            tangent_baseline_m: baseline_m,
            ..self
        })
    }

    /// The threshold beyond the envelope, m.
    #[must_use]
    pub const fn threshold_m(&self) -> f64 {
        self.threshold_m
    }

    /// The route-direction baseline `b`, m.
    #[must_use]
    pub const fn tangent_baseline_m(&self) -> f64 {
        self.tangent_baseline_m
    }
}

/// The command while returning.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReturnCommand {
    /// Desired heading relative to `x_c`, rad, normal to the route, towards it.
    pub heading_rad: f64,
    /// `y_v - centre(x_v)`, m.
    pub offset_m: f64,
    /// `|offset| - sigma(x_v)`: how far outside the envelope the vehicle still is, m.
    pub excess_m: f64,
    /// The local route angle `theta` relative to `x_c`, rad.
    pub route_angle_rad: f64,
    /// Foot of the normal on the route's local tangent line.
    pub target: CablePoint,
}

/// The return-to-route logic with its hysteresis state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReturnToRoute {
    config: ReturnConfig,
    active: bool,
}

impl ReturnToRoute {
    /// Inactive return-to-route logic.
    ///
    /// ```
    /// use cable_frame::CablePoint;
    /// use cable_search::{ReturnConfig, ReturnToRoute, UniformCorridor};
    /// let corridor = UniformCorridor::try_new(0.0, 100.0, 0.0, 5.0)?;
    /// let mut ret = ReturnToRoute::new(ReturnConfig::paper_trial());
    /// assert!(ret.update(&corridor, CablePoint::new(50.0, 14.0))?.is_none()); // 9 m out
    /// let cmd = ret.update(&corridor, CablePoint::new(50.0, 16.0))?; // 11 m out
    /// let cmd = cmd.ok_or(cable_search::Error::InvalidCorridor)?;
    /// assert!((cmd.heading_rad + core::f64::consts::FRAC_PI_2).abs() < 1e-12); // along -y_c
    /// # Ok::<(), cable_search::Error>(())
    /// ```
    #[must_use]
    pub const fn new(config: ReturnConfig) -> Self {
        Self {
            config,
            active: false,
        }
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &ReturnConfig {
        &self.config
    }

    /// True while returning.
    #[must_use]
    pub fn is_active(&self) -> bool {
        self.active
    }

    /// Leaves return mode.
    pub fn reset(&mut self) {
        self.active = false;
    }

    /// Updates the hysteresis with the vehicle's position and returns the command while
    /// returning, `None` otherwise.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN / infinite position, [`Error::OutsideCorridor`] when
    /// `vehicle.along_m` lies outside the corridor's range, [`Error::InvalidCorridor`] when
    /// the corridor breaks its contract. The state is unchanged on error.
    pub fn update(
        &mut self,
        corridor: &impl Corridor,
        vehicle: CablePoint,
    ) -> Result<Option<ReturnCommand>, Error> {
        if !vehicle.is_finite() {
            return Err(Error::NonFinite);
        }
        checked_range(corridor)?;
        let (centre, sigma) = sample(corridor, vehicle.along_m)?;
        let offset = vehicle.normal_m - centre;
        let distance = libm::fabs(offset);
        let active = if self.active {
            distance > sigma
        } else {
            distance > sigma + self.config.threshold_m
        };
        if !active {
            self.active = false;
            return Ok(None);
        }
        // Defined: the range is non-empty, the vehicle lies inside it and the baseline is
        // positive; only a corridor that breaks its contract fails here.
        let theta = corridor
            .tangent_rad(vehicle.along_m, self.config.tangent_baseline_m)
            .ok_or(Error::InvalidCorridor)?;
        let (sin_t, cos_t) = (libm::sin(theta), libm::cos(theta));
        let sign = if offset > 0.0 { 1.0 } else { -1.0 };
        let heading_rad = libm::atan2(-sign * cos_t, sign * sin_t);
        let along = offset * cos_t;
        let target = CablePoint::new(
            vehicle.along_m + along * sin_t,
            vehicle.normal_m - along * cos_t,
        );
        self.active = true;
        Ok(Some(ReturnCommand {
            heading_rad,
            offset_m: offset,
            excess_m: distance - sigma,
            route_angle_rad: theta,
            target,
        }))
    }
}
