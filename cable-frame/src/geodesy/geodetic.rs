//! A validated WGS84 geodetic position.

use core::f64::consts::{FRAC_PI_2, PI};

use crate::Error;

/// A WGS84 geodetic position: latitude and longitude in radians, height above the ellipsoid
/// in metres (negative below it: a seabed at 4,000 m has a height of about -4,000 m minus the
/// local geoid undulation).
///
/// A `Geodetic` always holds a finite latitude in `[-pi/2, pi/2]`, a finite longitude in
/// `[-pi, pi]` and a finite height: the constructors reject anything else rather than wrap or
/// clamp it, so that a corrupted RPL row or navigation message is reported, not moved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geodetic {
    lat_rad: f64,
    lon_rad: f64,
    height_m: f64,
}

impl Geodetic {
    /// A position from radians and metres.
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] if any value is NaN or infinite, [`Error::LatitudeOutOfRange`]
    /// beyond `+/-pi/2`, [`Error::LongitudeOutOfRange`] beyond `+/-pi`.
    ///
    /// ```
    /// use cable_frame::geodesy::Geodetic;
    /// let p = Geodetic::try_new(0.5, -0.07, -120.0)?;
    /// assert_eq!(p.lat_rad(), 0.5);
    /// assert!(Geodetic::try_new(1.6, 0.0, 0.0).is_err());
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn try_new(lat_rad: f64, lon_rad: f64, height_m: f64) -> Result<Self, Error> {
        check(lat_rad, lon_rad, height_m, FRAC_PI_2, PI)?;
        Ok(Self {
            lat_rad,
            lon_rad,
            height_m,
        })
    }

    /// A position from decimal degrees and metres, the form RPLs and GeoJSON use. The range
    /// checks are made in degrees (so `90.0` and `-180.0` are accepted exactly).
    ///
    /// # Errors
    ///
    /// As [`Geodetic::try_new`], with the limits `+/-90` and `+/-180` degrees.
    ///
    /// ```
    /// use cable_frame::geodesy::Geodetic;
    /// let p = Geodetic::from_degrees(50.341867, -4.170833, 0.0)?;
    /// assert!((p.lat_deg() - 50.341867).abs() < 1e-12);
    /// assert!(Geodetic::from_degrees(f64::NAN, 0.0, 0.0).is_err());
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn from_degrees(lat_deg: f64, lon_deg: f64, height_m: f64) -> Result<Self, Error> {
        check(lat_deg, lon_deg, height_m, 90.0, 180.0)?;
        // to_radians may round 90 degrees a hair beyond FRAC_PI_2; keep the invariant.
        Ok(Self {
            lat_rad: lat_deg.to_radians().clamp(-FRAC_PI_2, FRAC_PI_2),
            lon_rad: lon_deg.to_radians().clamp(-PI, PI),
            height_m,
        })
    }

    /// Geodetic latitude, radians, in `[-pi/2, pi/2]`.
    #[must_use]
    pub fn lat_rad(&self) -> f64 {
        self.lat_rad
    }

    /// Longitude, radians, in `[-pi, pi]`, positive east.
    #[must_use]
    pub fn lon_rad(&self) -> f64 {
        self.lon_rad
    }

    /// Height above the ellipsoid, metres.
    #[must_use]
    pub fn height_m(&self) -> f64 {
        self.height_m
    }

    /// Geodetic latitude, degrees.
    #[must_use]
    pub fn lat_deg(&self) -> f64 {
        self.lat_rad.to_degrees()
    }

    /// Longitude, degrees.
    #[must_use]
    pub fn lon_deg(&self) -> f64 {
        self.lon_rad.to_degrees()
    }

    /// The same horizontal position at another height.
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] if `height_m` is NaN or infinite.
    ///
    /// ```
    /// use cable_frame::geodesy::Geodetic;
    /// let seabed = Geodetic::from_degrees(50.3, -4.2, 0.0)?.with_height(-85.0)?;
    /// assert_eq!(seabed.height_m(), -85.0);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    pub fn with_height(&self, height_m: f64) -> Result<Self, Error> {
        if !height_m.is_finite() {
            return Err(Error::NonFinite);
        }
        Ok(Self { height_m, ..*self })
    }
}

fn check(lat: f64, lon: f64, height_m: f64, lat_max: f64, lon_max: f64) -> Result<(), Error> {
    if !(lat.is_finite() && lon.is_finite() && height_m.is_finite()) {
        return Err(Error::NonFinite);
    }
    if lat.abs() > lat_max {
        return Err(Error::LatitudeOutOfRange);
    }
    if lon.abs() > lon_max {
        return Err(Error::LongitudeOutOfRange);
    }
    Ok(())
}
