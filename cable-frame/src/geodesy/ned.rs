//! A local north-east-down (NED) tangent frame at a geodetic origin.
//!
//! `n = R (p - p0)` with `p`, `p0` in ECEF and
//!
//! ```text
//!     | -sin(phi0) cos(lam0)  -sin(phi0) sin(lam0)   cos(phi0) |
//! R = | -sin(lam0)             cos(lam0)             0         |
//!     | -cos(phi0) cos(lam0)  -cos(phi0) sin(lam0)  -sin(phi0) |
//! ```
//!
//! This is exact in three dimensions, and the right frame for a vehicle's short-range
//! navigation. It is not a map projection: its horizontal plane is tangent at the origin,
//! so a point on the ellipsoid at distance `s` from the origin lies `s^2 / (2 R)` below the
//! plane (196 m at 50 km) and its horizontal distance from the origin is short by about
//! `s^3 / (6 R^2)`. Long routes go through [`RouteProjection`](super::RouteProjection).

use nalgebra::{Matrix3, Vector3};

use super::{Ecef, Geodetic};
use crate::Error;

/// A north-east-down tangent frame at a geodetic origin. Vectors are metres, `x` north,
/// `y` east, `z` down (along the origin's ellipsoid normal).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalNed {
    origin: Geodetic,
    origin_ecef: Vector3<f64>,
    /// Rotation from ECEF to NED.
    r_ne: Matrix3<f64>,
}

impl LocalNed {
    /// The tangent frame at `origin` (its height included).
    ///
    /// ```
    /// use cable_frame::geodesy::{Geodetic, LocalNed};
    /// let origin = Geodetic::from_degrees(50.0, -4.0, 0.0)?;
    /// let ned = LocalNed::new(origin);
    /// let p = ned.ned_of(&Geodetic::from_degrees(50.001, -4.0, 0.0)?);
    /// assert!((p.x - 111.23).abs() < 0.01 && p.y.abs() < 1e-6); // 111 m north
    /// let back = ned.geodetic_of(&p)?;
    /// assert!((back.lat_deg() - 50.001).abs() < 1e-12);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    #[must_use]
    pub fn new(origin: Geodetic) -> Self {
        let (sphi, cphi) = libm::sincos(origin.lat_rad());
        let (slam, clam) = libm::sincos(origin.lon_rad());
        #[rustfmt::skip]
        let r_ne = Matrix3::new(
            -sphi * clam, -sphi * slam,  cphi,
            -slam,         clam,         0.0,
            -cphi * clam, -cphi * slam, -sphi,
        );
        Self {
            origin,
            origin_ecef: *origin.to_ecef().as_vector(),
            r_ne,
        }
    }

    /// The frame's origin.
    #[must_use]
    pub fn origin(&self) -> Geodetic {
        self.origin
    }

    /// The NED vector from the origin to an ECEF point.
    ///
    /// Error budget: a few units in the last place of the ECEF coordinates, below `3e-9` m
    /// for points within 200 km of an origin near the surface (tested against PROJ's
    /// `topocentric` conversion, `tests/geodesy.rs`).
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    #[must_use]
    pub fn ned_of_ecef(&self, p: &Ecef) -> Vector3<f64> {
        self.r_ne * (p.as_vector() - self.origin_ecef)
    }

    /// The ECEF point at a NED vector from the origin. Error budget as
    /// [`LocalNed::ned_of_ecef`].
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] if a component is NaN or infinite (or the result overflows).
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn ecef_of_ned(&self, ned: &Vector3<f64>) -> Result<Ecef, Error> {
        if !ned.iter().all(|c| c.is_finite()) {
            return Err(Error::NonFinite);
        }
        Ecef::try_from_vector(self.r_ne.transpose() * ned + self.origin_ecef)
    }

    /// The NED vector from the origin to a geodetic position (through ECEF). Error budget as
    /// [`LocalNed::ned_of_ecef`] plus [`Geodetic::to_ecef`].
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    #[must_use]
    pub fn ned_of(&self, p: &Geodetic) -> Vector3<f64> {
        self.ned_of_ecef(&p.to_ecef())
    }

    /// The geodetic position at a NED vector from the origin (through ECEF). Error budget as
    /// [`LocalNed::ecef_of_ned`] plus [`Ecef::to_geodetic`]: `5e-9` m within 200 km of an
    /// origin near the surface.
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] if a component is NaN or infinite.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn geodetic_of(&self, ned: &Vector3<f64>) -> Result<Geodetic, Error> {
        self.ecef_of_ned(ned)?.to_geodetic()
    }
}
