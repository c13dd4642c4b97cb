//! Edge cases of the geodesy module: every rejected input, the poles, the antimeridian,
//! the centre of the Earth, and the meridian convergence's sign.

use core::f64::consts::{FRAC_PI_2, PI};

use cable_frame::Error;
use cable_frame::geodesy::{Ecef, Geodetic, LocalNed, RouteProjection, TransverseMercator, wgs84};
use nalgebra::{Point2, Vector3};

const BAD: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

#[test]
fn non_finite_input_is_rejected_everywhere() {
    let ok = Geodetic::from_degrees(10.0, 20.0, 0.0).unwrap();
    let tm = TransverseMercator::try_new(0.0, 1.0).unwrap();
    let route = RouteProjection::for_route(&[ok, Geodetic::from_degrees(10.1, 20.0, 0.0).unwrap()])
        .unwrap();
    let ned = LocalNed::new(ok);
    for bad in BAD {
        assert_eq!(Geodetic::from_degrees(bad, 0.0, 0.0), Err(Error::NonFinite));
        assert_eq!(Geodetic::from_degrees(0.0, bad, 0.0), Err(Error::NonFinite));
        assert_eq!(Geodetic::from_degrees(0.0, 0.0, bad), Err(Error::NonFinite));
        assert_eq!(Geodetic::try_new(bad, 0.0, 0.0), Err(Error::NonFinite));
        assert_eq!(ok.with_height(bad), Err(Error::NonFinite));
        assert_eq!(Ecef::try_new(bad, 0.0, 0.0), Err(Error::NonFinite));
        assert_eq!(Ecef::try_new(0.0, 0.0, bad), Err(Error::NonFinite));
        assert_eq!(TransverseMercator::try_new(bad, 1.0), Err(Error::NonFinite));
        assert_eq!(TransverseMercator::try_new(0.0, bad), Err(Error::NonFinite));
        assert_eq!(tm.inverse(&Point2::new(bad, 0.0)), Err(Error::NonFinite));
        assert_eq!(tm.inverse(&Point2::new(0.0, bad)), Err(Error::NonFinite));
        assert_eq!(
            route.to_geodetic(&Point2::new(bad, 0.0)),
            Err(Error::NonFinite)
        );
        assert_eq!(route.grid_heading_rad(&ok, bad), Err(Error::NonFinite));
        assert_eq!(
            ned.ecef_of_ned(&Vector3::new(0.0, bad, 0.0)),
            Err(Error::NonFinite)
        );
        assert_eq!(
            ned.geodetic_of(&Vector3::new(0.0, 0.0, bad)),
            Err(Error::NonFinite)
        );
    }
}

#[test]
fn out_of_range_angles_are_rejected_not_wrapped() {
    for lat in [90.000_001, -90.000_001, 180.0] {
        assert_eq!(
            Geodetic::from_degrees(lat, 0.0, 0.0),
            Err(Error::LatitudeOutOfRange)
        );
    }
    for lon in [180.000_001, -180.000_001, 360.0] {
        assert_eq!(
            Geodetic::from_degrees(0.0, lon, 0.0),
            Err(Error::LongitudeOutOfRange)
        );
    }
    assert_eq!(
        Geodetic::try_new(FRAC_PI_2 + 1e-12, 0.0, 0.0),
        Err(Error::LatitudeOutOfRange)
    );
    assert_eq!(
        Geodetic::try_new(0.0, -PI - 1e-12, 0.0),
        Err(Error::LongitudeOutOfRange)
    );
    assert_eq!(
        TransverseMercator::try_new(4.0, 1.0),
        Err(Error::LongitudeOutOfRange)
    );
    assert_eq!(
        TransverseMercator::try_new(0.0, 0.5),
        Err(Error::ScaleOutOfRange)
    );
    // The limits themselves are valid.
    for (lat, lon) in [(90.0, 180.0), (-90.0, -180.0)] {
        let p = Geodetic::from_degrees(lat, lon, 0.0).unwrap();
        assert!(p.lat_rad().abs() <= FRAC_PI_2 && p.lon_rad().abs() <= PI);
    }
}

