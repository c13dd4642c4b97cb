//! The metric definitions on hand-made cases, with the simplest pilot (straight LOS).

use cable_survey::autopilot::LinePilot;
use cable_survey::metrics::{Coverage, distance_efficiency};
use cable_survey::run::{Setup, Streams, fly};
use cable_survey::scenario::Scenario;
use cable_survey::vehicle::Vehicle;
use nalgebra::Point2;

/// The field trial with perfect navigation and no current.
fn still_setup() -> Setup {
    let mut s = Scenario::field_trial().unwrap_or_else(|e| panic!("{e}"));
    s.navigation.position_sigma_m = 0.0;
    s.navigation.heading_bias_deg = 0.0;
    s.current.speed_m_s = 0.0;
    s.current.variation_m_s = 0.0;
    s.cable.meander.clear();
    Setup::new(s).unwrap_or_else(|e| panic!("{e}"))
}

/// Flies a straight line at a lateral offset (site frame) from along `a0` to `a1`.
fn fly_line(setup: &Setup, offset_m: f64, a0: f64, a1: f64) -> cable_survey::run::SurveyOutcome {
    let (p, q) = (
        setup.world.site.to_world(a0, offset_m),
        setup.world.site.to_world(a1, offset_m),
    );
    let mut pilot = LinePilot::new(p, q, 3.0);
    let mut streams = Streams::new(1, 9);
    let heading = (q.y - p.y).atan2(q.x - p.x);
    let mut v = Vehicle::new(
        setup.scenario.vehicle,
        setup.scenario.navigation,
        p.x,
        p.y,
        heading,
        &mut streams.nav,
    );
    fly(setup, &mut v, &mut pilot, &mut streams, 0.0, 1e5)
}

#[test]
fn a_path_along_the_cable_inspects_every_visible_point() {
    let setup = still_setup();
    let out = fly_line(&setup, 0.0, 0.0, 120.0);
    assert!(!out.timed_out);
    assert!(
        (out.inspection() - 1.0).abs() < 1e-12,
        "{}",
        out.inspection()
    );
    // Distance: 120 m of straight line, the cable is 120 m: efficiency ~100 %.
    let eta = distance_efficiency(setup.world.cable.length_m(), out.distance_m);
    assert!((eta - 1.0).abs() < 0.01, "{eta}");
}

#[test]
fn a_path_far_from_the_cable_inspects_nothing() {
    let setup = still_setup();
    let out = fly_line(&setup, 20.0, 0.0, 120.0);
    assert_eq!(out.inspection(), 0.0);
    // Just outside the footprint (half width 1.155 m) still nothing; just inside, all.
    assert_eq!(fly_line(&setup, 1.2, 0.0, 120.0).inspection(), 0.0);
    assert!((fly_line(&setup, 1.1, 0.0, 120.0).inspection() - 1.0).abs() < 1e-12);
}

#[test]
fn buried_points_are_excluded() {
    let setup = still_setup();
    // Independent count: N = 100 points at s_i = L i / 99, buried in [10, 20].
    let len = setup.world.cable.length_m();
    let buried = (0..100)
        .map(|i| len * i as f64 / 99.0)
        .filter(|s| (10.0..=20.0).contains(s))
        .count();
    assert_eq!(setup.coverage.visible_count(), 100 - buried);
    // Flying only over the buried section inspects no visible point...
    let out = fly_line(&setup, 0.0, 11.0, 19.0);
    assert_eq!(out.inspection(), 0.0);
    // ... and flying over the first, 10 m section inspects exactly its points.
    let out = fly_line(&setup, 0.0, 0.0, 9.0);
    let first = (0..100)
        .map(|i| len * i as f64 / 99.0)
        .filter(|s| *s <= 9.0 + 0.85)
        .count();
    let expect = first as f64 / (100 - buried) as f64;
    assert!(
        (out.inspection() - expect).abs() < 1e-12,
        "{} vs {expect}",
        out.inspection()
    );
}

#[test]
fn union_and_efficiency_edge_cases() {
    let setup = still_setup();
    let a = fly_line(&setup, 0.0, 0.0, 60.0);
    let b = fly_line(&setup, 0.0, 60.0, 120.0);
    assert!(a.inspection() < 0.6 && b.inspection() < 0.6);
    let both = a.coverage.union(&b.coverage);
    assert!((both.inspection_efficiency() - 1.0).abs() < 1e-12);
    assert_eq!(distance_efficiency(120.0, 0.0), 0.0);
    assert!((distance_efficiency(120.0, 240.0) - 0.5).abs() < 1e-15);
    // No visible point at all: 0, not NaN.
    let c = Coverage::from_points(&setup.world, vec![Point2::new(0.0, 0.0)], vec![false]);
    assert_eq!(c.inspection_efficiency(), 0.0);
}
