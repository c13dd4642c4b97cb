//! The GeoJSON route reader.

use std::path::Path;

use geojson::{GeoJson, Geometry, GeometryValue, Position};

use super::{Place, Route, RouteFileError, RoutePoint};

/// Reads a GeoJSON route file (the format is described in the [module docs](super)).
///
/// # Errors
///
/// [`RouteFileError::Io`] if the file cannot be read; otherwise as [`parse_geojson`].
pub fn read_geojson(path: &Path) -> Result<Route, RouteFileError> {
    let text = std::fs::read_to_string(path).map_err(|source| RouteFileError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_geojson(&text)
}

/// Parses a GeoJSON route (the format is described in the [module docs](super)).
///
/// # Errors
///
/// [`RouteFileError::GeoJson`] for invalid GeoJSON, [`RouteFileError::NotOneLine`] unless
/// it holds exactly one line geometry, [`RouteFileError::BadCell`] for a position with
/// fewer than two numbers, [`RouteFileError::Coordinate`] for one out of range,
/// [`RouteFileError::RepeatedPoint`] and [`RouteFileError::TooFewPoints`].
///
/// ```
/// use cable_survey::route_file::parse_geojson;
/// let route = parse_geojson(r#"{"type": "LineString", "coordinates": [[-4.2, 50.3], [-4.1, 50.3]]}"#)?;
/// assert_eq!((route.points[0].lat_deg, route.points[0].lon_deg), (50.3, -4.2));
/// # Ok::<(), cable_survey::route_file::RouteFileError>(())
/// ```
pub fn parse_geojson(text: &str) -> Result<Route, RouteFileError> {
    let geojson: GeoJson = text
        .parse()
        .map_err(|e: geojson::Error| RouteFileError::GeoJson {
            message: e.to_string(),
        })?;
    let geometry = match &geojson {
        GeoJson::Geometry(g) => Some(g),
        GeoJson::Feature(f) => f.geometry.as_ref(),
        GeoJson::FeatureCollection(fc) => {
            let mut lines = fc
                .features
                .iter()
                .filter_map(|f| f.geometry.as_ref())
                .filter(|g| is_line(g));
            match (lines.next(), lines.next()) {
                (Some(g), None) => Some(g),
                (None, _) => None,
                (Some(_), Some(_)) => {
                    return Err(RouteFileError::NotOneLine {
                        found: "a FeatureCollection with several line features".to_owned(),
                    });
                }
            }
        }
    };
    let parts: Vec<&[Position]> = match geometry.map(|g| &g.value) {
        Some(GeometryValue::LineString { coordinates }) => vec![coordinates.as_slice()],
        Some(GeometryValue::MultiLineString { coordinates }) => {
            coordinates.iter().map(Vec::as_slice).collect()
        }
        Some(other) => {
            return Err(RouteFileError::NotOneLine {
                found: format!("a {}", other.type_name()),
            });
        }
        None => {
            return Err(RouteFileError::NotOneLine {
                found: "no geometry".to_owned(),
            });
        }
    };
    let mut points: Vec<RoutePoint> = Vec::new();
    let mut places = Vec::new();
    for (line_string, part) in parts.iter().enumerate() {
        for (position, coords) in part.iter().enumerate() {
            let place = Place::GeoJson {
                line_string,
                position,
            };
            let &[lon_deg, lat_deg, ..] = coords.as_slice() else {
                return Err(RouteFileError::BadCell {
                    place,
                    value: format!("{:?}", coords.as_slice()),
                    reason: "a position needs a longitude and a latitude",
                });
            };
            let point = RoutePoint::at(lat_deg, lon_deg);
            // A part that starts where the previous one ended continues it.
            let joins = line_string > 0
                && position == 0
                && points
                    .last()
                    .is_some_and(|p| p.lat_deg == lat_deg && p.lon_deg == lon_deg);
            if !joins {
                points.push(point);
                places.push(place);
            }
        }
    }
    Route::checked(points, &places)
}

fn is_line(g: &Geometry) -> bool {
    matches!(
        g.value,
        GeometryValue::LineString { .. } | GeometryValue::MultiLineString { .. }
    )
}
