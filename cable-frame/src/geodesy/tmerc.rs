//! The transverse Mercator projection of the WGS84 ellipsoid, by Krüger's series to sixth
//! order in the third flattening `n`, in the form of C. F. F. Karney, "Transverse Mercator
//! with an accuracy of a few nanometers", J. Geodesy 85 (2011), 475-485.
//!
//! Forward: the conformal latitude `tau' = tau sqrt(1 + sigma^2) - sigma sqrt(1 + tau^2)`
//! with `tau = tan(phi)`, `sigma = sinh(e atanh(e tau / sqrt(1 + tau^2)))`; the spherical
//! (Gauss-Schreiber) transverse Mercator `xi' = atan2(tau', cos(lam))`,
//! `eta' = asinh(sin(lam) / sqrt(tau'^2 + cos^2(lam)))`; then
//! `xi + i eta = zeta' + sum_j alpha_j sin(2 j zeta')` with `zeta' = xi' + i eta'`, and
//! `north = k0 A xi`, `east = k0 A eta` with the rectifying radius `A`. The inverse uses
//! the `beta_j` series and Newton's method for `tau` from `tau'` (at most five steps; it
//! converges to rounding in two or three).
//!
//! Truncating the series at `n^6` costs under 5 nm within 4,000 km of the central meridian
//! (Karney 2011, table 3); here the domain is limited to
//! [`TransverseMercator::MAX_EASTING_M`] so the stated budgets hold with a wide margin.

use core::f64::consts::{FRAC_PI_2, PI};

use nalgebra::Point2;

use super::Geodetic;
use super::wgs84::{A_M, E2, N};
use crate::Error;

const N2: f64 = N * N;
const N3: f64 = N2 * N;
const N4: f64 = N3 * N;
const N5: f64 = N4 * N;
const N6: f64 = N5 * N;

/// `A / a`: the rectifying radius in units of the semi-major axis.
const B1: f64 = (1.0 + N2 / 4.0 + N4 / 64.0 + N6 / 256.0) / (1.0 + N);

/// Krüger's forward coefficients `alpha_1 .. alpha_6` (Karney 2011, eq. 35).
const ALPHA: [f64; 6] = [
    N / 2.0 - 2.0 * N2 / 3.0 + 5.0 * N3 / 16.0 + 41.0 * N4 / 180.0 - 127.0 * N5 / 288.0
        + 7891.0 * N6 / 37800.0,
    13.0 * N2 / 48.0 - 3.0 * N3 / 5.0 + 557.0 * N4 / 1440.0 + 281.0 * N5 / 630.0
        - 1_983_433.0 * N6 / 1_935_360.0,
    61.0 * N3 / 240.0 - 103.0 * N4 / 140.0 + 15061.0 * N5 / 26880.0 + 167_603.0 * N6 / 181_440.0,
    49561.0 * N4 / 161_280.0 - 179.0 * N5 / 168.0 + 6_601_661.0 * N6 / 7_257_600.0,
    34729.0 * N5 / 80640.0 - 3_418_889.0 * N6 / 1_995_840.0,
    212_378_941.0 * N6 / 319_334_400.0,
];

/// Krüger's inverse coefficients `beta_1 .. beta_6` (Karney 2011, eq. 36).
const BETA: [f64; 6] = [
    N / 2.0 - 2.0 * N2 / 3.0 + 37.0 * N3 / 96.0 - N4 / 360.0 - 81.0 * N5 / 512.0
        + 96199.0 * N6 / 604_800.0,
    N2 / 48.0 + N3 / 15.0 - 437.0 * N4 / 1440.0 + 46.0 * N5 / 105.0
        - 1_118_711.0 * N6 / 3_870_720.0,
    17.0 * N3 / 480.0 - 37.0 * N4 / 840.0 - 209.0 * N5 / 4480.0 + 5569.0 * N6 / 90720.0,
    4397.0 * N4 / 161_280.0 - 11.0 * N5 / 504.0 - 830_251.0 * N6 / 7_257_600.0,
    4583.0 * N5 / 161_280.0 - 108_847.0 * N6 / 3_991_680.0,
    20_648_693.0 * N6 / 638_668_800.0,
];

/// The first eccentricity `e`.
fn ecc() -> f64 {
    libm::sqrt(E2)
}

/// `e atanh(e x)`.
fn eatanhe(x: f64) -> f64 {
    let e = ecc();
    e * libm::atanh(e * x)
}

/// The conformal `tau' = tan(chi)` of a geodetic `tau = tan(phi)`.
fn taupf(tau: f64) -> f64 {
    let tau1 = libm::hypot(1.0, tau);
    let sig = libm::sinh(eatanhe(tau / tau1));
    libm::hypot(1.0, sig) * tau - sig * tau1
}

