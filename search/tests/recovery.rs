//! Return to route: the hysteresis, the normal heading on sloped routes, a closed-loop
//! return, and edge cases.

mod common;

use cable_frame::CablePoint;
use cable_search::{
    Corridor, Error, ReturnConfig, ReturnToRoute, SampledCorridor, UniformCorridor,
};
use common::Vehicle;
use core::f64::consts::FRAC_PI_2;
use proptest::prelude::*;

#[test]
fn hysteresis_enters_beyond_the_threshold_and_leaves_inside() {
    let corridor = UniformCorridor::try_new(0.0, 100.0, 2.0, 5.0).unwrap();
    let mut r = ReturnToRoute::new(ReturnConfig::paper_trial());
    let at = |y: f64| CablePoint::new(50.0, y);
    // Inside, and outside but within the threshold: no return.
    for y in [2.0, 7.0, 10.0, 16.9, -12.9] {
        assert!(r.update(&corridor, at(y)).unwrap().is_none(), "y = {y}");
        assert!(!r.is_active());
    }
    // Beyond sigma + threshold = 15 m from the centre (y = 17.1): return.
    let cmd = r.update(&corridor, at(17.1)).unwrap().unwrap();
    assert!((cmd.heading_rad + FRAC_PI_2).abs() < 1e-12);
    assert!((cmd.offset_m - 15.1).abs() < 1e-12);
    assert!((cmd.excess_m - 10.1).abs() < 1e-12);
    // Still returning anywhere outside the envelope, even inside the threshold.
    for y in [16.0, 12.0, 7.1] {
        assert!(r.update(&corridor, at(y)).unwrap().is_some(), "y = {y}");
    }
    // Back inside: done.
    assert!(r.update(&corridor, at(6.9)).unwrap().is_none());
    assert!(!r.is_active());
    // The other side, heading along +y_c.
    let cmd = r.update(&corridor, at(-14.0)).unwrap().unwrap();
    assert!((cmd.heading_rad - FRAC_PI_2).abs() < 1e-12);
    r.reset();
    assert!(!r.is_active());
}

#[test]
fn zero_threshold_returns_as_soon_as_outside() {
    let corridor = UniformCorridor::try_new(0.0, 100.0, 0.0, 5.0).unwrap();
    let mut r = ReturnToRoute::new(ReturnConfig::try_new(0.0).unwrap());
    assert!(
        r.update(&corridor, CablePoint::new(1.0, 5.0))
            .unwrap()
            .is_none()
    );
    assert!(
        r.update(&corridor, CablePoint::new(1.0, 5.001))
            .unwrap()
            .is_some()
    );
}

#[test]
fn closed_loop_return_ends_inside_near_the_normal_foot() {
    // A route at 20 degrees to x_c; the vehicle 30 m off it returns along the normal.
    let slope = 20f64.to_radians().tan();
    let nodes = [
        CablePoint::new(0.0, 0.0),
        CablePoint::new(200.0, 200.0 * slope),
    ];
    let widths = [5.0, 5.0];
    let corridor = SampledCorridor::try_new(&nodes, &widths).unwrap();
    let mut r = ReturnToRoute::new(ReturnConfig::paper_trial());
    let mut v = Vehicle::new(100.0, 100.0 * slope + 30.0, 0.0, 0.5);
    let start = v.position();
    let mut steps = 0;
    while let Some(cmd) = r.update(&corridor, v.position()).unwrap() {
        v.step(cmd.heading_rad, 0.1);
        steps += 1;
        assert!(steps < 10_000);
    }
    let c = corridor.centre_m(v.x_m).unwrap();
    assert!((v.y_m - c).abs() <= 5.0);
    // The perpendicular distance from the route was 30 cos(20 deg); the vehicle stops
    // 5 cos(20 deg) (envelope edge, measured laterally) short of it, along the normal.
    let travelled = (v.x_m - start.along_m).hypot(v.y_m - start.normal_m);
    let cos = 20f64.to_radians().cos();
    assert!(
        (travelled - 25.0 * cos).abs() < 0.06,
        "travelled {travelled}"
    );
    // The path was normal to the route: displacement . route direction = 0.
    let along = (v.x_m - start.along_m) * cos + (v.y_m - start.normal_m) * 20f64.to_radians().sin();
    assert!(along.abs() < 1e-9);
}

