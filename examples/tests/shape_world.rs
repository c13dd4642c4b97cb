//! Worlds whose cable moved: the drag shape, the independent prior, the route metrics on a
//! constructed case and through the closed loop, and the validation of the new fields.

use cable_catenary::{CableParams, closed_form};
use cable_survey::autopilot::RouteRow;
use cable_survey::metrics::route_figures;
use cable_survey::report::{json, summarise, tails};
use cable_survey::run::Setup;
use cable_survey::scenario::{DragConfig, DragSide, FIELD_TRIAL_TOML, Scenario, ScenarioError};
use cable_survey::trial::run_trial;
use cable_survey::world::DragShape;

const ANCHOR_DRAG: &str = include_str!("../scenarios/anchor-drag.toml");
const MEANDER: &str = include_str!("../scenarios/meander.toml");

fn drag(at_m: f64, offset_m: f64, side: DragSide) -> DragConfig {
    DragConfig {
        at_m,
        offset_m,
        side,
    }
}

#[test]
fn a_drag_is_zero_far_away_the_offset_at_the_load_and_as_curved_as_the_catenary() {
    let params = CableParams::PAPER_TRIAL;
    let d = DragShape::new(params, &drag(300.0, 22.0, DragSide::Starboard))
        .unwrap_or_else(|e| panic!("{e}"));
    let half = d.half_width_m();
    // The circle of the trial cable (R = T0 / (mu_n w) = 121 m) reaches 22 m at 69.5 m; axial
    // friction raises the tension and so widens it a little.
    assert!(half > 69.0 && half < 75.0, "half width {half}");
    for a in [0.0, 100.0, 300.0 - half - 0.01, 300.0 + half + 0.01, 600.0] {
        assert_eq!(d.displacement_m(a), 0.0, "at {a}");
    }
    assert!((d.displacement_m(300.0) - 22.0).abs() < 1e-6);
    // Mirrored about the load point, rising monotonically towards it.
    for x in [1.0, 10.0, 40.0, 70.0] {
        let (l, r) = (d.displacement_m(300.0 - x), d.displacement_m(300.0 + x));
        assert!((l - r).abs() < 1e-9 && l > 0.0 && l < 22.0, "{x}: {l} {r}");
        let expected = closed_form::lateral_offset_at_m(&params, half - x).unwrap_or(f64::NAN);
        assert!((l - expected).abs() < 1e-9);
    }
    // Port is the mirror image.
    let p = DragShape::new(params, &drag(300.0, 22.0, DragSide::Port))
        .unwrap_or_else(|e| panic!("{e}"));
    assert!((p.displacement_m(280.0) + d.displacement_m(280.0)).abs() < 1e-12);
    // Curvature of the shape nowhere above the catenary's largest, mu_n w / T0 (at the
    // departure, where the tension is lowest), except at the load point's kink.
    let bound = params.mu_normal() * params.wet_weight_n_per_m() / params.lay_tension_n();
    let h = 0.25;
    let mut largest: f64 = 0.0;
    let mut a = 300.0 - half - 5.0;
    while a < 300.0 + half + 5.0 {
        if (a - 300.0).abs() > 2.0 * h {
            let (y0, y1, y2) = (
                d.displacement_m(a - h),
                d.displacement_m(a),
                d.displacement_m(a + h),
            );
            let (dy, ddy) = ((y2 - y0) / (2.0 * h), (y2 - 2.0 * y1 + y0) / (h * h));
            largest = largest.max(ddy.abs() / (1.0 + dy * dy).powf(1.5));
        }
        a += h;
    }
    assert!(largest <= bound * 1.02, "curvature {largest} > {bound}");
    assert!(largest > 0.5 * bound, "the shape is curved: {largest}");
}

#[test]
fn the_anchor_drag_world_moves_the_truth_and_not_the_prior() {
    let s = Scenario::from_toml(ANCHOR_DRAG).unwrap_or_else(|e| panic!("{e}"));
    let setup = Setup::new(s).unwrap_or_else(|e| panic!("{e}"));
    let w = &setup.world;
    let across = |p| w.site.to_site(p).1;
    let at = |along: f64| {
        w.cable
            .vertices
            .iter()
            .find(|p| (w.site.to_site(p).0 - along).abs() < 1e-9)
            .map(across)
            .unwrap_or(f64::NAN)
    };
    assert!((at(300.0) - 22.0).abs() < 1e-6, "{}", at(300.0));
    assert!(at(200.0).abs() < 1e-12 && at(400.0).abs() < 1e-12);
    assert!(w.prior.iter().all(|p| across(p).abs() < 1e-9));
    // Arc length grows by the drag's extra length.
    assert!(w.cable.length_m() > 600.5);
}