/// The geodetic `tau` of a conformal `tau'`, by Newton's method (Karney 2011, eqs. 19-21).
fn tauf(taup: f64) -> f64 {
    let e2m = 1.0 - E2;
    let mut tau = if taup.abs() > 70.0 {
        taup * libm::exp(eatanhe(1.0))
    } else {
        taup / e2m
    };
    let stol = libm::sqrt(f64::EPSILON) / 10.0 * taup.abs().max(1.0);
    for _ in 0..5 {
        let taupa = taupf(tau);
        let dtau = (taup - taupa) * (1.0 + e2m * tau * tau)
            / (e2m * libm::hypot(1.0, tau) * libm::hypot(1.0, taupa));
        tau += dtau;
        if dtau.is_nan() || dtau.abs() < stol {
            break;
        }
    }
    tau
}

/// The point scale factor and meridian convergence at a point of a projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridFactors {
    /// Point scale factor `k`: a short distance on the ellipsoid times `k` is its length in
    /// the plane.
    pub scale: f64,
    /// Meridian convergence `gamma`, radians: the bearing of grid north measured clockwise
    /// from true north. A true heading `psi` is the grid heading `psi - gamma`.
    pub convergence_rad: f64,
}

/// A transverse Mercator projection of WGS84 about a central meridian, with scale `k0` on
/// that meridian, origin at its intersection with the equator and no false easting or
/// northing. Planar points are `Point2 { x: north_m, y: east_m }` (NED order).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransverseMercator {
    lon0_rad: f64,
    k0: f64,
}

/// Everything the forward series gives, in one evaluation.
struct Forward {
    north_m: f64,
    east_m: f64,
    factors: GridFactors,
}

impl TransverseMercator {
    /// The largest distance from the central meridian, metres, that
    /// [`TransverseMercator::forward`] and [`TransverseMercator::inverse`] accept. At this
    /// distance the point scale is about 1.0123 and the series is still accurate to well
    /// under a nanometre.
    pub const MAX_EASTING_M: f64 = 1.0e6;

