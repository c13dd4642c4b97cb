//! Real cable routes from files: a Route Position List (RPL) as CSV, or GeoJSON.
//!
//! Both give a [`Route`]: WGS84 positions in file order, each with the per-point data an
//! RPL carries (kilometre post, course to the next point, slack, burial depth, cable type),
//! all optional. [`Route::to_local`] puts it through the `cable-frame` projection built for
//! that route, giving the planar prior (metres, `x` north, `y` east, origin at the first
//! point) that the tracker works in, and the projection to put the vehicle's navigation
//! through.
//!
//! Validation happens once, here and in `cable-frame`: every coordinate goes through
//! [`Geodetic::from_degrees`], so a route that reads without error is one the library
//! accepts. Errors name the place: the file line and column of a bad RPL cell, the line
//! string and position index of a bad GeoJSON coordinate.
//!
//! - RPL CSV ([`read_rpl`], [`parse_rpl`]): a header row; required columns `lat` and `lon`,
//!   each signed decimal degrees (`-4.1708`) or degrees and decimal minutes with a
//!   hemisphere letter (`50 20.512 N`, `4 10.250 W`); optional columns `kp_km`,
//!   `course_deg`, `slack_pct`, `burial_m`, `cable_type`, whose cells may be empty; any
//!   other column is ignored. Header names are matched without regard to case or
//!   surrounding spaces.
//! - GeoJSON ([`read_geojson`], [`parse_geojson`]): a `LineString` or `MultiLineString`
//!   geometry, or a `Feature` or `FeatureCollection` holding exactly one. Positions are
//!   `[lon, lat]` or `[lon, lat, height]` (the height is ignored). The parts of a
//!   `MultiLineString` are joined in order, dropping a part's first position where it
//!   repeats the previous part's last.

mod error;
mod geojson;
mod rpl;

use std::path::Path;

use cable_frame::geodesy::{Ecef, Geodetic, RouteProjection};
use nalgebra::Point2;

pub use error::{Place, RouteFileError};
pub use geojson::{parse_geojson, read_geojson};
pub use rpl::{parse_rpl, read_rpl};

/// Consecutive points closer than this (metres, on the ellipsoid) are the same point.
pub const COINCIDENT_M: f64 = 1e-3;

/// One position of a route, with the RPL's per-point data where the file gives it.
#[derive(Clone, Debug, PartialEq)]
pub struct RoutePoint {
    /// WGS84 latitude, degrees, in `[-90, 90]`.
    pub lat_deg: f64,
    /// WGS84 longitude, degrees, in `[-180, 180]`.
    pub lon_deg: f64,
    /// Kilometre post: the route distance of this point from the route's datum, km.
    pub kp_km: Option<f64>,
    /// Course from this point to the next, degrees clockwise from true north.
    pub course_deg: Option<f64>,
    /// Cable slack over the section that starts here, percent.
    pub slack_pct: Option<f64>,
    /// Burial depth below the seabed over the section that starts here, metres.
    pub burial_m: Option<f64>,
    /// Cable type (armour class) of the section that starts here, as the file spells it.
    pub cable_type: Option<String>,
}

impl RoutePoint {
    /// A point with a position only.
    ///
    /// ```
    /// use cable_survey::route_file::RoutePoint;
    /// let p = RoutePoint::at(50.3, -4.2);
    /// assert!(p.kp_km.is_none() && p.geodetic().is_ok());
    /// ```
    #[must_use]
    pub fn at(lat_deg: f64, lon_deg: f64) -> Self {
        Self {
            lat_deg,
            lon_deg,
            kp_km: None,
            course_deg: None,
            slack_pct: None,
            burial_m: None,
            cable_type: None,
        }
    }

    /// This point's position for `cable-frame` (on the ellipsoid).
    ///
    /// # Errors
    ///
    /// The library's error for a NaN or out-of-range coordinate (a [`Route`] read from a
    /// file never holds one).
    pub fn geodetic(&self) -> Result<Geodetic, cable_frame::Error> {
        Geodetic::from_degrees(self.lat_deg, self.lon_deg, 0.0)
    }
}

/// A route read from a file: at least two points, no two consecutive ones coincident.
#[derive(Clone, Debug, PartialEq)]
pub struct Route {
    /// The points in file order.
    pub points: Vec<RoutePoint>,
}

impl Route {
    /// A route from points, with the checks a file gets: at least two points, valid
    /// coordinates, no consecutive pair within [`COINCIDENT_M`]. `places` names where each
    /// point came from, for the error.
    fn checked(points: Vec<RoutePoint>, places: &[Place]) -> Result<Self, RouteFileError> {
        if points.len() < 2 {
            return Err(RouteFileError::TooFewPoints {
                count: points.len(),
            });
        }
        let mut previous: Option<Ecef> = None;
        for (point, place) in points.iter().zip(places) {
            let here = point
                .geodetic()
                .map_err(|source| RouteFileError::Coordinate {
                    place: place.clone(),
                    source,
                })?
                .to_ecef();
            if previous.is_some_and(|p| (p.as_vector() - here.as_vector()).norm() < COINCIDENT_M) {
                return Err(RouteFileError::RepeatedPoint {
                    place: place.clone(),
                });
            }
            previous = Some(here);
        }
        Ok(Self { points })
    }

    /// The positions, for `cable-frame`.
    ///
    /// # Errors
    ///
    /// Never for a route read from a file; the library's error for a hand-built route
    /// holding a bad coordinate.
    pub fn geodetic(&self) -> Result<Vec<Geodetic>, cable_frame::Error> {
        self.points.iter().map(RoutePoint::geodetic).collect()
    }

    /// The projection built for this route ([`RouteProjection::for_route`]).
    ///
    /// # Errors
    ///
    /// [`RouteFileError::Projection`] if the route is too wide for one projection.
    pub fn projection(&self) -> Result<RouteProjection, RouteFileError> {
        let points = self.geodetic().map_err(RouteFileError::Projection)?;
        RouteProjection::for_route(&points).map_err(RouteFileError::Projection)
    }

    /// The route in local planar metres (`x` north, `y` east, from the first point) through
    /// its own projection, returned too so that navigation fixes go through the same one.
    ///
    /// # Errors
    ///
    /// As [`Route::projection`].
    pub fn to_local(&self) -> Result<(RouteProjection, Vec<Point2<f64>>), RouteFileError> {
        let projection = self.projection()?;
        let local = self
            .points
            .iter()
            .map(|p| p.geodetic().and_then(|g| projection.to_local(&g)))
            .collect::<Result<Vec<_>, _>>()
            .map_err(RouteFileError::Projection)?;
        Ok((projection, local))
    }
}

/// Reads a route, choosing the format by the file's extension: `.csv` is an RPL,
/// `.geojson` or `.json` GeoJSON.
///
/// # Errors
///
/// [`RouteFileError::UnknownFormat`] for another extension; otherwise as [`read_rpl`] or
/// [`read_geojson`].
pub fn read_route(path: &Path) -> Result<Route, RouteFileError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("csv") => read_rpl(path),
        Some("geojson" | "json") => read_geojson(path),
        _ => Err(RouteFileError::UnknownFormat {
            path: path.to_path_buf(),
        }),
    }
}