#[test]
fn an_independent_prior_is_straight_and_a_dependent_one_follows_the_meander() {
    let s = Scenario::from_toml(MEANDER).unwrap_or_else(|e| panic!("{e}"));
    assert!(s.prior.meander_independent);
    let setup = Setup::new(s.clone()).unwrap_or_else(|e| panic!("{e}"));
    let w = &setup.world;
    assert!(w.prior.iter().all(|p| w.site.to_site(p).1.abs() < 1e-9));
    let mut dependent = s;
    dependent.prior.meander_independent = false;
    let setup = Setup::new(dependent).unwrap_or_else(|e| panic!("{e}"));
    let w = &setup.world;
    for (p, q) in w.prior.iter().zip(&w.cable.vertices) {
        assert!((w.site.to_site(p).1 - w.site.to_site(q).1).abs() < 1e-9);
    }
}

fn row(along_m: f64, prior_m: f64, estimate_m: f64, sigma_m: f64) -> RouteRow {
    RouteRow {
        along_m,
        prior_m,
        estimate_m,
        sigma_m,
    }
}

#[test]
fn route_figures_on_a_constructed_case() {
    // True cable on y = 0 over x in [0, 100]; the prior 20 m off up to x = 40, then on it.
    let truth = [(0.0, 0.0), (100.0, 0.0)];
    let prior = [(0.0, 20.0), (40.0, 20.0), (41.0, 0.0), (100.0, 0.0)];
    // Node prior_m values are deliberately wrong: the scenario's prior is used.
    let route = [
        row(10.0, 99.0, 3.0, 3.5),
        row(20.0, 99.0, -4.0, 3.5),
        row(60.0, 99.0, 0.0, 3.0),
        row(150.0, 99.0, 50.0, 1.0), // beyond the true cable: not counted
    ];
    // Metric points (x_c, y_c, visible, inspected).
    let points = [
        (10.0, 0.0, true, true),
        (20.0, 0.0, true, false),
        (30.0, 0.0, false, true), // buried: never counted
        (60.0, 0.0, true, true),
    ];
    let [estimate, prior_rms, inspected, containment, displaced] =
        route_figures(&route, &truth, &prior, &points, 14.0);
    assert!(
        (estimate - (25.0_f64 / 3.0).sqrt()).abs() < 1e-12,
        "{estimate}"
    );
    assert!(
        (prior_rms - (800.0_f64 / 3.0).sqrt()).abs() < 1e-12,
        "{prior_rms}"
    );
    // Nodes at inspected points: x = 10 (error 3) and x = 60 (error 0).
    assert!((inspected - 4.5_f64.sqrt()).abs() < 1e-12, "{inspected}");
    assert!((containment - 2.0 / 3.0).abs() < 1e-12);
    // Displaced visible points: x = 10 (inspected) and 20 (not).
    assert!((displaced - 0.5).abs() < 1e-12);
    // Nothing to measure: NaN, not zero.
    let [e, _, i, c, d] = route_figures(&[], &truth, &prior, &[], 14.0);
    assert!(e.is_nan() && i.is_nan() && c.is_nan() && d.is_nan());
}

#[test]
fn tails_take_the_worse_side() {
    let xs = (1..=20).map(f64::from);
    assert_eq!(tails(xs.clone(), true), [10.5, 19.0, 20.0]);
    assert_eq!(tails(xs, false), [10.5, 2.0, 1.0]);
    assert!(tails([f64::NAN].into_iter(), true)[0].is_nan());
}