#[test]
fn invalid_inputs() {
    assert_eq!(ReturnConfig::try_new(-1.0), Err(Error::InvalidThreshold));
    assert_eq!(ReturnConfig::try_new(f64::NAN), Err(Error::NonFinite));
    assert_eq!(ReturnConfig::try_new(f64::INFINITY), Err(Error::NonFinite));
    let c = ReturnConfig::paper_trial();
    assert_eq!(c.with_tangent_baseline_m(0.0), Err(Error::InvalidThreshold));
    assert_eq!(
        c.with_tangent_baseline_m(-2.0),
        Err(Error::InvalidThreshold)
    );
    assert_eq!(c.with_tangent_baseline_m(f64::NAN), Err(Error::NonFinite));

    let corridor = UniformCorridor::try_new(0.0, 100.0, 0.0, 5.0).unwrap();
    let mut r = ReturnToRoute::new(c);
    r.update(&corridor, CablePoint::new(50.0, 40.0))
        .unwrap()
        .unwrap();
    let before = r;
    assert_eq!(
        r.update(&corridor, CablePoint::new(f64::NAN, 0.0)),
        Err(Error::NonFinite)
    );
    assert_eq!(
        r.update(&corridor, CablePoint::new(0.0, f64::NEG_INFINITY)),
        Err(Error::NonFinite)
    );
    assert_eq!(
        r.update(&corridor, CablePoint::new(-1.0, 0.0)),
        Err(Error::OutsideCorridor)
    );
    assert_eq!(r, before);
    assert!(r.is_active());
}

proptest! {
    /// On a straight sloped route the heading is normal to it and points towards it, and
    /// the target lies on the route.
    #[test]
    fn heading_is_normal_to_the_route_and_towards_it(
        angle in -1.2f64..1.2,
        y0 in -50.0f64..50.0,
        x in 0.0f64..100.0,
        offset in prop_oneof![-80.0f64..-16.0, 16.0f64..80.0],
        sigma in 0.0f64..6.0,
    ) {
        let slope = angle.tan();
        let nodes = [CablePoint::new(0.0, y0), CablePoint::new(100.0, y0 + 100.0 * slope)];
        let widths = [sigma, sigma];
        let corridor = SampledCorridor::try_new(&nodes, &widths).unwrap();
        let mut r = ReturnToRoute::new(ReturnConfig::paper_trial());
        let c = corridor.centre_m(x).unwrap();
        let cmd = r.update(&corridor, CablePoint::new(x, c + offset)).unwrap().unwrap();
        let (hs, hc) = cmd.heading_rad.sin_cos();
        let (ts, tc) = angle.sin_cos();
        prop_assert!((hc * tc + hs * ts).abs() < 1e-9, "not normal");
        prop_assert!((cmd.route_angle_rad - angle).abs() < 1e-9);
        // Lateral component of the heading opposes the offset.
        prop_assert!(hs * offset.signum() < 0.0);
        // The target is the foot on the route, along the heading.
        let ct = corridor.centre_m(cmd.target.along_m);
        if let Some(ct) = ct {
            prop_assert!((ct - cmd.target.normal_m).abs() < 1e-6);
        }
        let dx = cmd.target.along_m - x;
        let dy = cmd.target.normal_m - (c + offset);
        prop_assert!((dx * hs - dy * hc).abs() < 1e-6, "target off the heading line");
        prop_assert!(dx * hc + dy * hs > 0.0);
    }
}
