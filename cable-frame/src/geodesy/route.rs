//! One projection for a whole route, built once from the route and shared by the prior and
//! the vehicle's navigation.

use core::f64::consts::PI;

use nalgebra::{Point2, Vector2};

use super::{Geodetic, GridFactors, TransverseMercator};
use crate::Error;

/// The planar frame a route is tracked in: a [`TransverseMercator`] about the route's own
/// central meridian, with its central scale chosen from the route so that the point scale
/// error `|k - 1|` is as small as it can be at every route point, shifted so that the
/// route's first point is the origin. Planar points are `Point2 { x: north_m, y: east_m }`
/// in grid directions (see [`RouteProjection::convergence_rad`] for headings).
///
/// Build it once, from the prior route, and put the vehicle's navigation fixes through the
/// same value: the prior and the observations then share one plane, whatever its small
/// distortion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RouteProjection {
    tm: TransverseMercator,
    origin: Vector2<f64>,
    max_scale_error: f64,
}

impl RouteProjection {
    /// The largest point scale error `|k - 1|` that [`RouteProjection::for_route`] accepts
    /// over a route's points: 0.1 m per km.
    pub const MAX_SCALE_ERROR: f64 = 1.0e-4;

    /// The projection for a route given by its points (alter-course points, or a densified
    /// polyline).
    ///
    /// The central meridian is the longitude of the mean of the points' unit normals (so a
    /// route across the antimeridian or over a pole is handled), and the central scale is
    /// `k0 = 2 / (k_min + k_max)` over the route's unit-scale factors (at its points, and 1
    /// where a leg crosses the central meridian), which centres their scale errors on zero: the worst is then `(k_max - k_min) / (k_max + k_min)`, about
    /// `w^2 / (16 R^2)` for a route `w` wide east-west of its central meridian (6.1e-5 at
    /// 200 km). Heights are ignored.
    ///
    /// # Errors
    ///
    /// [`Error::TooFewPoints`] for fewer than two points, [`Error::OutsideProjection`] if a
    /// point lies more than [`TransverseMercator::MAX_EASTING_M`] from the chosen central
    /// meridian, [`Error::RouteTooWide`] if the worst scale error would exceed
    /// [`RouteProjection::MAX_SCALE_ERROR`] (about 250 km east-west of the central
    /// meridian): split such a route into sections.
    ///
    /// ```
    /// use cable_frame::geodesy::{Geodetic, RouteProjection};
    /// let route = [
    ///     Geodetic::from_degrees(50.0, -4.0, 0.0)?,
    ///     Geodetic::from_degrees(50.5, -3.0, 0.0)?,
    ///     Geodetic::from_degrees(50.5, -2.0, 0.0)?,
    /// ];
    /// let proj = RouteProjection::for_route(&route)?;
    /// // 143 km east-west: a worst scale error of about 3e-5 (3 cm per km).
    /// assert!(proj.max_scale_error() < 4e-5);
    /// let first = proj.to_local(&route[0])?;
    /// assert!(first.x.abs() < 1e-9 && first.y.abs() < 1e-9);
    /// let last = proj.to_local(&route[2])?;
    /// let back = proj.to_geodetic(&last)?;
    /// assert!((back.lat_deg() - 50.5).abs() < 1e-12 && (back.lon_deg() + 2.0).abs() < 1e-12);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn for_route(route: &[Geodetic]) -> Result<Self, Error> {
        let first = match route {
            [first, _, ..] => *first,
            _ => return Err(Error::TooFewPoints),
        };
        let (sx, sy) = route.iter().fold((0.0, 0.0), |(sx, sy), p| {
            let c = libm::cos(p.lat_rad());
            let (s_lam, c_lam) = libm::sincos(p.lon_rad());
            (sx + c * c_lam, sy + c * s_lam)
        });
        // atan2(0, 0) = 0: a route centred on a pole takes the Greenwich meridian.
        let lon0 = libm::atan2(sy, sx).clamp(-PI, PI);
        let unit = TransverseMercator::try_new(lon0, 1.0)?;
        // The scale grows with the distance from the central meridian, so over a leg it is
        // largest at an end, and smallest at an end or, if the leg crosses the meridian,
        // there, where it is exactly k0 = 1.
        let (mut k_min, mut k_max) = (f64::INFINITY, 0.0_f64);
        let mut previous_east: Option<f64> = None;
        for p in route {
            let k = unit.factors(p)?.scale;
            let east = unit.forward(p)?.y;
            if previous_east.is_some_and(|w| (w <= 0.0) != (east <= 0.0)) {
                k_min = k_min.min(1.0);
            }
            previous_east = Some(east);
            k_min = k_min.min(k);
            k_max = k_max.max(k);
        }
        let max_scale_error = (k_max - k_min) / (k_max + k_min);
        if max_scale_error.is_nan() || max_scale_error > Self::MAX_SCALE_ERROR {
            return Err(Error::RouteTooWide);
        }
        let tm = TransverseMercator::try_new(lon0, 2.0 / (k_min + k_max))?;
        let origin = tm.forward(&first)?.coords;
        Ok(Self {
            tm,
            origin,
            max_scale_error,
        })
    }

    /// The underlying projection (central meridian and scale).
    #[must_use]
    pub fn projection(&self) -> &TransverseMercator {
        &self.tm
    }

    /// The worst point scale error `|k - 1|` over the route the projection was built from,
    /// taking its legs as straight in the plane (the scale is monotonic in the distance
    /// from the central meridian, so a leg's extremes lie at its ends or on the meridian).
    #[must_use]
    pub fn max_scale_error(&self) -> f64 {
        self.max_scale_error
    }

    /// The local planar point (`x` north, `y` east, metres from the route's first point) of
    /// a position. Error budget as [`TransverseMercator::forward`] (`1e-8` m), plus the
    /// rounding of the shift, a few units in the last place of the projected coordinates
    /// (`2e-9` m at 10,000 km).
    ///
    /// # Errors
    ///
    /// As [`TransverseMercator::forward`].
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn to_local(&self, p: &Geodetic) -> Result<Point2<f64>, Error> {
        Ok(self.tm.forward(p)? - self.origin)
    }

    /// The position (height 0) of a local planar point. Error budget as
    /// [`TransverseMercator::inverse`].
    ///
    /// # Errors
    ///
    /// As [`TransverseMercator::inverse`].
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn to_geodetic(&self, p: &Point2<f64>) -> Result<Geodetic, Error> {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return Err(Error::NonFinite);
        }
        self.tm.inverse(&(p + self.origin))
    }

    /// The point scale factor and meridian convergence at a position: multiply a ground
    /// distance by `scale` to get its planar length, and subtract `convergence_rad` from a
    /// true heading (gyro, INS) to get the grid heading the planar frame uses. The
    /// convergence reaches several degrees at high latitude (about 2.5 degrees 100 km from the
    /// central meridian at 70 degrees north), so headings must go through it.
    ///
    /// # Errors
    ///
    /// As [`TransverseMercator::forward`].
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn factors(&self, p: &Geodetic) -> Result<GridFactors, Error> {
        self.tm.factors(p)
    }

    /// The meridian convergence at a position, radians (see [`RouteProjection::factors`]).
    ///
    /// # Errors
    ///
    /// As [`TransverseMercator::forward`].
    pub fn convergence_rad(&self, p: &Geodetic) -> Result<f64, Error> {
        Ok(self.tm.factors(p)?.convergence_rad)
    }

    /// The grid heading (clockwise from grid north, wrapped to `[-pi, pi]`) of a true
    /// heading at a position.
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] for a NaN or infinite heading; otherwise as
    /// [`TransverseMercator::forward`].
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn grid_heading_rad(&self, p: &Geodetic, true_heading_rad: f64) -> Result<f64, Error> {
        if !true_heading_rad.is_finite() {
            return Err(Error::NonFinite);
        }
        let gamma = self.convergence_rad(p)?;
        Ok(crate::wrap_angle_rad(true_heading_rad - gamma))
    }
}
