//! LOS / ILOS: geometry against independent constructions, closed-loop behaviour in a cross
//! current against the analytic steady states, and edge cases.

mod common;

use cable_frame::CablePoint;
use cable_search::{Error, Ilos, IlosConfig, Los, PathSegment};
use common::Vehicle;
use proptest::prelude::*;

fn x_axis_path() -> PathSegment {
    PathSegment::try_new(CablePoint::new(0.0, 0.0), CablePoint::new(1.0e6, 0.0)).unwrap()
}

/// Analytic steady-state cross-track offset of heading-based LOS in a cross current.
fn los_offset_m(delta_m: f64, speed_mps: f64, current_mps: f64) -> f64 {
    delta_m * current_mps / (speed_mps * speed_mps - current_mps * current_mps).sqrt()
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn los_heading_control_keeps_the_analytic_offset() {
    let (u, vc, delta) = (1.0, 0.3, 5.0);
    let los = Los::try_new(delta).unwrap();
    let path = x_axis_path();
    let mut v = Vehicle::new(0.0, -3.0, 0.0, u).with_current(0.0, vc);
    let dt = 0.01;
    let mut e = f64::NAN;
    for _ in 0..60_000 {
        let out = los.steer(&path, v.position()).unwrap();
        e = out.cross_track_m;
        v.step(out.desired_rad, dt);
    }
    let expected = los_offset_m(delta, u, vc);
    println!("LOS steady-state offset: measured {e:.6} m, analytic {expected:.6} m");
    assert!((e - expected).abs() < 1e-3, "e = {e}, expected {expected}");
    assert!(
        e > 0.0,
        "a current towards starboard pushes the vehicle to starboard"
    );
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn ilos_removes_the_offset_with_a_heading_lag() {
    let (u, vc, delta, kappa) = (1.0, 0.3, 5.0, 0.25);
    let mut ilos = Ilos::new(IlosConfig::try_new(delta, kappa).unwrap());
    let path = x_axis_path();
    let mut v = Vehicle::new(0.0, -3.0, 0.0, u)
        .with_current(0.0, vc)
        .with_lag(1.0);
    let dt = 0.01;
    let mut worst_after_settling: f64 = 0.0;
    for i in 0..60_000 {
        let out = ilos.steer(&path, v.position(), dt).unwrap();
        if i >= 30_000 {
            worst_after_settling = worst_after_settling.max(out.cross_track_m.abs());
        }
        v.step(out.desired_rad, dt);
    }
    // At equilibrium the integral holds the crab angle asin(Vc / U).
    let expected_offset = los_offset_m(delta, u, vc);
    println!(
        "ILOS: max |e| over 300..600 s = {worst_after_settling:.2e} m; kappa e_int = {:.6} m (analytic {expected_offset:.6})",
        ilos.integral_offset_m()
    );
    assert!(worst_after_settling < 0.05, "|e| = {worst_after_settling}");
    assert!((ilos.integral_offset_m() - expected_offset).abs() < 1e-2);
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn ilos_settles_at_the_paper_speed() {
    // Smarty200: 0.2 m/s surge, a 0.05 m/s cross current, lookahead 4 m, kappa = U / 4.
    let (u, vc, delta) = (0.2, -0.05, 4.0);
    let mut ilos = Ilos::new(IlosConfig::try_new(delta, u / 4.0).unwrap());
    let los = Los::try_new(delta).unwrap();
    let path = x_axis_path();
    let mut a = Vehicle::new(0.0, 2.0, 0.0, u).with_current(0.0, vc);
    let mut b = a;
    let dt = 0.1;
    for _ in 0..30_000 {
        let out = ilos.steer(&path, a.position(), dt).unwrap();
        a.step(out.desired_rad, dt);
        let out = los.steer(&path, b.position()).unwrap();
        b.step(out.desired_rad, dt);
    }
    let e_ilos = path.track_errors(a.position()).cross_track_m;
    let e_los = path.track_errors(b.position()).cross_track_m;
    let expected = los_offset_m(delta, u, vc);
    println!("paper speed: ILOS e = {e_ilos:.2e} m, LOS e = {e_los:.6} m (analytic {expected:.6})");
    assert!(e_ilos.abs() < 0.05);
    assert!((e_los - expected).abs() < 1e-3);
    assert!(e_los < 0.0);
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn los_as_course_command_converges_in_current() {
    let los = Los::try_new(3.0).unwrap();
    let path =
        PathSegment::try_new(CablePoint::new(0.0, 0.0), CablePoint::new(300.0, 300.0)).unwrap();
    let mut v = Vehicle::new(0.0, 10.0, 0.0, 1.0);
    for _ in 0..20_000 {
        let out = los.steer(&path, v.position()).unwrap();
        v.step_course(out.desired_rad, 0.01);
    }
    assert!(path.track_errors(v.position()).cross_track_m.abs() < 1e-6);
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn anti_windup_bounds_the_integral() {
    let config = IlosConfig::try_new(2.0, 5.0)
        .unwrap()
        .with_max_crab_rad(0.5)
        .unwrap();
    let mut ilos = Ilos::new(config);
    let path = x_axis_path();
    // Held 1 m off the path for a long time: the integral would grow without bound.
    for _ in 0..100_000 {
        ilos.steer(&path, CablePoint::new(10.0, 1.0), 1.0).unwrap();
    }
    let limit = 2.0 * 0.5f64.tan();
    assert!(ilos.integral_offset_m() <= limit + 1e-12);
    assert!(
        (ilos.integral_offset_m() - limit).abs() < 1e-9,
        "saturates at the limit"
    );
    // The commanded heading never crabs further than the limit on the path itself.
    let out = ilos.steer(&path, CablePoint::new(10.0, 0.0), 0.0).unwrap();
    assert!((out.desired_rad + 0.5).abs() < 1e-9);
    ilos.reset();
    assert_eq!(ilos.integral_s(), 0.0);
}

#[test]
fn zero_gain_ilos_is_los() {
    let mut ilos = Ilos::new(IlosConfig::try_new(4.0, 0.0).unwrap());
    let los = Los::try_new(4.0).unwrap();
    let path = PathSegment::try_new(CablePoint::new(1.0, 2.0), CablePoint::new(-5.0, 9.0)).unwrap();
    for p in [CablePoint::new(3.0, 3.0), CablePoint::new(-10.0, 0.5)] {
        let a = ilos.steer(&path, p, 1.0).unwrap();
        assert_eq!(a, los.steer(&path, p).unwrap());
    }
    assert_eq!(ilos.integral_s(), 0.0);
}

#[test]
fn errors_leave_the_integral_unchanged() {
    let mut ilos = Ilos::new(IlosConfig::try_new(4.0, 0.1).unwrap());
    let path = x_axis_path();
    ilos.steer(&path, CablePoint::new(0.0, 1.0), 1.0).unwrap();
    let before = ilos;
    assert_eq!(
        ilos.steer(&path, CablePoint::new(f64::NAN, 1.0), 1.0),
        Err(Error::NonFinite)
    );
    assert_eq!(
        ilos.steer(&path, CablePoint::new(0.0, f64::INFINITY), 1.0),
        Err(Error::NonFinite)
    );
    assert_eq!(
        ilos.steer(&path, CablePoint::new(0.0, 1.0), f64::NAN),
        Err(Error::NonFinite)
    );
    assert_eq!(
        ilos.steer(&path, CablePoint::new(0.0, 1.0), -0.1),
        Err(Error::InvalidTimeStep)
    );
    assert_eq!(ilos, before);
}

#[test]
fn invalid_configurations_are_rejected() {
    assert_eq!(Los::try_new(0.0), Err(Error::InvalidLookahead));
    assert_eq!(Los::try_new(-1.0), Err(Error::InvalidLookahead));
    assert_eq!(Los::try_new(f64::NAN), Err(Error::NonFinite));
    assert_eq!(Los::try_new(f64::INFINITY), Err(Error::NonFinite));
    assert_eq!(IlosConfig::try_new(0.0, 0.1), Err(Error::InvalidLookahead));
    assert_eq!(IlosConfig::try_new(1.0, -0.1), Err(Error::InvalidGain));
    assert_eq!(IlosConfig::try_new(1.0, f64::NAN), Err(Error::NonFinite));
    assert_eq!(
        IlosConfig::try_new(1.0, f64::INFINITY),
        Err(Error::NonFinite)
    );
    let c = IlosConfig::try_new(1.0, 0.1).unwrap();
    assert_eq!(c.with_max_crab_rad(0.0), Err(Error::InvalidAngle));
    assert_eq!(
        c.with_max_crab_rad(core::f64::consts::FRAC_PI_2),
        Err(Error::InvalidAngle)
    );
    assert_eq!(c.with_max_crab_rad(-0.3), Err(Error::InvalidAngle));
    assert_eq!(c.with_max_crab_rad(f64::NAN), Err(Error::NonFinite));
    let p = CablePoint::new(1.0, 1.0);
    assert_eq!(PathSegment::try_new(p, p), Err(Error::DegenerateSegment));
    assert_eq!(
        PathSegment::try_new(p, CablePoint::new(f64::NAN, 0.0)),
        Err(Error::NonFinite)
    );
    assert_eq!(
        PathSegment::try_new(CablePoint::new(-1e308, 0.0), CablePoint::new(1e308, 0.0)),
        Err(Error::NonFinite)
    );
    let los = Los::try_new(1.0).unwrap();
    assert_eq!(
        los.steer(&x_axis_path(), CablePoint::new(f64::NEG_INFINITY, 0.0)),
        Err(Error::NonFinite)
    );
}

fn point() -> impl Strategy<Value = CablePoint> {
    (-1e5..1e5f64, -1e3..1e3f64).prop_map(|(x, y)| CablePoint::new(x, y))
}

proptest! {
    /// A point built as p_k + s t + e n (n the starboard normal of the path direction t,
    /// NED: t rotated by +90 degrees) is recovered as (s, e).
    #[test]
    fn track_errors_invert_the_construction(
        start in point(),
        angle in -3.1f64..3.1,
        length in 0.5f64..500.0,
        s in -100.0f64..600.0,
        e in -50.0f64..50.0,
    ) {
        let (sin, cos) = angle.sin_cos();
        let end = CablePoint::new(start.along_m + length * cos, start.normal_m + length * sin);
        let seg = PathSegment::try_new(start, end).unwrap();
        let p = CablePoint::new(
            start.along_m + s * cos - e * sin,
            start.normal_m + s * sin + e * cos,
        );
        let te = seg.track_errors(p);
        prop_assert!((te.along_track_m - s).abs() < 1e-6);
        prop_assert!((te.cross_track_m - e).abs() < 1e-6);
    }

    /// chi_d points from the vehicle at the LOS point: its projection on the path moved
    /// Delta further along.
    #[test]
    fn los_aims_at_the_lookahead_point(
        start in point(),
        angle in -3.1f64..3.1,
        s in -100.0f64..100.0,
        e in -50.0f64..50.0,
        delta in 0.1f64..50.0,
    ) {
        let (sin, cos) = angle.sin_cos();
        let end = CablePoint::new(start.along_m + 100.0 * cos, start.normal_m + 100.0 * sin);
        let seg = PathSegment::try_new(start, end).unwrap();
        let p = CablePoint::new(
            start.along_m + s * cos - e * sin,
            start.normal_m + s * sin + e * cos,
        );
        let out = Los::try_new(delta).unwrap().steer(&seg, p).unwrap();
        let los_point = (
            start.along_m + (s + delta) * cos,
            start.normal_m + (s + delta) * sin,
        );
        let aim = (los_point.1 - p.normal_m).atan2(los_point.0 - p.along_m);
        let diff = cable_frame::wrap_angle_rad(out.desired_rad - aim);
        prop_assert!(diff.abs() < 1e-6, "chi_d {} aim {}", out.desired_rad, aim);
        prop_assert!((out.remaining_m - (100.0 - out.along_track_m)).abs() < 1e-9);
    }

    /// Heading-based LOS in a constant cross current settles at
    /// e = Delta Vc / sqrt(U^2 - Vc^2).
    #[test]
    fn los_offset_matches_the_analytic_formula(
        u in 0.2f64..2.0,
        ratio in -0.8f64..0.8,
        delta in 1.0f64..20.0,
    ) {
        let vc = ratio * u;
        let los = Los::try_new(delta).unwrap();
        let path = x_axis_path();
        let tau = delta / u;
        let dt = tau / 50.0;
        let mut v = Vehicle::new(0.0, 0.0, 0.0, u).with_current(0.0, vc);
        for _ in 0..2_000 {
            let out = los.steer(&path, v.position()).unwrap();
            v.step(out.desired_rad, dt);
        }
        let e = path.track_errors(v.position()).cross_track_m;
        let expected = los_offset_m(delta, u, vc);
        prop_assert!((e - expected).abs() < 1e-3 * (1.0 + expected.abs()), "e {} expected {}", e, expected);
    }

    /// ILOS converges for any current below the crab limit (critically damped gain).
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn ilos_converges_in_any_moderate_current(
        u in 0.2f64..2.0,
        ratio in -0.7f64..0.7,
        delta in 2.0f64..10.0,
        e0 in -5.0f64..5.0,
    ) {
        let mut ilos = Ilos::new(IlosConfig::try_new(delta, u / 4.0).unwrap());
        let path = x_axis_path();
        let omega = (u * u / 4.0).sqrt() / delta;
        let dt = 0.02 / omega;
        let mut v = Vehicle::new(0.0, e0, 0.0, u).with_current(0.0, ratio * u);
        for _ in 0..3_000 {
            let out = ilos.steer(&path, v.position(), dt).unwrap();
            v.step(out.desired_rad, dt);
        }
        let e = path.track_errors(v.position()).cross_track_m;
        prop_assert!(e.abs() < 0.05, "e = {}", e);
    }
}

/// f64 precision contract: 100 km down the cable frame, centimetre cross-track errors are
/// resolved to better than a micrometre.
#[test]
fn centimetres_are_resolved_at_100_km() {
    let start = CablePoint::new(99_990.0, -3.0);
    let end = CablePoint::new(100_010.0, 7.0);
    let seg = PathSegment::try_new(start, end).unwrap();
    let (sin, cos) = seg.path_angle_rad().sin_cos();
    for e in [-0.01, 0.003, 0.01] {
        let p = CablePoint::new(100_000.0 - e * sin, 2.0 + e * cos);
        let te = seg.track_errors(p);
        assert!(
            (te.cross_track_m - e).abs() < 1e-6,
            "e {e}: {}",
            te.cross_track_m
        );
    }
}

/// Offsets over every scale the tracker meets and beyond: 0, then log-spaced magnitudes
/// from 1e-6 m to 1e6 m of both signs, against lookaheads from 0.1 m to 100 m.
fn offsets_and_lookaheads() -> impl Iterator<Item = (f64, f64)> {
    let lookaheads = [0.1, 0.5, 1.0, 2.5, 5.0, 7.3, 20.0, 100.0];
    lookaheads.into_iter().flat_map(|delta| {
        (0..=2400).flat_map(move |k| {
            let magnitude = 10f64.powf(-6.0 + f64::from(k) * 0.005);
            [(0.0, delta), (magnitude, delta), (-magnitude, delta)]
        })
    })
}

#[test]
fn single_precision_steering_is_within_its_bound() {
    let worst = offsets_and_lookaheads()
        .map(|(offset, delta)| {
            (cable_search::los::steering_rad(offset, delta) - (offset / delta).atan()).abs()
        })
        .fold(0.0, f64::max);
    assert!(
        worst < cable_search::los::STEERING_F32_TOLERANCE_RAD,
        "worst {worst:e} rad"
    );
}

#[test]
fn single_precision_integral_rate_is_within_a_relative_1e_6() {
    for (offset, delta) in offsets_and_lookaheads() {
        // The cross-track error at a third of the offset (the integral holds the rest).
        let e = offset / 3.0;
        let exact = delta * e / (delta * delta + offset * offset);
        let rate = cable_search::los::integral_rate(e, offset, delta);
        assert!(
            (rate - exact).abs() <= 1e-6 * exact.abs() + f64::from(f32::MIN_POSITIVE),
            "offset {offset}, delta {delta}: {rate} against {exact}"
        );
    }
}

#[test]
fn single_precision_steering_keeps_the_limits() {
    use core::f64::consts::FRAC_PI_2;
    let steer = cable_search::los::steering_rad;
    assert_eq!(steer(0.0, 5.0), 0.0);
    assert!((steer(1e300, 1.0) - FRAC_PI_2).abs() < 1e-7);
    assert!((steer(-1e300, 1.0) + FRAC_PI_2).abs() < 1e-7);
    assert!(steer(f64::NAN, 1.0).is_nan());
    // Lookaheads below the f32 range (found by the tracker's fuzz target): the f64 ratio.
    assert_eq!(steer(0.0, 2.85e-306), 0.0);
    assert!((steer(1.0, 1e-300) - FRAC_PI_2).abs() < 1e-7);
    assert!((steer(-1e-301, 1e-300) + 0.1_f64.atan()).abs() < 1e-7);
}

#[test]
fn a_follow_segment_along_its_f32_waypoint_is_within_the_bounds_of_the_exact_one() {
    use cable_search::los::{DIRECTION_F32_TOLERANCE_RAD, LENGTH_F32_TOLERANCE};
    let (mut worst_angle, mut worst_length, mut worst_cross) = (0.0_f64, 0.0_f64, 0.0_f64);
    for start in [
        CablePoint::new(0.0, 0.0),
        CablePoint::new(37.25, -7.5),
        CablePoint::new(1.0e5, 3.0),
    ] {
        for length_m in [0.5, 2.0, 10.0] {
            for k in -1000..=1000 {
                let beta = core::f64::consts::PI * f64::from(k) / 1000.0;
                let end = cable_detect_tiles::waypoint(start, beta, length_m).unwrap();
                let given = PathSegment::try_with_direction(start, end, length_m, beta).unwrap();
                let exact = PathSegment::try_new(start, end).unwrap();
                let turn =
                    cable_frame::wrap_angle_rad(given.path_angle_rad() - exact.path_angle_rad());
                worst_angle = worst_angle.max(turn.abs());
                worst_length =
                    worst_length.max((given.length_m() - exact.length_m()).abs() / length_m);
                // A vehicle a few metres off the segment: the same cross-track error to a
                // relative LENGTH_F32_TOLERANCE of its distance from the start.
                let vehicle = CablePoint::new(start.along_m + 1.5, start.normal_m - 2.5);
                let cross = given.track_errors(vehicle).cross_track_m
                    - exact.track_errors(vehicle).cross_track_m;
                worst_cross = worst_cross.max(cross.abs() / 3.0);
            }
        }
    }
    assert!(
        worst_angle <= DIRECTION_F32_TOLERANCE_RAD,
        "angle {worst_angle:e}"
    );
    assert!(
        worst_length <= LENGTH_F32_TOLERANCE,
        "length {worst_length:e}"
    );
    assert!(
        worst_cross <= LENGTH_F32_TOLERANCE,
        "cross-track {worst_cross:e}"
    );
    assert!(
        worst_angle > 0.0,
        "the given angle differs from the exact one somewhere"
    );
}

#[test]
fn a_segment_with_a_given_direction_refuses_what_try_new_refuses() {
    let start = CablePoint::new(0.0, 0.0);
    let end = CablePoint::new(1.0, 0.0);
    assert_eq!(
        PathSegment::try_with_direction(start, end, 1e-7, 0.0),
        Err(Error::DegenerateSegment)
    );
    assert_eq!(
        PathSegment::try_with_direction(start, end, 1.0, f64::NAN),
        Err(Error::NonFinite)
    );
    assert_eq!(
        PathSegment::try_with_direction(start, CablePoint::new(f64::INFINITY, 0.0), 1.0, 0.0),
        Err(Error::NonFinite)
    );
}
