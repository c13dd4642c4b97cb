//! The RPL (Route Position List) CSV reader.

use std::io;
use std::path::Path;

use super::{Place, Route, RouteFileError, RoutePoint};

/// Which coordinate a cell holds: fixes the hemisphere letters.
#[derive(Clone, Copy)]
enum Axis {
    Lat,
    Lon,
}

/// The columns this reader knows, by index in the header row.
#[derive(Default)]
struct Columns {
    lat: Option<usize>,
    lon: Option<usize>,
    kp_km: Option<usize>,
    course_deg: Option<usize>,
    slack_pct: Option<usize>,
    burial_m: Option<usize>,
    cable_type: Option<usize>,
}

impl Columns {
    fn from_header(header: &csv::StringRecord) -> Result<Self, RouteFileError> {
        let mut c = Self::default();
        for (i, name) in header.iter().enumerate() {
            let name = name.trim().to_ascii_lowercase();
            let (slot, column) = match name.as_str() {
                "lat" => (&mut c.lat, "lat"),
                "lon" => (&mut c.lon, "lon"),
                "kp_km" => (&mut c.kp_km, "kp_km"),
                "course_deg" => (&mut c.course_deg, "course_deg"),
                "slack_pct" => (&mut c.slack_pct, "slack_pct"),
                "burial_m" => (&mut c.burial_m, "burial_m"),
                "cable_type" => (&mut c.cable_type, "cable_type"),
                _ => continue,
            };
            if slot.replace(i).is_some() {
                return Err(RouteFileError::DuplicateColumn { column });
            }
        }
        if c.lat.is_none() {
            return Err(RouteFileError::MissingColumn { column: "lat" });
        }
        if c.lon.is_none() {
            return Err(RouteFileError::MissingColumn { column: "lon" });
        }
        Ok(c)
    }
}

/// Reads an RPL CSV file (the format is described in the [module docs](super)).
///
/// # Errors
///
/// [`RouteFileError::Io`] if the file cannot be read; otherwise as [`parse_rpl`].
pub fn read_rpl(path: &Path) -> Result<Route, RouteFileError> {
    let file = std::fs::File::open(path).map_err(|source| RouteFileError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_rpl(io::BufReader::new(file))
}

/// Parses an RPL CSV from any reader (the format is described in the [module docs](super)).
///
/// # Errors
///
/// [`RouteFileError::Csv`] for malformed CSV, [`RouteFileError::MissingColumn`] or
/// [`RouteFileError::DuplicateColumn`] for the header, [`RouteFileError::BadCell`] for an
/// unreadable cell, [`RouteFileError::Coordinate`] for a coordinate out of range,
/// [`RouteFileError::RepeatedPoint`], [`RouteFileError::KpDecreases`] and
/// [`RouteFileError::TooFewPoints`].
///
/// ```
/// use cable_survey::route_file::parse_rpl;
/// let csv = "event,lat,lon,kp_km,course_deg\n\
///            start,50 20.000 N,4 10.000 W,0.000,90.0\n\
///            end,50 20.000 N,4 08.000 W,2.370,\n";
/// let route = parse_rpl(csv.as_bytes())?;
/// assert_eq!(route.points.len(), 2);
/// assert_eq!(route.points[1].lon_deg, -(4.0 + 8.0 / 60.0));
/// assert_eq!(route.points[1].course_deg, None);
/// let (_projection, local) = route.to_local()?;
/// assert!((local[1].y - 2370.0).abs() < 10.0); // metres east of the first point
/// # Ok::<(), cable_survey::route_file::RouteFileError>(())
/// ```
pub fn parse_rpl<R: io::Read>(reader: R) -> Result<Route, RouteFileError> {
    let mut csv = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(reader);
    let header = csv.headers().map_err(csv_error)?.clone();
    let columns = Columns::from_header(&header)?;
    let mut points = Vec::new();
    let mut places = Vec::new();
    let mut last_kp: Option<f64> = None;
    for record in csv.records() {
        let record = record.map_err(csv_error)?;
        let line = record.position().map_or(0, csv::Position::line);
        let cell = |index: Option<usize>| -> Option<(&str, Place)> {
            let i = index?;
            let name = header.get(i).unwrap_or_default().trim().to_owned();
            let value = record.get(i).unwrap_or_default();
            Some((
                value,
                Place::Rpl {
                    line,
                    column: Some(name),
                },
            ))
        };
        let coordinate = |index: Option<usize>, axis: Axis| -> Result<f64, RouteFileError> {
            let column = match axis {
                Axis::Lat => "lat",
                Axis::Lon => "lon",
            };
            let (value, place) = cell(index).ok_or(RouteFileError::MissingColumn { column })?;
            parse_angle(value, axis).map_err(|reason| RouteFileError::BadCell {
                place,
                value: value.to_owned(),
                reason,
            })
        };
        let number = |index: Option<usize>, min: f64, max: f64, range: &'static str| {
            let Some((value, place)) = cell(index) else {
                return Ok(None);
            };
            if value.is_empty() {
                return Ok(None);
            }
            let bad = |reason| RouteFileError::BadCell {
                place: place.clone(),
                value: value.to_owned(),
                reason,
            };
            let x: f64 = value.parse().map_err(|_| bad("not a number"))?;
            if !x.is_finite() {
                return Err(bad("not a finite number"));
            }
            if !(min..=max).contains(&x) {
                return Err(bad(range));
            }
            Ok(Some(x))
        };
        let any = f64::MIN;
        let point = RoutePoint {
            lat_deg: coordinate(columns.lat, Axis::Lat)?,
            lon_deg: coordinate(columns.lon, Axis::Lon)?,
            kp_km: number(columns.kp_km, any, f64::MAX, "")?,
            course_deg: number(columns.course_deg, 0.0, 360.0, "outside 0 to 360 degrees")?,
            slack_pct: number(columns.slack_pct, 0.0, f64::MAX, "negative")?,
            burial_m: number(columns.burial_m, 0.0, f64::MAX, "negative")?,
            cable_type: cell(columns.cable_type)
                .map(|(v, _)| v.to_owned())
                .filter(|v| !v.is_empty()),
        };
        let place = Place::Rpl { line, column: None };
        if let Some(kp) = point.kp_km {
            if last_kp.is_some_and(|last| kp < last) {
                return Err(RouteFileError::KpDecreases { place });
            }
            last_kp = Some(kp);
        }
        points.push(point);
        places.push(place);
    }
    Route::checked(points, &places)
}

