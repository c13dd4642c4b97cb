//! The RK4 integrator against the closed-form solution derived in `cable_catenary::closed_form`.

use cable_catenary::{CableParams, Envelope, ProfileEnd, ProfileIter, SigmaLimits, closed_form};

/// The contract: at most 1e-6 m apart for the paper's cable over the first 120 m.
#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn integrator_matches_closed_form_for_paper_cable() {
    let params = CableParams::PAPER_TRIAL;
    let mut worst: f64 = 0.0;
    let mut count = 0;
    for node in ProfileIter::try_new(params, 0.1, 120.0).unwrap() {
        let exact = closed_form::lateral_offset_at_m(&params, node.x_m).unwrap();
        worst = worst.max((node.y_m - exact).abs());
        count += 1;
    }
    assert_eq!(count, 1201);
    assert!(worst <= 1e-6, "largest difference {worst} m");
}

/// Psi, tension and arc length agree too, evaluated at the node's own arc length.
#[test]
fn integrator_state_matches_closed_form() {
    let params = CableParams::PAPER_TRIAL;
    for node in ProfileIter::try_new(params, 0.1, 120.0).unwrap() {
        let exact = closed_form::at_arc_length(&params, node.arc_length_m);
        assert!((exact.x_m - node.x_m).abs() < 1e-6, "x at {}", node.x_m);
        assert!((exact.psi_rad - node.psi_rad).abs() < 1e-8);
        assert!((exact.tension_n - node.tension_n).abs() < 1e-6);
    }
}

/// `mu_a = 0` is the circle of radius `T0 / (mu_n w)`.
#[test]
fn zero_axial_friction_is_a_circle() {
    let params = CableParams::try_new(12.7, 1.0, 0.0, 1540.0, 200_000.0).unwrap();
    let radius = 1540.0 / 12.7;
    let mut last_x = 0.0;
    for node in ProfileIter::try_new(params, 0.1, f64::INFINITY).unwrap() {
        let circle = radius - (radius * radius - node.x_m * node.x_m).sqrt();
        // Within the last steps before the right angle dpsi/dx grows without bound and the
        // x-parameterised RK4 loses accuracy (see the integrator's docs).
        let tolerance = if node.x_m < 0.95 * radius { 1e-6 } else { 1e-2 };
        assert!(
            (node.y_m - circle).abs() < tolerance,
            "x {}: {} vs {}",
            node.x_m,
            node.y_m,
            circle
        );
        assert_eq!(node.tension_n, 1540.0);
        last_x = node.x_m;
    }
    // The circle turns normal to the line at x = R.
    assert!(
        last_x <= radius && last_x > radius - 0.2,
        "ended at {last_x}"
    );
    let (s_end, why) = closed_form::end_arc_length(&params);
    assert_eq!(why, ProfileEnd::RightAngle);
    assert!((s_end - std::f64::consts::FRAC_PI_2 * radius).abs() < 1e-9);
    let top = closed_form::at_arc_length(&params, s_end);
    assert!((top.x_m - radius).abs() < 1e-9 && (top.y_m - radius).abs() < 1e-9);
}

/// The closed form satisfies the differential equations it claims to solve: central
/// differences of x(s), y(s), psi(s), T(s) against the right-hand side.
#[test]
fn closed_form_solves_the_friction_balance() {
    for params in [
        CableParams::PAPER_TRIAL,
        CableParams::try_new(30.0, 0.6, 0.4, 5000.0, 60_000.0).unwrap(),
        CableParams::try_new(5.0, 2.0, 1e-9, 800.0, 10_000.0).unwrap(),
    ] {
        let (s_end, _) = closed_form::end_arc_length(&params);
        let h = 1e-4;
        for i in 1..100 {
            let s = s_end * i as f64 / 100.0;
            let a = closed_form::at_arc_length(&params, s - h);
            let b = closed_form::at_arc_length(&params, s + h);
            let mid = closed_form::at_arc_length(&params, s);
            let dx = (b.x_m - a.x_m) / (2.0 * h);
            let dy = (b.y_m - a.y_m) / (2.0 * h);
            let dpsi = (b.psi_rad - a.psi_rad) / (2.0 * h);
            let dt = (b.tension_n - a.tension_n) / (2.0 * h);
            let w = params.wet_weight_n_per_m();
            assert!((dx - mid.psi_rad.cos()).abs() < 1e-6, "dx/ds at {s}");
            assert!((dy - mid.psi_rad.sin()).abs() < 1e-6, "dy/ds at {s}");
            let expected_dpsi = params.mu_normal() * w / mid.tension_n;
            assert!((dpsi - expected_dpsi).abs() < 1e-6 * expected_dpsi.max(1.0));
            assert!((dt - params.mu_axial() * w).abs() < 1e-6 * (params.mu_axial() * w).max(1.0));
        }
    }
}

/// A cable whose breaking load comes before the right angle ends there.
#[test]
fn breaking_load_ends_the_profile() {
    let params = CableParams::try_new(12.7, 1.0, 0.5, 1540.0, 2000.0).unwrap();
    let (s_end, why) = closed_form::end_arc_length(&params);
    assert_eq!(why, ProfileEnd::BreakingLoad);
    assert!((s_end - 460.0 / (0.5 * 12.7)).abs() < 1e-9);
    let mut profile = ProfileIter::try_new(params, 0.05, f64::INFINITY).unwrap();
    let last = profile.by_ref().last().unwrap();
    assert_eq!(profile.end(), Some(ProfileEnd::BreakingLoad));
    assert!(last.tension_n <= 2000.0 && last.tension_n > 2000.0 - 0.05 * 0.5 * 12.7 / 0.5);
}

/// The acceptance figure of the paper: the envelope reaches 10 m at roughly 49 m.
#[test]
fn paper_cable_reaches_ten_metres_near_49_m() {
    let envelope =
        Envelope::<2048>::try_new(CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.1).unwrap();
    let reach = envelope.distance_to_reach_m(10.0).unwrap();
    let exact = {
        // Bisection on the closed form for y(x) = 10.
        let (mut lo, mut hi) = (0.0, 120.0);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if closed_form::lateral_offset_at_m(&CableParams::PAPER_TRIAL, mid).unwrap() < 10.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    };
    assert!((reach - exact).abs() < 1e-3, "{reach} vs {exact}");
    assert!((48.0..50.0).contains(&reach), "{reach}");
}
