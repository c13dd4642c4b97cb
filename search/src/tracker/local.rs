//! The local search corridor after tracking is lost: about the last observation's lateral
//! position, carried along the estimated route's shape, with a catenary envelope grown from
//! that observation, inside the route map's corridor, for a bounded distance.
//!
//! When a follow segment is used up without a new detection, the cable was seen a few
//! metres back. The route map only moves when a run passes the consecutive filter
//! (`N_obs = 3` within `d_obs = 2 m`); at one classified image per 4.5 s that is rare, so
//! its route and envelope are often still the prior's, 7.5 m from the cable and 14 m wide.
//! The last observation says more than that: the cable was at `(x_o, y_o)`, and physics
//! (the same catenary that bounds the route map's envelope) bounds how far it can be from
//! there at a distance `|x - x_o|`. With `c(x)` the route map's centre and `s(x)` its
//! envelope:
//!
//! ```text
//! centre_l(x) = c(x) + (y_o - c(x_o))           the offset seen, carried along the route
//! half_l(x)   = sigma(|x - x_o|)                the catenary envelope from the observation
//! [lo, hi]    = [c - s, c + s]  intersected with  [centre_l - half_l, centre_l + half_l]
//! ```
//!
//! for `|x - x_o| <= D_trust`, and the route map's corridor beyond. The intersection keeps
//! every zig-zag target inside the route map's envelope (the tracker's invariant); an
//! observation whose catenary band does not meet the route's envelope at all is physically
//! implausible and is ignored (the route corridor is used). Because an observation that did
//! not pass the filter may be a false positive, the tentative centre is trusted only over
//! `D_trust` along the route from it ([`Improvements::local_search_m`](super::Improvements));
//! after that, or after a return to the route, the search falls back to the route map's
//! corridor. An accepted observation has moved the route map there anyway, so the local
//! corridor then nearly coincides with the route map's.

use cable_catenary::Envelope;
use cable_frame::CablePoint;

use cable_graph::{RouteStorage, RouteStore};

use super::route_corridor::RouteCorridor;
use crate::Corridor;
use crate::clamp::{max_f64, min_f64};

/// The local corridor (module docs) over a route corridor.
#[derive(Clone, Copy, Debug)]
pub struct LocalCorridor<'r, 'm, 'a, const E: usize, S = RouteStorage<'a>> {
    route: &'r RouteCorridor<'m, 'a, E, S>,
    envelope: &'r Envelope<E>,
    anchor: CablePoint,
    offset_m: f64,
    trust_m: f64,
}

impl<'r, 'm, 'a, const E: usize, S: RouteStore> LocalCorridor<'r, 'm, 'a, E, S> {
    /// The corridor about `anchor` (an observation), trusted over `trust_m` from it; `None`
    /// when the anchor lies outside the route's along range.
    pub fn new(
        route: &'r RouteCorridor<'m, 'a, E, S>,
        envelope: &'r Envelope<E>,
        anchor: CablePoint,
        trust_m: f64,
    ) -> Option<Self> {
        let offset_m = anchor.normal_m - route.centre_m(anchor.along_m)?;
        (offset_m.is_finite() && trust_m.is_finite()).then_some(Self {
            route,
            envelope,
            anchor,
            offset_m,
            trust_m,
        })
    }

    /// The local band `[lo, hi]` at `along_m`, if it applies there and meets the route's.
    fn band(&self, along_m: f64) -> Option<(f64, f64)> {
        let distance = self.trusted_distance_m(along_m)?;
        let (c, s) = self.route.centre_and_half_width_m(along_m)?;
        self.band_about(distance, c, s)
    }

    /// `|x - x_o|`, m, where the local centre is trusted (within `D_trust`), else `None`.
    fn trusted_distance_m(&self, along_m: f64) -> Option<f64> {
        let distance = libm::fabs(along_m - self.anchor.along_m);
        (distance <= self.trust_m).then_some(distance)
    }

    /// [`Self::band`] at `distance` from the anchor (trusted), given the route corridor's
    /// centre `c` and half width `s` there.
    fn band_about(&self, distance: f64, c: f64, s: f64) -> Option<(f64, f64)> {
        let centre = c + self.offset_m;
        let half = self.envelope.sigma_m(distance);
        let lo = max_f64(c - s, centre - half);
        let hi = min_f64(c + s, centre + half);
        // A sliver of overlap (an observation at the route envelope's edge) is no band to
        // zig-zag in: narrower than sigma_min, the route corridor is used instead.
        let min_width = self.envelope.limits().min_m();
        (hi - lo >= min_width && lo.is_finite() && hi.is_finite()).then_some((lo, hi))
    }

    /// Whether the local band applies at `along_m`.
    pub fn applies_at(&self, along_m: f64) -> bool {
        self.band(along_m).is_some()
    }
}

impl<const E: usize, S: RouteStore> Corridor for LocalCorridor<'_, '_, '_, E, S> {
    fn centre_m(&self, along_m: f64) -> Option<f64> {
        match self.band(along_m) {
            Some((lo, hi)) => Some(0.5 * (lo + hi)),
            None => self.route.centre_m(along_m),
        }
    }

    fn half_width_m(&self, along_m: f64) -> f64 {
        match self.band(along_m) {
            Some((lo, hi)) => band_half_width_m(lo, hi),
            None => self.route.half_width_m(along_m),
        }
    }

    /// The route corridor's centre and half width looked up once for both answers.
    fn centre_and_half_width_m(&self, along_m: f64) -> Option<(f64, f64)> {
        let (c, s) = self.route.centre_and_half_width_m(along_m)?;
        let band = self
            .trusted_distance_m(along_m)
            .and_then(|distance| self.band_about(distance, c, s));
        Some(match band {
            Some((lo, hi)) => (0.5 * (lo + hi), band_half_width_m(lo, hi)),
            None => (c, s),
        })
    }

    /// The route's range cut to `x_o +/- D_trust`: a leg planned in the narrow local band
    /// ends where the band's trust does (at the shallow angle of a narrow band it would
    /// otherwise run on across the wide corridor), and the next leg is planned about the
    /// route map's corridor.
    fn along_range(&self) -> (f64, f64) {
        let (first, last) = self.route.along_range();
        (
            max_f64(first, self.anchor.along_m - self.trust_m),
            min_f64(last, self.anchor.along_m + self.trust_m),
        )
    }
}

/// The half width of the band `[lo, hi]` about its middle, m; rounding: kept so that
/// `centre +/- half` stays inside `[lo, hi]`.
fn band_half_width_m(lo: f64, hi: f64) -> f64 {
    max_f64(0.5 * (hi - lo) * (1.0 - 4.0 * f64::EPSILON), 0.0)
}