fn csv_error(e: csv::Error) -> RouteFileError {
    RouteFileError::Csv {
        line: e.position().map(csv::Position::line),
        message: e.to_string(),
    }
}

/// A latitude or longitude cell in decimal degrees: signed decimal degrees (`-4.1708`),
/// decimal degrees with a hemisphere letter (`4.1708 W`), or whole degrees and decimal
/// minutes with one (`4 10.250 W`, the letter may touch the number: `4 10.250W`).
fn parse_angle(cell: &str, axis: Axis) -> Result<f64, &'static str> {
    let cell = cell.trim();
    if cell.is_empty() {
        return Err("empty");
    }
    let (body, sign) = match cell.chars().last() {
        Some(c) if "NSEWnsew".contains(c) && cell.len() > 1 => {
            let sign = match (axis, c.to_ascii_uppercase()) {
                (Axis::Lat, 'N') | (Axis::Lon, 'E') => 1.0,
                (Axis::Lat, 'S') | (Axis::Lon, 'W') => -1.0,
                (Axis::Lat, _) => return Err("a latitude's hemisphere letter is N or S"),
                (Axis::Lon, _) => return Err("a longitude's hemisphere letter is E or W"),
            };
            (
                cell.get(..cell.len() - 1).unwrap_or_default().trim_end(),
                Some(sign),
            )
        }
        _ => (cell, None),
    };
    let tokens: Vec<&str> = body.split_whitespace().collect();
    let finite = |s: &str| -> Result<f64, &'static str> {
        let x: f64 = s.parse().map_err(|_| "not a number")?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err("not a finite number")
        }
    };
    match (tokens.as_slice(), sign) {
        ([degrees], None) => finite(degrees),
        ([degrees], Some(sign)) => {
            let d = finite(degrees)?;
            if d < 0.0 || degrees.starts_with(['-', '+']) {
                return Err("a hemisphere letter and a sign together");
            }
            Ok(sign * d)
        }
        ([degrees, minutes], Some(sign)) => {
            if !degrees.bytes().all(|b| b.is_ascii_digit()) {
                return Err("degrees before minutes must be a whole, unsigned number");
            }
            let d = finite(degrees)?;
            let m = finite(minutes)?;
            if !(0.0..60.0).contains(&m) || minutes.starts_with(['-', '+']) {
                return Err("minutes must lie in [0, 60)");
            }
            Ok(sign * (d + m / 60.0))
        }
        ([_, _], None) => Err("degrees and minutes need a hemisphere letter"),
        _ => Err("expected decimal degrees, or degrees, minutes and a hemisphere letter"),
    }
}

#[cfg(test)]
mod tests {
    use super::{Axis, parse_angle};

    #[test]
    fn angle_forms() {
        assert_eq!(parse_angle("-4.5", Axis::Lon), Ok(-4.5));
        assert_eq!(parse_angle("4.5 W", Axis::Lon), Ok(-4.5));
        assert_eq!(parse_angle("50 30.000 N", Axis::Lat), Ok(50.5));
        assert_eq!(parse_angle("50 30.000S", Axis::Lat), Ok(-50.5));
        assert_eq!(parse_angle("4 15.0 w", Axis::Lon), Ok(-4.25));
        assert!(parse_angle("50 30.0 E", Axis::Lat).is_err());
        assert!(parse_angle("50 60.0 N", Axis::Lat).is_err());
        assert!(parse_angle("50 30.0", Axis::Lat).is_err());
        assert!(parse_angle("-50 30.0 N", Axis::Lat).is_err());
        assert!(parse_angle("50.5 30.0 N", Axis::Lat).is_err());
        assert!(parse_angle("-4.5 W", Axis::Lon).is_err());
        assert!(parse_angle("NaN", Axis::Lon).is_err());
        assert!(parse_angle("inf", Axis::Lon).is_err());
        assert!(parse_angle("N", Axis::Lat).is_err());
        assert!(parse_angle("1 2 3 N", Axis::Lat).is_err());
    }
}
