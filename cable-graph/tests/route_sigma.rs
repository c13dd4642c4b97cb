//! Per-observation standard deviations: the floor, the weight they give, and that they stay
//! with their observations.

mod route_common;

use cable_frame::CablePoint;
use cable_graph::{RouteError, RouteMap, RouteMapConfig, RouteNode};
use proptest::prelude::*;
use route_common::{E, Host, envelope, paper_map};

/// The prior: 60 nodes 1 m apart at `y_c = 0`.
fn prior() -> Vec<CablePoint> {
    (0..60).map(|i| CablePoint::new(i as f64, 0.0)).collect()
}

/// A run of `count` observations 0.9 m apart from `x0` at lateral `y`, each with the sigma
/// `sigma(i)` (`None`: [`RouteMap::add_observation`]).
fn feed(
    map: &mut RouteMap<'_, E>,
    x0: f64,
    y: f64,
    count: usize,
    t0: f64,
    sigma: impl Fn(usize) -> Option<f64>,
) {
    for i in 0..count {
        let p = CablePoint::new(x0 + 0.9 * i as f64, y);
        let t = t0 + i as f64;
        match sigma(i) {
            Some(s) => map.add_observation_with_sigma_m(p, t, s).unwrap(),
            None => map.add_observation(p, t).unwrap(),
        };
    }
}

fn nodes(map: &RouteMap<'_, E>) -> Vec<RouteNode> {
    map.nodes().collect()
}

/// The lateral estimate at `x` after one run at `y = 2` whose observations all have sigma
/// `s`.
fn lateral_after_run(s: f64, x: f64) -> f64 {
    let prior = prior();
    let mut host = Host::new(60, 120, 64);
    let mut map = paper_map(&prior, &mut host);
    feed(&mut map, 20.0, 2.0, 8, 0.0, |_| Some(s));
    map.lateral_m(x).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(miri) { 2 } else { 24 }))]

    /// Below the configured 3 m floor, a sigma gives exactly the default result, bit for bit.
    #[test]
    fn a_sigma_below_the_floor_is_the_default(
        sigmas in proptest::collection::vec(1e-6_f64..=3.0, 8),
        y in -3.0_f64..3.0,
    ) {
        let prior = prior();
        let mut a = Host::new(60, 120, 64);
        let mut b = Host::new(60, 120, 64);
        let config = RouteMapConfig::paper_trial();
        let mut with = RouteMap::try_new(config, envelope(), &prior, a.storage()).unwrap();
        let mut without = RouteMap::try_new(config, envelope(), &prior, b.storage()).unwrap();
        feed(&mut with, 20.0, y, 8, 0.0, |i| sigmas.get(i).copied());
        feed(&mut without, 20.0, y, 8, 0.0, |_| None);
        prop_assert_eq!(nodes(&with), nodes(&without));
        with.continue_follow_up().unwrap();
        without.continue_follow_up().unwrap();
        prop_assert_eq!(nodes(&with), nodes(&without));
    }

    /// A larger sigma moves the estimate less towards the observations.
    #[test]
    fn a_larger_sigma_pulls_less(s1 in 3.0_f64..50.0, ds in 0.0_f64..50.0, x in 21.0_f64..25.0) {
        let s2 = s1 + ds;
        let (y1, y2) = (lateral_after_run(s1, x), lateral_after_run(s2, x));
        prop_assert!(y2 <= y1 + 1e-12, "sigma {s1} gives {y1}, {s2} gives {y2}");
        prop_assert!(y2 >= 0.0);
    }
}

#[test]
fn a_larger_sigma_gives_visibly_less_weight() {
    let (y3, y10) = (lateral_after_run(3.0, 23.0), lateral_after_run(10.0, 23.0));
    assert!(y3 > 1.5, "{y3}");
    assert!(y10 < y3 - 0.05, "{y10} against {y3}");
}

/// Re-association (the run grows), windowed re-solves, the follow-up that keeps the factors
/// and the full solve all keep each observation's weight: after a follow-up and a second run
/// the map is what the same observations give without the follow-up, and unlike what they
/// give at the default sigma.
#[test]
fn observations_keep_their_weight() {
    let prior = prior();
    let config = RouteMapConfig::paper_trial();
    let survey = |follow_up: bool, weighted: bool| {
        let sigma = |i: usize| weighted.then_some(if i.is_multiple_of(2) { 12.0 } else { 3.0 });
        let mut host = Host::new(60, 120, 64);
        let mut map = RouteMap::try_new(config, envelope(), &prior, host.storage()).unwrap();
        feed(&mut map, 20.0, 2.0, 10, 0.0, sigma);
        map.end_run();
        let windowed = map.lateral_m(24.0).unwrap();
        if follow_up {
            map.continue_follow_up().unwrap();
            let kept = map.lateral_m(24.0).unwrap();
            assert!((kept - windowed).abs() < 1e-3, "{kept} against {windowed}");
        }
        feed(&mut map, 45.0, 0.0, 5, 100.0, |_| None);
        map.solve_full().unwrap();
        map.lateral_m(24.0).unwrap()
    };
    let (kept, straight) = (survey(true, true), survey(false, true));
    assert!((kept - straight).abs() < 1e-9, "{kept} against {straight}");
    let default = survey(true, false);
    assert!(kept < default - 0.5, "weighted {kept}, default {default}");
}

#[test]
fn bad_sigmas_are_refused_and_change_nothing() {
    let prior = prior();
    let mut a = Host::new(60, 120, 64);
    let mut map = paper_map(&prior, &mut a);
    feed(&mut map, 20.0, 1.0, 4, 0.0, |_| None);
    let before = (nodes(&map), map.current_run(), map.accepted_count());
    for s in [
        f64::NAN,
        f64::INFINITY,
        -1.0,
        0.0,
        -0.0,
        f64::NEG_INFINITY,
        2.0 * cable_graph::route::MAX_SIGMA_M,
    ] {
        assert_eq!(
            map.add_observation_with_sigma_m(CablePoint::new(24.0, 1.0), 10.0, s),
            Err(RouteError::InvalidObservationSigma)
        );
        assert_eq!(
            (nodes(&map), map.current_run(), map.accepted_count()),
            before
        );
    }
}
