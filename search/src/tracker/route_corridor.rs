//! The route map as a [`Corridor`]: the estimated route and its catenary envelope, over the
//! planned survey interval.

use cable_graph::{RouteMap, RouteStorage, RouteStore};

use crate::Corridor;
use crate::clamp::{max_f64, min_f64};

/// The estimated route `centre(x_c) = route.lateral_m(x_c)` and the envelope
/// `half_width(x_c) = route.sigma_m(x_c)`, restricted to `[first, last]` (the survey
/// interval, which lies within the route).
#[derive(Clone, Copy, Debug)]
pub struct RouteCorridor<'m, 'a, const E: usize, S = RouteStorage<'a>> {
    route: &'m RouteMap<'a, E, S>,
    first_m: f64,
    last_m: f64,
    /// The largest half width, metres (infinite unless capped).
    cap_m: f64,
    /// The least half width before the cap, metres (0 unless raised).
    floor_m: f64,
}

impl<'m, 'a, const E: usize, S: RouteStore> RouteCorridor<'m, 'a, E, S> {
    /// The corridor of `route` over `[first_m, last_m]` (clipped to the route's nodes).
    ///
    /// ```
    /// use cable_frame::CablePoint;
    /// use cable_graph::{RouteBuffers, RouteMap, RouteMapConfig};
    /// use cable_catenary::{CableParams, Envelope, SigmaLimits};
    /// use cable_search::{Corridor, RouteCorridor};
    /// let envelope =
    ///     Envelope::<2048>::try_new(CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.1)?;
    /// let prior: Vec<CablePoint> = (0..11).map(|i| CablePoint::new(i as f64, 2.0)).collect();
    /// let mut buffers = Box::new(RouteBuffers::<11, 8>::new());
    /// let map = RouteMap::try_new(RouteMapConfig::paper_trial(), envelope, &prior, buffers.storage())?;
    /// let corridor = RouteCorridor::new(&map, 2.0, 20.0);
    /// assert_eq!(corridor.along_range(), (2.0, 10.0));
    /// assert_eq!(corridor.centre_m(5.0), Some(2.0));
    /// assert_eq!(corridor.centre_m(1.0), None);
    /// assert_eq!(corridor.half_width_m(5.0), 14.14);
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    #[must_use]
    pub fn new(route: &'m RouteMap<'a, E, S>, first_m: f64, last_m: f64) -> Self {
        let interval = route.interval();
        Self {
            route,
            first_m: max_f64(first_m, interval.start_m()),
            last_m: min_f64(last_m, interval.end_m()),
            cap_m: f64::INFINITY,
            floor_m: 0.0,
        }
    }

    /// The same corridor with its half width at most `cap_m`: `min(sigma(x_c), cap_m)` (a
    /// NaN cap is no cap). The tracker caps it in a route frame where a tight bend leaves
    /// the frame one-to-one over less than the envelope's width.
    ///
    /// ```
    /// use cable_frame::CablePoint;
    /// use cable_graph::{RouteBuffers, RouteMap, RouteMapConfig};
    /// use cable_catenary::{CableParams, Envelope, SigmaLimits};
    /// use cable_search::{Corridor, RouteCorridor};
    /// let envelope =
    ///     Envelope::<2048>::try_new(CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.1)?;
    /// let prior: Vec<CablePoint> = (0..11).map(|i| CablePoint::new(i as f64, 2.0)).collect();
    /// let mut buffers = Box::new(RouteBuffers::<11, 8>::new());
    /// let map = RouteMap::try_new(RouteMapConfig::paper_trial(), envelope, &prior, buffers.storage())?;
    /// let corridor = RouteCorridor::new(&map, 0.0, 10.0).with_half_width_cap_m(5.0);
    /// assert_eq!(corridor.half_width_m(5.0), 5.0);
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    #[must_use]
    pub fn with_half_width_cap_m(self, cap_m: f64) -> Self {
        Self {
            cap_m: if cap_m.is_nan() { f64::INFINITY } else { cap_m },
            ..self
        }
    }

    /// The same corridor with its half width at least `floor_m` before the cap:
    /// `min(max(sigma(x_c), floor_m), cap_m)` (a NaN floor is none). The tracker raises it
    /// to `sigma_max` while its accepted evidence is short (`confirmed_span`).
    #[must_use]
    pub fn with_half_width_floor_m(self, floor_m: f64) -> Self {
        Self {
            floor_m: if floor_m.is_nan() { 0.0 } else { floor_m },
            ..self
        }
    }
}

impl<const E: usize, S: RouteStore> RouteCorridor<'_, '_, E, S> {
    /// The half width from the envelope `sigma`: `min(max(sigma, floor), cap)`.
    fn bounded_m(&self, sigma_m: f64) -> f64 {
        min_f64(max_f64(sigma_m, self.floor_m), self.cap_m)
    }
}

impl<const E: usize, S: RouteStore> Corridor for RouteCorridor<'_, '_, E, S> {
    fn centre_m(&self, along_m: f64) -> Option<f64> {
        if along_m >= self.first_m && along_m <= self.last_m {
            self.route.lateral_m(along_m)
        } else {
            None
        }
    }

    fn half_width_m(&self, along_m: f64) -> f64 {
        self.bounded_m(self.route.sigma_m(along_m))
    }

    /// Both from one route lookup ([`RouteMap::lateral_and_sigma_m`], which finds the node
    /// interval once): the same values as the two calls, bit for bit.
    fn centre_and_half_width_m(&self, along_m: f64) -> Option<(f64, f64)> {
        if !(along_m >= self.first_m && along_m <= self.last_m) {
            return None;
        }
        let (centre_m, sigma_m) = self.route.lateral_and_sigma_m(along_m)?;
        Some((centre_m, self.bounded_m(sigma_m)))
    }

    fn along_range(&self) -> (f64, f64) {
        (self.first_m, self.last_m)
    }
}