#[test]
fn the_closed_loop_reports_the_prior_error_of_a_straight_prior_over_a_meander() {
    let s = Scenario::from_toml(MEANDER).unwrap_or_else(|e| panic!("{e}"));
    let setup = Setup::new(s).unwrap_or_else(|e| panic!("{e}"));
    let trial = run_trial(&setup, 1).unwrap_or_else(|e| panic!("{e}"));
    let m = trial.route_metrics(&setup);
    // The prior is the nominal line, so the prior error is the RMS of the true meander over
    // the route nodes' span (the prior interval, the whole 300 m).
    let y = |a: f64| {
        7.0 * (std::f64::consts::TAU * a / 240.0).sin()
            + 3.0 * (std::f64::consts::TAU * a / 150.0 + std::f64::consts::FRAC_PI_2).sin()
    };
    let n = 250;
    let expected = ((0..n)
        .map(|k| y(300.0 * k as f64 / (n - 1) as f64).powi(2))
        .sum::<f64>()
        / n as f64)
        .sqrt();
    assert!(
        (m.route_rms_error_prior_m - expected).abs() < 0.05,
        "{} vs {expected}",
        m.route_rms_error_prior_m
    );
    for v in [
        m.route_rms_error_m,
        m.route_rms_error_initial_m,
        m.route_rms_error_inspected_m,
    ] {
        assert!(v.is_finite() && v >= 0.0);
    }
    assert!((0.0..=1.0).contains(&m.envelope_containment));
    // The JSON carries the new keys with their _sd companions.
    let summary = summarise(&setup, &[trial], 1);
    let j = json(&summary).unwrap_or_else(|e| panic!("{e}"));
    for key in [
        "route_rms_error_m",
        "route_rms_error_initial_m",
        "route_rms_error_prior_m",
        "route_rms_error_inspected_m",
        "route_rms_error_inspected_initial_m",
        "route_rms_error_inspected_kept_m",
        "envelope_containment",
        "envelope_containment_initial",
        "displaced_inspection",
        "displaced_inspection_initial",
    ] {
        assert!(j.get(key).is_some(), "{key}");
        assert!(j.get(format!("{key}_sd")).is_some(), "{key}_sd");
    }
    let prior = j
        .get("route_rms_error_prior_m")
        .and_then(|v| v.as_f64())
        .unwrap_or(f64::NAN);
    assert!((prior - expected).abs() < 0.05, "metres, not percent");
}

fn invalid(text: &str) -> String {
    match Scenario::from_toml(text) {
        Err(ScenarioError::Invalid(m) | ScenarioError::Parse(m)) => m,
        Err(e @ ScenarioError::Read { .. }) => e.to_string(),
        Ok(_) => panic!("accepted"),
    }
}

#[test]
fn drag_fields_are_validated_with_their_names() {
    let with = |d: &str| {
        FIELD_TRIAL_TOML.replace(
            "buried = [{ from_m = 10.0, to_m = 20.0 }]",
            &format!("buried = [{{ from_m = 10.0, to_m = 20.0 }}]\ndrag = [{d}]"),
        )
    };
    let ok = with("{ at_m = 60.0, offset_m = 5.0, side = \"port\" }");
    assert!(Scenario::from_toml(&ok).is_ok());
    for (d, needle) in [
        (
            "{ at_m = 130.0, offset_m = 5.0, side = \"port\" }",
            "cable.drag[0].at_m",
        ),
        (
            "{ at_m = -1.0, offset_m = 5.0, side = \"port\" }",
            "cable.drag[0].at_m",
        ),
        (
            "{ at_m = 60.0, offset_m = 0.0, side = \"port\" }",
            "cable.drag[0].offset_m",
        ),
        (
            "{ at_m = 60.0, offset_m = 5.0, side = \"port\" }, { at_m = 60.0, offset_m = 500.0, side = \"port\" }",
            "cable.drag[1].offset_m",
        ),
        ("{ at_m = 60.0, offset_m = 5.0, side = \"left\" }", "side"),
        ("{ at_m = 60.0, offset_m = 5.0 }", "side"),
        (
            "{ at_m = 60.0, offset_m = 5.0, side = \"port\", width_m = 3.0 }",
            "width_m",
        ),
    ] {
        let m = invalid(&with(d));
        assert!(m.contains(needle), "{d}: {m}");
    }
    // A scenario built in code is refused by the setup.
    let mut s = Scenario::field_trial().unwrap_or_else(|e| panic!("{e}"));
    s.cable.drag.push(drag(60.0, 500.0, DragSide::Starboard));
    let e = Setup::new(s).err().unwrap_or_default();
    assert!(e.contains("cable.drag[0].offset_m"), "{e}");
    let bad = FIELD_TRIAL_TOML.replace(
        "rotation_deg = 0.0",
        "rotation_deg = 0.0\nmeander_independent = \"yes\"",
    );
    assert!(invalid(&bad).contains("meander_independent"));
}
