//! The curvature shape prior (`RouteMapSettings::curvature_scale`): its checks, its storage,
//! and what it changes in the estimate.

mod route_common;

use cable_frame::CablePoint;
use cable_graph::route::{Capacity, ConfigField, RouteMapSettings};
use cable_graph::{RouteError, RouteMap, RouteMapConfig};
use route_common::{E, Host, envelope, straight};

fn config(curvature_scale: f64) -> RouteMapConfig {
    RouteMapSettings {
        curvature_scale,
        free_heading: true,
        ..RouteMapSettings::paper_trial()
    }
    .build()
    .unwrap()
}

#[test]
fn the_scale_is_checked_and_named() {
    for bad in [-0.5, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let settings = RouteMapSettings {
            curvature_scale: bad,
            ..RouteMapSettings::paper_trial()
        };
        assert_eq!(
            settings.build(),
            Err(RouteError::InvalidConfig(ConfigField::CurvatureScale)),
            "{bad}"
        );
    }
    assert_eq!(RouteMapSettings::paper_trial().curvature_scale, 0.0);
    assert!(!RouteMapConfig::paper_trial().is_bent());
    assert!(config(2.0).is_bent());
    assert_eq!(config(2.0).curvature_scale(), 2.0);
    assert_eq!(config(2.0).settings().build(), Ok(config(2.0)));
}

#[test]
fn a_bent_map_needs_bend_storage() {
    let prior = straight(50, 1.2);
    let mut host = Host::new(50, 100, 32);
    let err = RouteMap::<E>::try_new(config(2.0), envelope(), &prior, host.storage())
        .err()
        .unwrap();
    assert_eq!(
        err,
        RouteError::StorageTooSmall {
            what: Capacity::Bend,
            required: 50,
            provided: 0
        }
    );
    // Bend storage for fewer nodes than the prior is too small as well.
    let mut short = Host::new(50, 100, 32).with_bend();
    let longer = straight(60, 1.2);
    assert!(RouteMap::<E>::try_new(config(2.0), envelope(), &longer, short.storage()).is_err());
    // Without the prior the same storage serves.
    let mut host = Host::new(50, 100, 32);
    assert!(RouteMap::<E>::try_new(config(0.0), envelope(), &prior, host.storage()).is_ok());
    let mut host = Host::new(50, 100, 32).with_bend();
    assert!(RouteMap::<E>::try_new(config(2.0), envelope(), &prior, host.storage()).is_ok());
}

/// A cable that leaves the straight prior at 0.1 rad, seen along the first 30 m of a 120 m
/// route: `(along, lateral)` of the route at `x`, with and without the curvature prior.
fn sloped_cable_estimate(curvature_scale: f64, x: f64) -> (f64, Vec<f64>) {
    let prior = straight(101, 1.2);
    let mut host = Host::new(101, 202, 64).with_bend();
    let mut map =
        RouteMap::<E>::try_new(config(curvature_scale), envelope(), &prior, host.storage())
            .unwrap();
    for k in 0..20 {
        let along = 1.5 * k as f64;
        map.add_observation(CablePoint::new(along, 2.0 + 0.1 * along), k as f64)
            .unwrap();
    }
    map.solve_full().unwrap();
    let lateral: Vec<f64> = map.nodes().map(|n| n.estimate.normal_m).collect();
    (map.lateral_m(x).unwrap(), lateral)
}

/// Past the last observation the curvature prior carries the seen slope on (the estimate
/// keeps rising with the cable), where the first-difference shape turns back towards the
/// prior's direction.
#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn the_curvature_prior_carries_the_seen_slope_past_the_last_observation() {
    let truth = |x: f64| 2.0 + 0.1 * x;
    let (bent_60, bent) = sloped_cable_estimate(2.0, 60.0);
    let (flat_60, flat) = sloped_cable_estimate(0.0, 60.0);
    assert!(
        (bent_60 - truth(60.0)).abs() < (flat_60 - truth(60.0)).abs(),
        "bent {bent_60}, first difference {flat_60}, cable {}",
        truth(60.0)
    );
    // Nodes from 36 m (past the last observation at 28.5 m) to the end.
    let past = 30..bent.len();
    let rising = |y: &[f64]| y.windows(2).all(|w| w[1] >= w[0] - 1e-9);
    let falling = |y: &[f64]| y.windows(2).all(|w| w[1] <= w[0] + 1e-9);
    assert!(rising(&bent[past.clone()]), "{:?}", &bent[past.clone()]);
    assert!(falling(&flat[past.clone()]), "{:?}", &flat[past]);
}

/// A bent map re-solves the whole chain: after every accepted observation the estimate is the
/// exact solve's.
#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn a_bent_map_is_solved_exactly_at_every_observation() {
    let prior = straight(200, 1.2);
    let mut host = Host::new(200, 400, 64).with_bend();
    let mut map = RouteMap::<E>::try_new(config(2.0), envelope(), &prior, host.storage()).unwrap();
    let mut exact = Vec::new();
    for k in 0..12 {
        let along = 100.0 + 1.0 * k as f64;
        map.add_observation(CablePoint::new(along, 5.0 + 0.05 * along), k as f64)
            .unwrap();
        let after: Vec<f64> = map.nodes().map(|n| n.estimate.normal_m).collect();
        map.solve_full().unwrap();
        exact.clear();
        exact.extend(map.nodes().map(|n| n.estimate.normal_m));
        for (a, b) in after.iter().zip(&exact) {
            assert!((a - b).abs() < 1e-6, "{a} against the exact {b}");
        }
    }
    assert!(map.accepted_count() > 0);
}

/// With no observation every residual is zero: the map stays on its prior, whatever its
/// shape.
#[test]
fn a_bent_map_without_observations_is_its_prior() {
    let prior: Vec<CablePoint> = (0..40)
        .map(|i| {
            let x = 1.2 * i as f64;
            CablePoint::new(x, 3.0 * (x / 15.0).sin())
        })
        .collect();
    let mut host = Host::new(40, 80, 16).with_bend();
    let map = RouteMap::<E>::try_new(config(2.0), envelope(), &prior, host.storage()).unwrap();
    for (node, p) in map.nodes().zip(&prior) {
        assert!((node.estimate.normal_m - p.normal_m).abs() < 1e-9);
        assert!((node.estimate.along_m - p.along_m).abs() < 1e-9);
        assert!(node.marginal_std_m.is_finite() && node.marginal_std_m > 0.0);
    }
}