#[test]
fn poles_and_the_centre_of_the_earth() {
    for (lat, z) in [(90.0, wgs84::B_M), (-90.0, -wgs84::B_M)] {
        let pole = Geodetic::from_degrees(lat, 37.0, 0.0).unwrap();
        let e = pole.to_ecef();
        assert!((e.as_vector().z - z).abs() < 1e-8);
        assert!(e.as_vector().xy().norm() < 1e-9);
        let back = e.to_geodetic().unwrap();
        assert!((back.lat_deg() - lat).abs() < 1e-12 && back.height_m().abs() < 1e-8);
        // Exactly on the axis.
        let on_axis = Ecef::try_new(0.0, 0.0, z + 100.0 * z.signum())
            .unwrap()
            .to_geodetic()
            .unwrap();
        assert_eq!(on_axis.lat_deg(), lat);
        assert!((on_axis.height_m() - 100.0).abs() < 1e-8);
    }
    // The centre: the foot of the normal is a pole, the height -b.
    let centre = Ecef::try_new(0.0, 0.0, 0.0).unwrap().to_geodetic().unwrap();
    assert!((centre.height_m() + wgs84::B_M).abs() < 1e-6, "{centre:?}");
    // On the equatorial plane inside the evolute of the meridian ellipse (the 0/0 branch):
    // the nearest surface point is off the equator, and the height is negative.
    let inside = Ecef::try_new(1000.0, 0.0, 0.0)
        .unwrap()
        .to_geodetic()
        .unwrap();
    assert!(
        inside.lat_rad() > 1.0 && inside.height_m() < -6.3e6,
        "{inside:?}"
    );
    let back = inside.to_ecef();
    assert!((back.as_vector() - Vector3::new(1000.0, 0.0, 0.0)).norm() < 1e-6);
    // Far beyond anything physical the squares overflow: an error, not a NaN position.
    assert_eq!(
        Ecef::try_new(1e200, 0.0, 0.0).unwrap().to_geodetic(),
        Err(Error::NonFinite)
    );
}

#[test]
fn transverse_mercator_at_the_pole_and_beyond_it() {
    let tm = TransverseMercator::try_new(0.0, 1.0).unwrap();
    let pole = tm
        .forward(&Geodetic::from_degrees(90.0, 123.0, 0.0).unwrap())
        .unwrap();
    assert!(pole.y.abs() < 1e-9);
    // The quarter meridian of WGS84, 10,001,965.729 m.
    assert!((pole.x - 10_001_965.729_3).abs() < 1e-3, "{pole}");
    // A point just over the pole on the far meridian maps beyond the pole, on the axis.
    let far = tm
        .forward(&Geodetic::from_degrees(89.0, 180.0, 0.0).unwrap())
        .unwrap();
    assert!(far.x > pole.x && far.y.abs() < 1e-6);
    let back = tm.inverse(&far).unwrap();
    assert!((back.lat_deg() - 89.0).abs() < 1e-12 && (back.lon_deg().abs() - 180.0).abs() < 1e-9);
    // The pole's inverse.
    let p = tm.inverse(&pole).unwrap();
    assert!((p.lat_deg() - 90.0).abs() < 1e-12);
}

#[test]
fn points_far_from_the_central_meridian_are_refused() {
    let tm = TransverseMercator::try_new(0.0, 1.0).unwrap();
    let far = Geodetic::from_degrees(0.0, 10.0, 0.0).unwrap(); // 1,113 km east
    assert_eq!(tm.forward(&far), Err(Error::OutsideProjection));
    assert_eq!(tm.factors(&far), Err(Error::OutsideProjection));
    assert_eq!(
        tm.forward(&Geodetic::from_degrees(0.0, 90.0, 0.0).unwrap()),
        Err(Error::OutsideProjection)
    );
    assert_eq!(
        tm.inverse(&Point2::new(0.0, 1.1e6)),
        Err(Error::OutsideProjection)
    );
    assert_eq!(
        tm.inverse(&Point2::new(2.1e7, 0.0)),
        Err(Error::OutsideProjection)
    );
}

