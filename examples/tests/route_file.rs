//! The route file reader: the shipped sample RPL and GeoJSON, every error with the place it
//! names, and the projection of a route into local metres.

use std::io::Cursor;
use std::path::Path;

use cable_frame::Error;
use cable_survey::route_file::{
    Place, Route, RouteFileError, parse_geojson, parse_rpl, read_geojson, read_route, read_rpl,
};

fn sample(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("routes")
        .join(name)
}

fn rpl(text: &str) -> Result<Route, RouteFileError> {
    parse_rpl(Cursor::new(text.as_bytes()))
}

fn rpl_cell(line: u64, column: &str) -> Place {
    Place::Rpl {
        line,
        column: Some(column.to_owned()),
    }
}

/// The angle between two planar directions, degrees, signed clockwise (NED).
fn turn_deg(a: (f64, f64), b: (f64, f64)) -> f64 {
    let h1 = a.1.atan2(a.0);
    let h2 = b.1.atan2(b.0);
    cable_frame::wrap_angle_rad(h2 - h1).to_degrees()
}

/// Checks the dog-leg's geometry in the plane: legs of 2 km, alter courses of 45 and 90
/// degrees to starboard, the first leg due east. Beyond the rounding of the file, the
/// planar angles differ from the RPL's courses by the change of a geodesic's azimuth over
/// 2 km at 50 degrees north (0.02 degrees) and the meridian convergence (under 0.02
/// degrees this close to the central meridian).
fn check_dogleg(route: &Route, tolerance_m: f64) {
    assert_eq!(route.points.len(), 4);
    let (projection, local) = route.to_local().unwrap();
    assert!(projection.max_scale_error() < 1e-7);
    assert!(local[0].coords.norm() < 1e-9);
    let legs: Vec<(f64, f64)> = local
        .windows(2)
        .map(|w| (w[1].x - w[0].x, w[1].y - w[0].y))
        .collect();
    for leg in &legs {
        let length = leg.0.hypot(leg.1);
        assert!((length - 2000.0).abs() < tolerance_m, "{length}");
    }
    let angle_tolerance_deg = (2.0 * tolerance_m / 2000.0).to_degrees() + 0.05;
    assert!((legs[0].1.atan2(legs[0].0).to_degrees() - 90.0).abs() < angle_tolerance_deg);
    assert!((turn_deg(legs[0], legs[1]) - 45.0).abs() < angle_tolerance_deg);
    assert!((turn_deg(legs[1], legs[2]) - 90.0).abs() < angle_tolerance_deg);
}

#[test]
fn sample_rpl_reads_with_its_per_point_data() {
    let route = read_rpl(&sample("dogleg.csv")).unwrap();
    // 0.0001 minute of arc is 0.19 m; the legs are geodesics, 2 km each.
    check_dogleg(&route, 0.5);
    let p = &route.points;
    assert!((p[0].lat_deg - (50.0 + 20.0 / 60.0)).abs() < 1e-12);
    assert!((p[0].lon_deg + (4.0 + 10.0 / 60.0)).abs() < 1e-12);
    assert_eq!(
        p.iter().map(|q| q.kp_km).collect::<Vec<_>>(),
        [Some(0.0), Some(2.0), Some(4.0), Some(6.0)]
    );
    assert_eq!(p[1].course_deg, Some(135.0));
    assert_eq!(p[3].course_deg, None); // the empty cell at the last point
    assert_eq!(p[0].slack_pct, Some(2.0));
    assert_eq!(p[1].burial_m, Some(0.0));
    assert_eq!(p[2].cable_type.as_deref(), Some("LWA"));
    assert_eq!(p[3].cable_type, None);
    // The KP agrees with the planar length to the scale error and the rounding.
    let (_, local) = route.to_local().unwrap();
    let planar_km: f64 = local.windows(2).map(|w| (w[1] - w[0]).norm()).sum::<f64>() / 1e3;
    assert!(
        (planar_km - p[3].kp_km.unwrap()).abs() < 1e-3,
        "{planar_km}"
    );
}

