//! The consecutive filter's minimum run span (`RouteMapSettings::min_run_span_m`): a run is
//! accepted once it has `N_obs` observations and they also span the minimum in `x_c`; until
//! then the map does not move, and a span of 0 is the paper's filter.

mod route_common;

use cable_frame::CablePoint;
use cable_graph::route::{ConfigField, RouteMapSettings};
use cable_graph::{FilterOutcome, RouteError, RouteMap, RouteMapConfig, RouteNode};
use proptest::prelude::*;
use route_common::{E, Host, envelope, straight};

fn config(n_obs: usize, min_run_span_m: f64) -> RouteMapConfig {
    RouteMapSettings {
        n_obs,
        min_run_span_m,
        ..RouteMapSettings::paper_trial()
    }
    .build()
    .unwrap()
}

fn snapshot(map: &RouteMap<'_, E>) -> Vec<RouteNode> {
    map.nodes().collect()
}

#[test]
fn the_span_is_checked_and_named() {
    for bad in [-0.1, f64::NAN, f64::INFINITY] {
        let settings = RouteMapSettings {
            min_run_span_m: bad,
            ..RouteMapSettings::paper_trial()
        };
        assert_eq!(
            settings.build(),
            Err(RouteError::InvalidConfig(ConfigField::MinRunSpan)),
            "{bad}"
        );
    }
    assert_eq!(RouteMapSettings::paper_trial().min_run_span_m, 0.0);
    assert_eq!(config(3, 1.5).min_run_span_m(), 1.5);
    assert_eq!(config(3, 1.5).settings().build(), Ok(config(3, 1.5)));
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn a_cluster_of_one_patch_waits_for_the_span() {
    let prior = straight(50, 1.0);
    let mut host = Host::new(50, 50, 32);
    let mut map = RouteMap::try_new(config(3, 1.0), envelope(), &prior, host.storage()).unwrap();
    let before = snapshot(&map);
    // Three overlapping images of one patch: within 0.4 m along, out of order in x_c.
    let o = |map: &mut RouteMap<'_, E>, x: f64, t: f64| {
        map.add_observation(CablePoint::new(x, 4.0), t).unwrap()
    };
    assert_eq!(o(&mut map, 10.3, 0.0), FilterOutcome::NewRun);
    assert_eq!(
        o(&mut map, 10.0, 0.3),
        FilterOutcome::Pending { run_len: 2 }
    );
    assert_eq!(
        o(&mut map, 10.4, 0.6),
        FilterOutcome::Pending { run_len: 3 }
    );
    assert_eq!(
        o(&mut map, 10.2, 0.9),
        FilterOutcome::Pending { run_len: 4 }
    );
    assert_eq!(map.accepted_count(), 0);
    assert_eq!(snapshot(&map), before);
    assert_eq!(map.current_run(), (4, false));
    // The line goes on: at 1 m from the first (lowest x_c) observation the run is accepted,
    // all five of its observations with it, and the map moves.
    assert!(matches!(
        o(&mut map, 11.0, 1.2),
        FilterOutcome::Accepted { run_len: 5, .. }
    ));
    assert_eq!(map.accepted_count(), 5);
    assert_ne!(snapshot(&map), before);
    // A pending cluster that ends is dropped, as a short run is.
    map.end_run();
    assert_eq!(o(&mut map, 30.0, 2.0), FilterOutcome::NewRun);
    assert_eq!(
        o(&mut map, 30.1, 2.3),
        FilterOutcome::Pending { run_len: 2 }
    );
    assert_eq!(
        o(&mut map, 30.2, 2.6),
        FilterOutcome::Pending { run_len: 3 }
    );
    map.end_run();
    assert_eq!(map.accepted_count(), 5);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(miri) { 1 } else { 64 }))]

    /// A run of observations each within d_obs of the last is accepted exactly at the first
    /// observation at which it has N_obs observations spanning the minimum in x_c, every
    /// later one is accepted too, and before that nothing moves; a span of 0 accepts at
    /// N_obs, the paper's filter.
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn a_run_is_accepted_exactly_when_it_spans_the_minimum(
        x0 in 10.0f64..50.0,
        y0 in -10.0f64..10.0,
        steps in proptest::collection::vec((0.0f64..1.99, -1.6f64..1.6), 2..16),
        n_obs in 2usize..5,
        span in prop_oneof![Just(0.0), 0.0f64..4.0],
    ) {
        let prior = straight(80, 1.2);
        let mut host = Host::new(80, 160, 64);
        let mut map = RouteMap::try_new(config(n_obs, span), envelope(), &prior, host.storage()).unwrap();
        let before = snapshot(&map);
        let mut p = CablePoint::new(x0, y0);
        let (mut lo, mut hi) = (x0, x0);
        let mut accepted_at = None;
        prop_assert_eq!(map.add_observation(p, 0.0).unwrap(), FilterOutcome::NewRun);
        for (i, (dist, angle)) in steps.iter().enumerate() {
            p = CablePoint::new(p.along_m + dist * angle.cos(), p.normal_m + dist * angle.sin());
            (lo, hi) = (lo.min(p.along_m), hi.max(p.along_m));
            let out = map.add_observation(p, 1.0 + i as f64).unwrap();
            let run_len = i + 2;
            if accepted_at.is_none() && run_len >= n_obs && hi - lo >= span {
                accepted_at = Some(run_len);
            }
            if accepted_at.is_some() {
                let ok = matches!(out, FilterOutcome::Accepted { run_len: r, .. } if r == run_len);
                prop_assert!(ok, "{:?} at {}", out, run_len);
            } else {
                prop_assert_eq!(out, FilterOutcome::Pending { run_len });
                prop_assert_eq!(snapshot(&map), before.clone());
            }
        }
        let total = steps.len() + 1;
        prop_assert_eq!(map.accepted_count(), if accepted_at.is_some() { total } else { 0 });
        if span == 0.0 {
            prop_assert_eq!(accepted_at, (total >= n_obs).then_some(n_obs));
        }
    }
}