    /// A projection about the meridian `lon0_rad` with scale `k0` on it (UTM uses 0.9996).
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] for a NaN or infinite input, [`Error::LongitudeOutOfRange`] if
    /// `lon0_rad` lies beyond `+/-pi`, [`Error::ScaleOutOfRange`] unless `0.9 <= k0 <= 1.1`.
    ///
    /// ```
    /// use cable_frame::geodesy::{Geodetic, TransverseMercator};
    /// let utm30 = TransverseMercator::try_new((-3.0f64).to_radians(), 0.9996)?;
    /// let p = utm30.forward(&Geodetic::from_degrees(50.0, -4.0, 0.0)?)?;
    /// // UTM zone 30N without its 500 km false easting.
    /// assert!((p.x - 5_539_109.815).abs() < 1e-3 && (p.y + 71_666.448).abs() < 1e-3);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    pub fn try_new(lon0_rad: f64, k0: f64) -> Result<Self, Error> {
        if !(lon0_rad.is_finite() && k0.is_finite()) {
            return Err(Error::NonFinite);
        }
        if lon0_rad.abs() > PI {
            return Err(Error::LongitudeOutOfRange);
        }
        if !(0.9..=1.1).contains(&k0) {
            return Err(Error::ScaleOutOfRange);
        }
        Ok(Self { lon0_rad, k0 })
    }

    /// The central meridian, radians.
    #[must_use]
    pub fn lon0_rad(&self) -> f64 {
        self.lon0_rad
    }

    /// The scale on the central meridian.
    #[must_use]
    pub fn k0(&self) -> f64 {
        self.k0
    }

    /// The planar point (`x` north, `y` east, metres) of a position; its height is ignored
    /// (the point is taken on the ellipsoid).
    ///
    /// Error budget: within `1e-8` m of PROJ 9.5.1's `tmerc` (Poder/Engsager algorithm)
    /// for points up to 400 km from the central meridian, tested in `tests/geodesy.rs`;
    /// Karney (2011) bounds the series' own truncation error by 5 nm over the whole domain.
    ///
    /// # Errors
    ///
    /// [`Error::OutsideProjection`] if the point lies more than
    /// [`TransverseMercator::MAX_EASTING_M`] from the central meridian.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn forward(&self, p: &Geodetic) -> Result<Point2<f64>, Error> {
        let f = self.forward_all(p)?;
        Ok(Point2::new(f.north_m, f.east_m))
    }

    /// The point scale factor and meridian convergence at a position.
    ///
    /// Error budget: analytic (the derivative of the series), so as accurate as the
    /// projection; within `2e-10` (scale) and `1e-10` rad (convergence) of PROJ 9.5.1's
    /// `get_factors`, which differentiates numerically (tested in `tests/geodesy.rs`).
    ///
    /// # Errors
    ///
    /// As [`TransverseMercator::forward`].
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn factors(&self, p: &Geodetic) -> Result<GridFactors, Error> {
        Ok(self.forward_all(p)?.factors)
    }

    fn forward_all(&self, p: &Geodetic) -> Result<Forward, Error> {
        // Karney's reduction to the first quadrant, with the far side of the pole
        // ("backside", |lam| > 90 degrees) reflected onto the near side.
        let lam = libm::remainder(p.lon_rad() - self.lon0_rad, 2.0 * PI);
        let mut latsign = if p.lat_rad().is_sign_negative() {
            -1.0
        } else {
            1.0
        };
        let lonsign = if lam.is_sign_negative() { -1.0 } else { 1.0 };
        let phi = p.lat_rad().abs();
        let mut lam = lam.abs();
        let backside = lam > FRAC_PI_2;
        if backside {
            if phi == 0.0 {
                latsign = -1.0;
            }
            lam = PI - lam;
        }
        let (slam, clam) = libm::sincos(lam);
        let (xip, etap, gamma_sph, k_sph) = if phi < FRAC_PI_2 {
            let (sphi, cphi) = libm::sincos(phi);
            let tau = sphi / cphi;
            let taup = taupf(tau);
            let xip = libm::atan2(taup, clam);
            let etap = libm::asinh(slam / libm::hypot(taup, clam));
            let gamma = libm::atan2(slam * taup, clam * libm::hypot(1.0, taup));
            let k = libm::sqrt(1.0 - E2 * sphi * sphi) / cphi / libm::hypot(taup, clam);
            (xip, etap, gamma, k)
        } else {
            // At the pole: the limit of the expressions above.
            let c = libm::sqrt(1.0 - E2) * libm::exp(eatanhe(1.0));
            (FRAC_PI_2, 0.0, lam, c)
        };
        if !(etap.is_finite() && k_sph.is_finite()) {
            return Err(Error::OutsideProjection);
        }
        let (mut xi, mut eta) = (xip, etap);
        let (mut pp, mut qp) = (1.0, 0.0);
        for (j, alpha) in (1..).zip(ALPHA) {
            let m = f64::from(2 * j);
            let (s, c) = libm::sincos(m * xip);
            let (sh, ch) = (libm::sinh(m * etap), libm::cosh(m * etap));
            xi += alpha * s * ch;
            eta += alpha * c * sh;
            pp += m * alpha * c * ch;
            qp += m * alpha * s * sh;
        }
        let a1 = self.k0 * B1 * A_M;
        let north_m = a1 * if backside { PI - xi } else { xi } * latsign;
        let east_m = a1 * eta * lonsign;
        if east_m.abs() > Self::MAX_EASTING_M {
            return Err(Error::OutsideProjection);
        }
        let mut gamma = gamma_sph + libm::atan2(qp, pp);
        if backside {
            gamma = PI - gamma;
        }
        let convergence_rad = libm::remainder(gamma * latsign * lonsign, 2.0 * PI);
        let scale = self.k0 * B1 * k_sph * libm::hypot(pp, qp);
        Ok(Forward {
            north_m,
            east_m,
            factors: GridFactors {
                scale,
                convergence_rad,
            },
        })
    }

    /// The position (height 0) of a planar point (`x` north, `y` east, metres).
    ///
    /// Error budget: within `1e-8` m of PROJ 9.5.1's inverse up to 400 km from the central
    /// meridian, and a round trip [`forward`](TransverseMercator::forward) then `inverse`
    /// returns within `1e-8` m of the start (tested in `tests/geodesy.rs` and
    /// `tests/geodesy_properties.rs`).
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] for a NaN or infinite coordinate, [`Error::OutsideProjection`]
    /// if `|y|` exceeds [`TransverseMercator::MAX_EASTING_M`] or `|x|` exceeds the length of
    /// a meridian from pole to pole.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn inverse(&self, p: &Point2<f64>) -> Result<Geodetic, Error> {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return Err(Error::NonFinite);
        }
        if p.y.abs() > Self::MAX_EASTING_M {
            return Err(Error::OutsideProjection);
        }
        let a1 = self.k0 * B1 * A_M;
        let xi = p.x / a1;
        let eta = p.y / a1;
        if xi.abs() > PI {
            return Err(Error::OutsideProjection);
        }
        let xisign = if xi.is_sign_negative() { -1.0 } else { 1.0 };
        let etasign = if eta.is_sign_negative() { -1.0 } else { 1.0 };
        let mut xi = xi.abs();
        let eta = eta.abs();
        let backside = xi > FRAC_PI_2;
        if backside {
            xi = PI - xi;
        }
        let (mut xip, mut etap) = (xi, eta);
        for (j, beta) in (1..).zip(BETA) {
            let m = f64::from(2 * j);
            let (s, c) = libm::sincos(m * xi);
            xip -= beta * s * libm::cosh(m * eta);
            etap -= beta * c * libm::sinh(m * eta);
        }
        let s = libm::sinh(etap);
        let c = libm::cos(xip).max(0.0);
        let r = libm::hypot(s, c);
        let (lat, mut lon) = if r == 0.0 {
            (FRAC_PI_2, 0.0)
        } else {
            (libm::atan(tauf(libm::sin(xip) / r)), libm::atan2(s, c))
        };
        if backside {
            lon = PI - lon;
        }
        let lon = libm::remainder(lon * etasign + self.lon0_rad, 2.0 * PI);
        Geodetic::try_new(
            (lat * xisign).clamp(-FRAC_PI_2, FRAC_PI_2),
            lon.clamp(-PI, PI),
            0.0,
        )
    }
}