#[test]
fn sample_geojson_reads_as_the_same_route() {
    let geo = read_geojson(&sample("dogleg.geojson")).unwrap();
    check_dogleg(&geo, 0.01);
    let rpl = read_route(&sample("dogleg.csv")).unwrap();
    assert_eq!(read_route(&sample("dogleg.geojson")).unwrap(), geo);
    for (a, b) in geo.points.iter().zip(&rpl.points) {
        // The RPL is rounded to 0.0001 minute (1.7e-6 degrees).
        assert!((a.lat_deg - b.lat_deg).abs() < 1e-6 && (a.lon_deg - b.lon_deg).abs() < 1e-6);
        assert_eq!(a.kp_km, None);
    }
}

#[test]
fn rpl_forms_and_ignored_columns() {
    let route = rpl("Event , LAT,Lon,Depth\n\
                     start,-33.5,151.25,10\n\
                     ac,33 31.000 S,151 16.000 E,20\n\
                     end,33.52 S,151.3 E,\n")
    .unwrap();
    let p = &route.points;
    assert_eq!((p[0].lat_deg, p[0].lon_deg), (-33.5, 151.25));
    assert!((p[1].lat_deg + (33.0 + 31.0 / 60.0)).abs() < 1e-12);
    assert!((p[1].lon_deg - (151.0 + 16.0 / 60.0)).abs() < 1e-12);
    assert_eq!((p[2].lat_deg, p[2].lon_deg), (-33.52, 151.3));
    assert!(
        p.iter()
            .all(|q| q.kp_km.is_none() && q.cable_type.is_none())
    );
}

#[test]
fn rpl_missing_required_column() {
    let e = rpl("lat,longitude\n1,2\n3,4\n").unwrap_err();
    assert!(
        matches!(e, RouteFileError::MissingColumn { column: "lon" }),
        "{e}"
    );
    assert_eq!(e.to_string(), "the header row has no `lon` column");
    let e = rpl("lon,kp_km\n1,2\n").unwrap_err();
    assert!(
        matches!(e, RouteFileError::MissingColumn { column: "lat" }),
        "{e}"
    );
    let e = rpl("lat,lon,LAT\n1,2,3\n").unwrap_err();
    assert!(
        matches!(e, RouteFileError::DuplicateColumn { column: "lat" }),
        "{e}"
    );
}

#[test]
fn rpl_unparseable_cells_name_row_and_column() {
    let cases = [
        ("lat,lon\n1,2\n1.5,abc\n", 3, "lon", "not a number"),
        ("lat,lon\n1,2\n,3\n", 3, "lat", "empty"),
        (
            "lat,lon\n1,2\n3,4\n50 30.0 E,1\n",
            4,
            "lat",
            "a latitude's hemisphere letter is N or S",
        ),
        (
            "lat,lon\n1,2\n50 61.0 N,1\n",
            3,
            "lat",
            "minutes must lie in [0, 60)",
        ),
        (
            "lat,lon\n1,2\n50 30.0,1\n",
            3,
            "lat",
            "degrees and minutes need a hemisphere letter",
        ),
        ("lat,lon\n1,2\n1,inf\n", 3, "lon", "not a finite number"),
        ("lat,lon,kp_km\n1,2,0\n1,3,x\n", 3, "kp_km", "not a number"),
        (
            "lat,lon,course_deg\n1,2,361\n1,3,\n",
            2,
            "course_deg",
            "outside 0 to 360 degrees",
        ),
        (
            "lat,lon,slack_pct\n1,2,-1\n1,3,\n",
            2,
            "slack_pct",
            "negative",
        ),
        (
            "lat,lon,burial_m\n1,2,NaN\n1,3,\n",
            2,
            "burial_m",
            "not a finite number",
        ),
    ];
    for (text, line, column, why) in cases {
        match rpl(text).unwrap_err() {
            RouteFileError::BadCell { place, reason, .. } => {
                assert_eq!(place, rpl_cell(line, column), "{text}");
                assert_eq!(reason, why, "{text}");
            }
            other => panic!("{text}: {other}"),
        }
    }
    let e = rpl("lat,lon\n1,2\n1.5,abc\n").unwrap_err();
    assert_eq!(
        e.to_string(),
        "line 3, column `lon`: cannot read \"abc\": not a number"
    );
}

