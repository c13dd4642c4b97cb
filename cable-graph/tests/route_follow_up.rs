//! The follow-up survey that keeps the first survey's evidence (`RouteMap::continue_follow_up`)
//! against the paper's hand-over (`RouteMap::start_follow_up`).

mod route_common;

use cable_frame::CablePoint;
use cable_graph::route::{Capacity, RouteMapSettings};
use cable_graph::{RouteError, RouteMap, RouteNode};
use route_common::{E, Host, envelope, paper_map};

fn straight(n: usize, spacing: f64, y: f64) -> Vec<CablePoint> {
    (0..n)
        .map(|i| CablePoint::new(spacing * i as f64, y))
        .collect()
}

fn snapshot(map: &RouteMap<'_, E>) -> Vec<RouteNode> {
    map.nodes().collect()
}

/// `count` observations `step` apart along x at lateral `y`, from time `t0`; the run is then
/// ended. Returns the last outcome's factor count.
fn feed_run(
    map: &mut RouteMap<'_, E>,
    x0: f64,
    step: f64,
    y: f64,
    count: usize,
    t0: f64,
) -> Result<usize, RouteError> {
    let mut factors = 0;
    for i in 0..count {
        let outcome =
            map.add_observation(CablePoint::new(x0 + step * i as f64, y), t0 + i as f64)?;
        if let cable_graph::FilterOutcome::Accepted { report, .. } = outcome {
            factors = report.observation_factors;
        }
    }
    map.end_run();
    Ok(factors)
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn the_graph_is_continued_as_it_was() {
    let prior = straight(100, 1.2, 7.5);
    let mut host = Host::new(100, 200, 64);
    let mut map = paper_map(&prior, &mut host);
    feed_run(&mut map, 30.0, 0.9, 0.0, 5, 0.0).unwrap();
    // A pending run, which the follow-up drops.
    map.add_observation(CablePoint::new(80.0, 0.0), 10.0)
        .unwrap();
    map.solve_full().unwrap();
    let first = snapshot(&map);
    map.continue_follow_up().unwrap();
    let second = snapshot(&map);
    assert_eq!(map.accepted_count(), 5);
    assert_eq!(map.current_run(), (0, false));
    for (a, b) in first.iter().zip(&second) {
        // The prior is not moved: the kept factors hold what was seen.
        assert_eq!(b.prior, a.prior);
        assert!((b.estimate.normal_m - a.estimate.normal_m).abs() < 1e-9);
        assert_eq!(b.sigma_m, a.sigma_m);
    }
    // The kept factors are still solved for: a full solve changes nothing.
    map.solve_full().unwrap();
    for (a, b) in second.iter().zip(snapshot(&map).iter()) {
        assert!((b.estimate.normal_m - a.estimate.normal_m).abs() < 1e-9);
    }
}

/// The first survey saw the cable at `y = 0` over 30 to 33.6 m; the follow-up sees it at
/// `y = -2` there. Kept, the two runs weigh the same and the route settles between them;
/// with the paper's hand-over the first run's factors are gone and the second wins.
#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn a_confirmed_section_is_refined_not_erased() {
    let prior = straight(100, 1.2, 7.5);
    let mut kept_host = Host::new(100, 200, 64);
    let mut reset_host = Host::new(100, 200, 64);
    let config = RouteMapSettings::paper_trial()
        .without_robust_kernel()
        .build()
        .unwrap();
    let mut kept = RouteMap::try_new(config, envelope(), &prior, kept_host.storage()).unwrap();
    let mut reset = RouteMap::try_new(config, envelope(), &prior, reset_host.storage()).unwrap();
    let first = feed_run(&mut kept, 30.0, 0.9, 0.0, 5, 0.0).unwrap();
    feed_run(&mut reset, 30.0, 0.9, 0.0, 5, 0.0).unwrap();
    kept.continue_follow_up().unwrap();
    reset.start_follow_up().unwrap();
    let second = feed_run(&mut kept, 33.6, -0.9, -2.0, 5, 20.0).unwrap();
    feed_run(&mut reset, 33.6, -0.9, -2.0, 5, 20.0).unwrap();
    // Both surveys' factors are in the kept graph.
    assert_eq!(second, 2 * first);
    let (y_kept, y_reset) = (
        kept.lateral_m(31.8).unwrap(),
        reset.lateral_m(31.8).unwrap(),
    );
    assert!((y_kept + 1.0).abs() < 0.3, "{y_kept}");
    assert!(y_reset < -1.5, "{y_reset}");
}

/// Factor storage for the first survey only: the follow-up's run is refused and the map,
/// with the first survey's evidence, is exactly as it was.
#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn full_factor_storage_refuses_the_new_run_and_keeps_the_old() {
    let prior = straight(100, 1.2, 7.5);
    let mut host = Host::new(100, 4, 64);
    let mut map = paper_map(&prior, &mut host);
    // 3.6 m at 1.2 m spacing: the factors of nodes 25 to 28.
    assert_eq!(feed_run(&mut map, 30.0, 0.9, 0.0, 5, 0.0).unwrap(), 4);
    map.continue_follow_up().unwrap();
    let before = snapshot(&map);
    let refused = feed_run(&mut map, 60.0, 0.9, 0.0, 5, 20.0);
    assert_eq!(
        refused,
        Err(RouteError::CapacityExhausted {
            what: Capacity::Factors,
            capacity: 4
        })
    );
    map.solve_full().unwrap();
    for (a, b) in before.iter().zip(snapshot(&map).iter()) {
        assert!((b.estimate.normal_m - a.estimate.normal_m).abs() < 1e-9);
    }
    assert!(map.lateral_m(31.8).unwrap().abs() < 1.0);
}

#[test]
fn an_idle_map_refuses() {
    let mut host = Host::new(10, 10, 8);
    let prior = straight(10, 1.0, 0.0);
    let mut map = paper_map(&prior, &mut host);
    assert_eq!(map.continue_follow_up(), Ok(()));
    let mut idle = Box::new(cable_graph::OwnedRouteMap::<64, 10, 8>::idle(
        cable_graph::RouteBuffers::new(),
    ));
    assert_eq!(idle.continue_follow_up(), Err(RouteError::TooFewNodes));
}