#[test]
fn route_projection_rejects_what_it_cannot_bound() {
    let a = Geodetic::from_degrees(0.0, 0.0, 0.0).unwrap();
    assert_eq!(RouteProjection::for_route(&[]), Err(Error::TooFewPoints));
    assert_eq!(RouteProjection::for_route(&[a]), Err(Error::TooFewPoints));
    // 300 km east-west on the equator: beyond 1e-4.
    let b = Geodetic::from_degrees(0.0, 2.7, 0.0).unwrap();
    assert_eq!(
        RouteProjection::for_route(&[a, b]),
        Err(Error::RouteTooWide)
    );
    // 200 km is fine, and the same length north-south has no distortion at all.
    let c = Geodetic::from_degrees(0.0, 1.8, 0.0).unwrap();
    let ew = RouteProjection::for_route(&[a, c]).unwrap();
    assert!(ew.max_scale_error() > 5e-5 && ew.max_scale_error() < 1e-4);
    let d = Geodetic::from_degrees(1.8, 0.0, 0.0).unwrap();
    assert!(
        RouteProjection::for_route(&[a, d])
            .unwrap()
            .max_scale_error()
            < 1e-15
    );
    // Two points symmetric about the central meridian: the scale error lies between them,
    // at the meridian, and is still counted.
    let w = Geodetic::from_degrees(0.0, -1.35, 0.0).unwrap();
    let e = Geodetic::from_degrees(0.0, 1.35, 0.0).unwrap();
    assert_eq!(
        RouteProjection::for_route(&[w, e]),
        Err(Error::RouteTooWide)
    );
    // Coincident points are a valid (if degenerate) projection.
    assert!(RouteProjection::for_route(&[a, a]).is_ok());
}

#[test]
fn route_across_the_antimeridian() {
    let west = Geodetic::from_degrees(-17.0, 179.5, 0.0).unwrap();
    let east = Geodetic::from_degrees(-17.0, -179.5, 0.0).unwrap();
    let proj = RouteProjection::for_route(&[west, east]).unwrap();
    assert!((proj.projection().lon0_rad().abs() - PI).abs() < 1e-9);
    let p = proj.to_local(&east).unwrap();
    // About 106 km east, nearly along a parallel.
    assert!((p.y - 106_465.0).abs() < 100.0 && p.x.abs() < 200.0, "{p}");
    let back = proj.to_geodetic(&p).unwrap();
    assert!((back.lon_deg() + 179.5).abs() < 1e-12);
}

/// Convergence: grid north lies clockwise of true north east of the central meridian in
/// the northern hemisphere, and counter-clockwise in the southern one; a true heading along
/// a meridian becomes the grid direction of that meridian's image.
#[test]
fn meridian_convergence_sign_and_heading_conversion() {
    let proj = RouteProjection::for_route(&[
        Geodetic::from_degrees(70.0, 0.0, 0.0).unwrap(),
        Geodetic::from_degrees(70.0, 4.0, 0.0).unwrap(),
    ])
    .unwrap();
    let east_of_cm = Geodetic::from_degrees(70.0, 4.0, 0.0).unwrap();
    let gamma = proj.convergence_rad(&east_of_cm).unwrap();
    // Spherical value atan(tan(dlon) sin(lat)) with dlon = 2 degrees.
    let spherical = libm::atan(libm::tan(2f64.to_radians()) * libm::sin(70f64.to_radians()));
    assert!(
        gamma > 0.0 && (gamma - spherical).abs() < 1e-4,
        "{gamma} {spherical}"
    );
    // Walk 10 m true north from that point: its grid heading is -gamma.
    let a = proj.to_local(&east_of_cm).unwrap();
    let b = proj
        .to_local(&Geodetic::from_degrees(70.0 + 10.0 / 111_650.0, 4.0, 0.0).unwrap())
        .unwrap();
    let grid_heading = libm::atan2(b.y - a.y, b.x - a.x);
    let converted = proj.grid_heading_rad(&east_of_cm, 0.0).unwrap();
    assert!(
        (grid_heading - converted).abs() < 1e-6,
        "{grid_heading} {converted}"
    );
    let south = Geodetic::from_degrees(-70.0, 4.0, 0.0).unwrap();
    assert!(proj.projection().factors(&south).unwrap().convergence_rad < 0.0);
}