#[test]
fn rpl_nan_and_out_of_range_coordinates() {
    // NaN in a coordinate cell: unreadable ("NaN" ends in a hemisphere-like letter).
    assert!(matches!(
        rpl("lat,lon\n1,2\n1,NaN\n").unwrap_err(),
        RouteFileError::BadCell { .. }
    ));
    let cases = [
        ("lat,lon\n1,2\n91,2\n", 3, Error::LatitudeOutOfRange),
        ("lat,lon\n1,2\n90 30.0 S,2\n", 3, Error::LatitudeOutOfRange),
        ("lat,lon\n1,-180.5\n1,2\n", 2, Error::LongitudeOutOfRange),
    ];
    for (text, line, expected) in cases {
        match rpl(text).unwrap_err() {
            RouteFileError::Coordinate { place, source } => {
                assert_eq!(place, Place::Rpl { line, column: None }, "{text}");
                assert_eq!(source, expected, "{text}");
            }
            other => panic!("{text}: {other}"),
        }
    }
    assert_eq!(
        rpl("lat,lon\n1,2\n91,2\n").unwrap_err().to_string(),
        "line 3: a latitude lies beyond +/-90 degrees"
    );
}

#[test]
fn rpl_too_few_points_repeated_point_and_kp() {
    assert!(matches!(
        rpl("lat,lon\n").unwrap_err(),
        RouteFileError::TooFewPoints { count: 0 }
    ));
    assert!(matches!(
        rpl("lat,lon\n1,2\n").unwrap_err(),
        RouteFileError::TooFewPoints { count: 1 }
    ));
    let e = rpl("lat,lon\n1,2\n1,3\n1,3\n1,4\n").unwrap_err();
    assert!(
        matches!(
            e,
            RouteFileError::RepeatedPoint {
                place: Place::Rpl {
                    line: 4,
                    column: None
                }
            }
        ),
        "{e}"
    );
    assert_eq!(e.to_string(), "line 4: the point repeats the one before it");
    // The same position written in two forms is still the same point.
    let e = rpl("lat,lon\n50.5,2\n50 30.000 N,2\n").unwrap_err();
    assert!(matches!(e, RouteFileError::RepeatedPoint { .. }), "{e}");
    // A point a metre away is a different point.
    assert!(rpl("lat,lon\n50.5,2\n50.50001,2\n").is_ok());
    let e = rpl("lat,lon,kp_km\n1,2,0\n1,3,5\n1,4,4\n").unwrap_err();
    assert!(
        matches!(
            e,
            RouteFileError::KpDecreases {
                place: Place::Rpl { line: 4, .. }
            }
        ),
        "{e}"
    );
}

#[test]
fn rpl_malformed_csv_and_missing_file() {
    let e = rpl("lat,lon\n1,2\n3,4,5\n").unwrap_err();
    assert!(
        matches!(e, RouteFileError::Csv { line: Some(3), .. }),
        "{e}"
    );
    let e = read_rpl(Path::new("/nonexistent/route.csv")).unwrap_err();
    assert!(matches!(e, RouteFileError::Io { .. }), "{e}");
    assert!(
        e.to_string()
            .starts_with("cannot read /nonexistent/route.csv")
    );
    let e = read_route(Path::new("route.kml")).unwrap_err();
    assert!(matches!(e, RouteFileError::UnknownFormat { .. }), "{e}");
}

const LINE: &str = r#"{"type":"LineString","coordinates":[[-4.0,50.0],[-3.9,50.1,-120.0]]}"#;

