//! Calls every geodesy entry point that carries `#[no_panic]`, so that a release build with
//! the `no-panic` feature links them and fails if the compiler cannot prove one
//! panic-free:
//!
//! ```text
//! CARGO_PROFILE_RELEASE_LTO=fat CARGO_PROFILE_RELEASE_CODEGEN_UNITS=1 \
//!   cargo test --release -p cable-frame --features no-panic --test geodesy_no_panic
//! ```
//!
//! Without the feature these are ordinary tests of the same calls.

use std::hint::black_box;

use cable_frame::geodesy::{Ecef, Geodetic, LocalNed, RouteProjection, TransverseMercator};
use nalgebra::{Point2, Vector3};

#[test]
fn geodesy_entry_points_link_without_panics() {
    let a = Geodetic::from_degrees(black_box(50.3), black_box(-4.2), 0.0).unwrap();
    let b = Geodetic::try_new(black_box(0.879), black_box(-0.07), black_box(-50.0)).unwrap();
    let e = b.to_ecef();
    let back = Ecef::try_new(black_box(e.as_vector().x), e.as_vector().y, e.as_vector().z)
        .unwrap()
        .to_geodetic()
        .unwrap();
    assert!((back.height_m() + 50.0).abs() < 1e-6);
    let ned = LocalNed::new(a);
    let v = ned.ned_of(&b);
    let v2 = ned.ned_of_ecef(&e);
    assert!((v - v2).norm() < 1e-9);
    assert!(
        ned.ecef_of_ned(&black_box(Vector3::new(1.0, 2.0, 3.0)))
            .is_ok()
    );
    assert!(ned.geodetic_of(&v).is_ok());
    let tm = TransverseMercator::try_new(black_box(-0.07), 1.0).unwrap();
    let xy = tm.forward(&a).unwrap();
    assert!(tm.inverse(&xy).is_ok() && tm.factors(&a).is_ok());
    let route = black_box([a, b]);
    let proj = RouteProjection::for_route(&route).unwrap();
    let local = proj.to_local(&b).unwrap();
    assert!(proj.to_geodetic(&local).is_ok());
    assert!(proj.factors(&b).is_ok());
    assert!(proj.grid_heading_rad(&b, black_box(1.0)).is_ok());
    assert!(
        proj.to_geodetic(&black_box(Point2::new(f64::NAN, 0.0)))
            .is_err()
    );
}
