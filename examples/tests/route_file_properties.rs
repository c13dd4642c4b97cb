//! Property tests of the route file reader: arbitrary input never panics, and a route
//! written as an RPL in either coordinate form reads back to the same positions.

use std::fmt::Write as _;
use std::io::Cursor;

use cable_survey::route_file::{parse_geojson, parse_rpl};
use proptest::prelude::*;

/// Degrees and minutes with a hemisphere letter, minutes to `decimals` places.
fn ddm(value: f64, pos: char, neg: char, decimals: usize) -> String {
    let hemi = if value < 0.0 { neg } else { pos };
    let total_min =
        (value.abs() * 60.0 * 10f64.powi(decimals as i32)).round() / 10f64.powi(decimals as i32);
    let deg = (total_min / 60.0).floor();
    let min = total_min - deg * 60.0;
    format!("{deg:.0} {min:.decimals$} {hemi}")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,200}") {
        let _ = parse_rpl(Cursor::new(text.as_bytes()));
        let _ = parse_geojson(&text);
        let with_header = format!("lat,lon,kp_km,course_deg\n{text}");
        let _ = parse_rpl(Cursor::new(with_header.as_bytes()));
    }

    #[test]
    fn arbitrary_cells_never_panic(
        cells in proptest::collection::vec("[-+ 0-9.eENSWnaif]{0,12}", 2..12),
    ) {
        let mut csv = String::from("lat,lon,kp_km,slack_pct\n");
        for pair in cells.chunks(2) {
            let _ = writeln!(csv, "{},{},,", pair[0], pair.get(1).map_or("", String::as_str));
        }
        let _ = parse_rpl(Cursor::new(csv.as_bytes()));
    }

    /// Points spaced at least a kilometre apart, written in decimal degrees and in degrees
    /// and minutes (to 0.0001', 0.19 m at most), read back within that rounding.
    #[test]
    fn rpl_round_trip(
        start_lat in -80.0..80.0f64, start_lon in -179.0..179.0f64,
        steps in proptest::collection::vec((0.01..0.1f64, 0.01..0.1f64), 1..8),
    ) {
        let mut points = vec![(start_lat, start_lon)];
        for (dlat, dlon) in steps {
            let (lat, lon) = *points.last().unwrap();
            points.push(((lat + dlat).min(90.0), (lon + dlon).min(180.0)));
        }
        let mut decimal = String::from("lat,lon\n");
        let mut minutes = String::from("lon,lat\n");
        for &(lat, lon) in &points {
            let _ = writeln!(decimal, "{lat},{lon}");
            let _ = writeln!(minutes, "{},{}", ddm(lon, 'E', 'W', 4), ddm(lat, 'N', 'S', 4));
        }
        let a = parse_rpl(Cursor::new(decimal.as_bytes())).unwrap();
        let b = parse_rpl(Cursor::new(minutes.as_bytes())).unwrap();
        prop_assert_eq!(a.points.len(), points.len());
        for ((p, q), &(lat, lon)) in a.points.iter().zip(&b.points).zip(&points) {
            prop_assert_eq!((p.lat_deg, p.lon_deg), (lat, lon));
            prop_assert!((q.lat_deg - lat).abs() <= 0.5e-4 / 60.0 + 1e-12);
            prop_assert!((q.lon_deg - lon).abs() <= 0.5e-4 / 60.0 + 1e-12);
        }
    }
}
