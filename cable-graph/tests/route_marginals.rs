//! The `marginals` feature: with it (the default) every solve leaves finite marginal
//! standard deviations on the nodes it solved; without it (`--no-default-features`, as
//! firmware builds) they are infinite and the report says so, while the estimate is solved
//! all the same. CI runs this file in both configurations.

mod route_common;

use cable_frame::CablePoint;
use cable_graph::{FilterOutcome, SolveReport};
use route_common::{Host, paper_map};

/// A 60-node route 1 m apart, 3 m off a straight cable at `y_c = 0`, and one run of
/// observations of the cable over its middle: the reports of its accepted observations and
/// the map's nodes after the end-of-survey solve.
fn survey() -> (Vec<SolveReport>, SolveReport, Vec<(f64, f64)>) {
    let n = 60;
    let prior: Vec<CablePoint> = (0..n).map(|i| CablePoint::new(i as f64, 3.0)).collect();
    let mut host = Host::new(n, 4 * n, 64);
    let mut map = paper_map(&prior, &mut host);
    let mut reports = Vec::new();
    for j in 0..40 {
        let seen = CablePoint::new(10.0 + 0.5 * f64::from(j), 0.0);
        if let FilterOutcome::Accepted { report, .. } =
            map.add_observation(seen, f64::from(j)).unwrap()
        {
            reports.push(report);
        }
    }
    let end = map.solve_full().unwrap();
    let nodes = map
        .nodes()
        .map(|node| (node.estimate.normal_m, node.marginal_std_m))
        .collect();
    (reports, end, nodes)
}

#[test]
fn marginals_follow_the_feature() {
    let (reports, end, nodes) = survey();
    assert!(!reports.is_empty(), "no observation was accepted");
    let on = cfg!(feature = "marginals");
    for report in reports.iter().chain([&end]) {
        assert_eq!(report.marginals, on, "{report:?}");
    }
    for (i, &(_, std_m)) in nodes.iter().enumerate() {
        if on {
            assert!(std_m.is_finite() && std_m > 0.0, "node {i}: {std_m}");
        } else {
            assert_eq!(std_m, f64::INFINITY, "node {i}");
        }
    }
}

#[test]
fn the_estimate_is_solved_without_marginals_too() {
    let (_, end, nodes) = survey();
    assert!(end.solver.termination.is_converged(), "{end:?}");
    // The observed stretch (x_c 10 to 29.5 m) is pulled from the prior's 3 m onto the cable.
    for (i, &(y_m, _)) in nodes.iter().enumerate().take(28).skip(12) {
        assert!(y_m.abs() < 0.5, "node {i}: {y_m}");
    }
}
