//! Earth-centred, Earth-fixed (ECEF) coordinates and their conversion to and from geodetic.
//!
//! The forward conversion is the textbook one,
//! `X = (N + h) cos(phi) cos(lambda)`, `Y = (N + h) cos(phi) sin(lambda)`,
//! `Z = (N (1 - e^2) + h) sin(phi)` with the prime-vertical radius
//! `N = a / sqrt(1 - e^2 sin^2(phi))`.
//!
//! The inverse is closed form, not iterated: Vermeille's solution of the quartic for the
//! foot of the normal (H. Vermeille, "An analytical method to transform geocentric into
//! geodetic coordinates", J. Geodesy 85, 2011), in the arrangement of C. F. F. Karney's
//! GeographicLib (`Geocentric::Reverse`), which stays accurate near the poles, on the
//! equatorial plane and inside the Earth. Bowring's one-step formula, the usual alternative,
//! loses accuracy far from the surface; an iteration needs a stopping rule and a bound.

use nalgebra::Vector3;

use super::Geodetic;
use super::wgs84::{A_M, E2};
use crate::Error;

/// A point in the WGS84 Earth-centred, Earth-fixed frame, metres: `x` towards latitude 0,
/// longitude 0, `z` towards the North Pole, `y` completing a right-handed frame. Always
/// finite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ecef(Vector3<f64>);

impl Ecef {
    /// A point from its three coordinates, metres.
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] if any coordinate is NaN or infinite.
    ///
    /// ```
    /// use cable_frame::geodesy::Ecef;
    /// let p = Ecef::try_new(6_378_137.0, 0.0, 0.0)?;
    /// let g = p.to_geodetic()?;
    /// assert!(g.lat_rad().abs() < 1e-15 && g.height_m().abs() < 1e-9);
    /// assert!(Ecef::try_new(f64::INFINITY, 0.0, 0.0).is_err());
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn try_new(x_m: f64, y_m: f64, z_m: f64) -> Result<Self, Error> {
        Self::try_from_vector(Vector3::new(x_m, y_m, z_m))
    }

    /// A point from a vector of metres.
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] if any coordinate is NaN or infinite.
    ///
    /// ```
    /// use cable_frame::geodesy::Ecef;
    /// use cable_frame::nalgebra::Vector3;
    /// let p = Ecef::try_from_vector(Vector3::new(0.0, 6_378_137.0, 0.0))?;
    /// assert!((p.to_geodetic()?.lon_deg() - 90.0).abs() < 1e-12);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    pub fn try_from_vector(v: Vector3<f64>) -> Result<Self, Error> {
        if v.iter().all(|c| c.is_finite()) {
            Ok(Self(v))
        } else {
            Err(Error::NonFinite)
        }
    }

    /// The coordinates, metres.
    #[must_use]
    pub fn as_vector(&self) -> &Vector3<f64> {
        &self.0
    }

    /// The geodetic position of this point (closed form, see the module docs).
    ///
    /// Error budget (tested against PROJ 9.5.1 and by round trip, `tests/geodesy.rs`): for
    /// heights within +/-11 km of the ellipsoid the recovered position is within `5e-9` m
    /// horizontally and vertically of the exact one, a few units in the last place of the
    /// ECEF coordinates themselves (one unit is `9.3e-10` m at the Earth's radius). The
    /// formula is exact in principle at any distance; the rounding error grows with the
    /// magnitude of the input.
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] if the point is so far out (beyond about `1e150` m) that the
    /// intermediate squares overflow.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn to_geodetic(&self) -> Result<Geodetic, Error> {
        let (lat_rad, lon_rad, height_m) = geodetic_of(self.0.x, self.0.y, self.0.z);
        Geodetic::try_new(lat_rad, lon_rad, height_m)
    }
}

impl Geodetic {
    /// This position in ECEF.
    ///
    /// Error budget: within `2e-9` m (two units in the last place) of the exact value for
    /// points within +/-11 km of the ellipsoid (tested against PROJ 9.5.1, `tests/geodesy.rs`).
    ///
    /// ```
    /// use cable_frame::geodesy::Geodetic;
    /// let pole = Geodetic::from_degrees(90.0, 0.0, 0.0)?.to_ecef();
    /// assert!((pole.as_vector().z - 6_356_752.314_245_179).abs() < 1e-8);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    #[must_use]
    pub fn to_ecef(&self) -> Ecef {
        let (sphi, cphi) = libm::sincos(self.lat_rad());
        let (slam, clam) = libm::sincos(self.lon_rad());
        let n = A_M / libm::sqrt(1.0 - E2 * sphi * sphi);
        let h = self.height_m();
        Ecef(Vector3::new(
            (n + h) * cphi * clam,
            (n + h) * cphi * slam,
            (n * (1.0 - E2) + h) * sphi,
        ))
    }
}

/// Vermeille's closed-form inverse, as arranged in GeographicLib's `Geocentric::IntReverse`
/// for an oblate ellipsoid. Returns (latitude, longitude, height).
fn geodetic_of(x: f64, y: f64, z: f64) -> (f64, f64, f64) {
    let e2m = 1.0 - E2;
    let e4 = E2 * E2;
    let r = libm::hypot(x, y);
    let lon = if r == 0.0 { 0.0 } else { libm::atan2(y, x) };
    let p = (r / A_M) * (r / A_M);
    let q = e2m * (z / A_M) * (z / A_M);
    let rr = (p + q - e4) / 6.0;
    if e4 * q == 0.0 && rr <= 0.0 {
        // On the equatorial plane inside the evolute: the general formulas give 0/0; these
        // are their limits.
        let zz = libm::sqrt((e4 - p) / e2m);
        let xx = libm::sqrt(p);
        let hh = libm::hypot(zz, xx);
        let sphi = if z < 0.0 { -zz / hh } else { zz / hh };
        let cphi = xx / hh;
        let h = -A_M * e2m * hh / E2;
        return (libm::atan2(sphi, cphi), lon, h);
    }
    let s = e4 * p * q / 4.0;
    let r2 = rr * rr;
    let r3 = rr * r2;
    let disc = s * (s + 2.0 * r3);
    let mut u = rr;
    if disc >= 0.0 {
        let mut t3 = s + r3;
        // Pick the sign of the root that avoids cancellation.
        t3 += if t3 < 0.0 {
            -libm::sqrt(disc)
        } else {
            libm::sqrt(disc)
        };
        let t = cbrt(t3);
        u += t + if t == 0.0 { 0.0 } else { r2 / t };
    } else {
        let ang = libm::atan2(libm::sqrt(-disc), -(s + r3));
        u += 2.0 * rr * libm::cos(ang / 3.0);
    }
    let v = libm::sqrt(u * u + e4 * q);
    let uv = if u < 0.0 { e4 * q / (v - u) } else { u + v };
    let w = (E2 * (uv - q) / (2.0 * v)).max(0.0);
    let k = uv / (libm::sqrt(uv + w * w) + w);
    let k2 = k + E2;
    let d = k * r / k2;
    let hh = libm::hypot(z / k, r / k2);
    let lat = libm::atan2((z / k) / hh, (r / k2) / hh);
    let h = (1.0 - e2m / k) * libm::hypot(d, z);
    (lat, lon, h)
}

/// The real cube root, to within an ulp or so: an `exp`/`log` estimate polished by one
/// Newton step. (`libm::cbrt` would do as well, but its table lookups are not proven
/// panic-free, and this function is under the `no-panic` proof.)
fn cbrt(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let y = libm::copysign(libm::exp(libm::log(x.abs()) / 3.0), x);
    y - (y * y * y - x) / (3.0 * y * y)
}
