//! The paper's cost function (`RouteMapSettings::paper_method`): its anchor only keeps the
//! problem well posed. A hundred times weaker moves no estimate by more than a millimetre,
//! and one accepted run moves the route (almost) all the way onto it, as in the paper.

mod route_common;

use cable_frame::CablePoint;
use cable_graph::route::RouteMapSettings;
use cable_graph::{AnchorCorrelation, Kernel, RouteMap, RouteMapConfig};
use route_common::{Host, envelope};

/// The trial's geometry: 100 nodes 1.2 m apart on a prior 7.5 m off the cable; two runs of
/// four observations on the cable (at y = -7.5 m), 40 m apart. Returns each node's estimate.
fn solve(config: RouteMapConfig) -> Vec<f64> {
    let prior: Vec<CablePoint> = (0..100)
        .map(|i| CablePoint::new(1.2 * i as f64, 0.0))
        .collect();
    let mut host = Host::new(100, 100, 32);
    let mut map = RouteMap::try_new(config, envelope(), &prior, host.storage()).unwrap();
    let mut t = 0.0;
    for x0 in [30.0, 70.0] {
        for k in 0..4 {
            map.add_observation(CablePoint::new(x0 + 0.9 * k as f64, -7.5), t)
                .unwrap();
            t += 1.0;
        }
        map.end_run();
    }
    map.solve_full().unwrap();
    map.nodes().map(|n| n.estimate.normal_m).collect()
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn a_much_weaker_anchor_moves_no_estimate() {
    let paper = RouteMapSettings::paper_method();
    assert_eq!(paper.kernel, Kernel::Quadratic);
    let weak = solve(paper.build().unwrap());
    let weaker = solve(
        paper
            .build()
            .unwrap()
            .with_anchor(
                100.0 * RouteMapSettings::WELL_POSED_ANCHOR_SIGMA_M,
                AnchorCorrelation::Independent,
            )
            .unwrap(),
    );
    for (i, (a, b)) in weak.iter().zip(&weaker).enumerate() {
        assert!((a - b).abs() < 1e-3, "node {i}: {a} against {b}");
    }
    // Onto the observations, at the observed nodes (the paper's map moved all the way).
    let at_run = weak[27];
    assert!((at_run + 7.5).abs() < 0.01, "node 27 at {at_run}");
    // The shared sigma_max anchors of the improved rules hold the route back a little.
    let anchored = solve(RouteMapConfig::paper_trial());
    assert!(
        anchored[27] > at_run + 0.05,
        "{} against {at_run}",
        anchored[27]
    );
}