#[test]
fn geojson_geometry_feature_and_collection() {
    let route = parse_geojson(LINE).unwrap();
    // [lon, lat] order.
    assert_eq!(
        (route.points[0].lat_deg, route.points[0].lon_deg),
        (50.0, -4.0)
    );
    assert_eq!(
        (route.points[1].lat_deg, route.points[1].lon_deg),
        (50.1, -3.9)
    );
    let feature = format!(r#"{{"type":"Feature","properties":null,"geometry":{LINE}}}"#);
    assert_eq!(parse_geojson(&feature).unwrap(), route);
    let point =
        r#"{"type":"Feature","properties":{},"geometry":{"type":"Point","coordinates":[0,0]}}"#;
    let collection = format!(r#"{{"type":"FeatureCollection","features":[{point},{feature}]}}"#);
    assert_eq!(parse_geojson(&collection).unwrap(), route);
}

#[test]
fn geojson_multilinestring_joins_its_parts() {
    let multi = r#"{"type":"MultiLineString","coordinates":[
        [[0.0,0.0],[0.0,0.1]], [[0.0,0.1],[0.1,0.1]], [[0.2,0.1],[0.3,0.1]]]}"#;
    let route = parse_geojson(multi).unwrap();
    let lons: Vec<f64> = route.points.iter().map(|p| p.lon_deg).collect();
    // The shared end of the first two parts appears once; the gap before the third stays.
    assert_eq!(lons, [0.0, 0.0, 0.1, 0.2, 0.3]);
}

#[test]
fn geojson_errors_name_the_position() {
    let e = parse_geojson("{ not json").unwrap_err();
    assert!(matches!(e, RouteFileError::GeoJson { .. }), "{e}");
    let e = parse_geojson(r#"{"type":"Point","coordinates":[1,2]}"#).unwrap_err();
    assert_eq!(
        e.to_string(),
        "expected one LineString or MultiLineString, found a Point"
    );
    let e = parse_geojson(r#"{"type":"Feature","properties":{},"geometry":null}"#).unwrap_err();
    assert!(matches!(e, RouteFileError::NotOneLine { .. }), "{e}");
    let two = format!(
        r#"{{"type":"FeatureCollection","features":[
            {{"type":"Feature","properties":{{}},"geometry":{LINE}}},
            {{"type":"Feature","properties":{{}},"geometry":{LINE}}}]}}"#
    );
    assert!(matches!(
        parse_geojson(&two).unwrap_err(),
        RouteFileError::NotOneLine { .. }
    ));
    let e = parse_geojson(r#"{"type":"LineString","coordinates":[[1,2]]}"#).unwrap_err();
    assert!(
        matches!(e, RouteFileError::TooFewPoints { count: 1 }),
        "{e}"
    );
    // Latitude and longitude swapped (a classic): 120 is no latitude.
    let e = parse_geojson(
        r#"{"type":"MultiLineString","coordinates":[[[1,2],[3,4]],[[30,120],[31,121]]]}"#,
    )
    .unwrap_err();
    match e {
        RouteFileError::Coordinate { place, source } => {
            assert_eq!(
                place,
                Place::GeoJson {
                    line_string: 1,
                    position: 0
                }
            );
            assert_eq!(source, Error::LatitudeOutOfRange);
        }
        other => panic!("{other}"),
    }
    let e = parse_geojson(r#"{"type":"LineString","coordinates":[[1,2],[200,2]]}"#).unwrap_err();
    assert_eq!(
        e.to_string(),
        "line string 0, position 1: a longitude lies beyond +/-180 degrees"
    );
    let e =
        parse_geojson(r#"{"type":"LineString","coordinates":[[1,2],[1,2],[3,4]]}"#).unwrap_err();
    assert_eq!(
        e.to_string(),
        "line string 0, position 1: the point repeats the one before it"
    );
}

#[test]
fn a_route_too_wide_for_one_projection_is_reported() {
    let wide = rpl("lat,lon\n0,0\n0,3\n").unwrap();
    match wide.to_local().unwrap_err() {
        RouteFileError::Projection(source) => assert_eq!(source, Error::RouteTooWide),
        other => panic!("{other}"),
    }
}
