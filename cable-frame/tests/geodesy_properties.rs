//! Property tests of the geodesy module: round trips geodetic -> ECEF -> geodetic,
//! geodetic -> local NED -> geodetic, and transverse Mercator forward -> inverse, with the
//! error budgets stated in the docs; and the invariants of the route projection.

use core::f64::consts::PI;

use cable_frame::geodesy::{Geodetic, LocalNed, RouteProjection, TransverseMercator};
use proptest::prelude::*;

/// Ground distance between two close positions, metres (local Euclidean approximation).
fn gap_m(a: &Geodetic, b: &Geodetic) -> f64 {
    let r = 6_378_137.0;
    let dlat = (a.lat_rad() - b.lat_rad()) * r;
    let dlon = libm::remainder(a.lon_rad() - b.lon_rad(), 2.0 * PI) * r * libm::cos(a.lat_rad());
    libm::hypot(dlat, dlon)
}

/// Anywhere on Earth, from 11 km below the ellipsoid to 10 km above.
fn near_surface() -> impl Strategy<Value = Geodetic> {
    (-90.0..=90.0, -180.0..=180.0, -11_000.0..10_000.0)
        .prop_map(|(lat, lon, h)| Geodetic::from_degrees(lat, lon, h).unwrap())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(miri) { 1 } else { 2000 }))]

    #[test]
    fn geodetic_ecef_round_trip(p in near_surface()) {
        let back = p.to_ecef().to_geodetic().unwrap();
        prop_assert!(gap_m(&back, &p) < 5e-9, "{}", gap_m(&back, &p));
        prop_assert!((back.height_m() - p.height_m()).abs() < 5e-9);
    }

    /// Far from the surface (up to the Moon's distance) the inverse stays closed form and
    /// exact up to rounding of the larger coordinates.
    #[test]
    fn geodetic_ecef_round_trip_far_out(
        lat in -90.0..=90.0f64, lon in -180.0..=180.0f64, h in 1e4..4e8f64,
    ) {
        let p = Geodetic::from_degrees(lat, lon, h).unwrap();
        let back = p.to_ecef().to_geodetic().unwrap();
        let scale = (6.4e6 + h) * f64::EPSILON;
        prop_assert!((back.height_m() - h).abs() < 8.0 * scale);
        prop_assert!((back.lat_rad() - p.lat_rad()).abs() * (6.4e6 + h) < 8.0 * scale);
    }

    #[test]
    fn geodetic_ned_round_trip(
        origin in near_surface(),
        north in -200e3..200e3f64, east in -200e3..200e3f64, down in -1e4..1e4f64,
    ) {
        let frame = LocalNed::new(origin);
        let ned = nalgebra::Vector3::new(north, east, down);
        let p = frame.geodetic_of(&ned).unwrap();
        prop_assert!((frame.ned_of(&p) - ned).norm() < 1e-8);
    }

    #[test]
    fn transverse_mercator_round_trip(
        lon0 in -180.0..=180.0f64, k0 in 0.9996..=1.0f64,
        lat in -90.0..=90.0f64, east_km in -900.0..900.0f64,
    ) {
        // A point `east_km` (roughly) from the central meridian.
        let c = libm::cos(lat.to_radians()).max(1e-6);
        let dlon = (east_km / (111.32 * c)).clamp(-179.0, 179.0);
        let lon = libm::remainder(lon0 + dlon, 360.0);
        let tm = TransverseMercator::try_new(lon0.to_radians(), k0).unwrap();
        let p = Geodetic::from_degrees(lat, lon, 0.0).unwrap();
        if let Ok(xy) = tm.forward(&p) {
            let back = tm.inverse(&xy).unwrap();
            prop_assert!(gap_m(&back, &p) < 1e-8, "{}", gap_m(&back, &p));
            prop_assert!((tm.forward(&back).unwrap() - xy).norm() < 1e-8);
        }
    }

    /// A two-point route up to 250 km long anywhere: the first point is the origin, the
    /// plane inverts back onto the route, the scale at every route point is within the
    /// stated bound, and the bound is within the accepted maximum.
    #[test]
    fn route_projection_invariants(
        lat in -89.0..=89.0f64, lon in -180.0..=180.0f64,
        azimuth in 0.0..360.0f64, length_km in 1.0..250.0f64,
    ) {
        let start = Geodetic::from_degrees(lat, lon, 0.0).unwrap();
        // Step off along the local tangent plane: a valid position some 1-250 km away.
        let ned = LocalNed::new(start);
        let (s, c) = libm::sincos(azimuth.to_radians());
        let end = ned
            .geodetic_of(&nalgebra::Vector3::new(length_km * 1e3 * c, length_km * 1e3 * s, 0.0))
            .unwrap()
            .with_height(0.0)
            .unwrap();
        let route = [start, end];
        let proj = RouteProjection::for_route(&route).unwrap();
        prop_assert!(proj.max_scale_error() <= RouteProjection::MAX_SCALE_ERROR);
        prop_assert!(proj.to_local(&start).unwrap().coords.norm() < 1e-6);
        // The leg's mid-point in the plane, where the scale is lowest if it crosses the
        // central meridian.
        let mid = nalgebra::center(
            &proj.to_local(&start).unwrap(),
            &proj.to_local(&end).unwrap(),
        );
        let mid = proj.to_geodetic(&mid).unwrap();
        let k_mid = proj.factors(&mid).unwrap().scale;
        prop_assert!((k_mid - 1.0).abs() <= proj.max_scale_error() + 1e-9);
        for p in &route {
            let k = proj.factors(p).unwrap().scale;
            prop_assert!((k - 1.0).abs() <= proj.max_scale_error() + 1e-15);
            let back = proj.to_geodetic(&proj.to_local(p).unwrap()).unwrap();
            prop_assert!(gap_m(&back, p) < 1e-8);
        }
    }
}
