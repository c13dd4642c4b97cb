//! Route map: filter, association, envelope, invariants and bad input.

mod route_common;

use cable_catenary::{CableParams, Envelope, SigmaLimits};
use cable_frame::CablePoint;
use cable_graph::route::{BETWEEN_ZERO, Capacity, MAX_COORDINATE_M, MIN_SIGMA_M, UNARY_ZERO};
use cable_graph::{
    AnchorCorrelation, FactorSlot, FilterOutcome, Kernel, NodeScratch, NodeSlot, ObservationSlot,
    RouteBuffers, RouteError, RouteMap, RouteMapConfig, RouteNode, RouteSlices, RouteStorage,
};
use nalgebra::{Matrix2, Vector2};
use proptest::prelude::*;
use route_common::{E, Host, envelope, paper_map};

fn straight(n: usize, spacing: f64, start: f64, y: f64) -> Vec<CablePoint> {
    (0..n)
        .map(|i| CablePoint::new(start + spacing * i as f64, y))
        .collect()
}

fn snapshot<const N: usize>(map: &RouteMap<'_, N>) -> Vec<RouteNode> {
    map.nodes().collect()
}

/// Feed a clean run: `count` observations `step` apart along x at lateral `y`.
fn feed_run(map: &mut RouteMap<'_, E>, x0: f64, step: f64, y: f64, count: usize, t0: f64) {
    for i in 0..count {
        map.add_observation(CablePoint::new(x0 + step * i as f64, y), t0 + i as f64)
            .unwrap();
    }
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn outcomes_of_a_clean_run() {
    let prior = straight(50, 1.0, 0.0, 0.0);
    let mut host = Host::new(50, 50, 32);
    let mut map = paper_map(&prior, &mut host);
    let o = |map: &mut RouteMap<'_, E>, x: f64, t: f64| {
        map.add_observation(CablePoint::new(x, 1.0), t).unwrap()
    };
    assert_eq!(o(&mut map, 10.0, 0.0), FilterOutcome::NewRun);
    assert_eq!(
        o(&mut map, 11.0, 1.0),
        FilterOutcome::Pending { run_len: 2 }
    );
    assert!(matches!(
        o(&mut map, 12.0, 2.0),
        FilterOutcome::Accepted { run_len: 3, .. }
    ));
    assert!(matches!(
        o(&mut map, 13.0, 3.0),
        FilterOutcome::Accepted { run_len: 4, .. }
    ));
    assert_eq!(map.accepted_count(), 4);
    // A jump beyond d_obs starts a new run, and its first two observations do nothing.
    assert_eq!(o(&mut map, 20.0, 4.0), FilterOutcome::NewRun);
    assert_eq!(
        o(&mut map, 21.0, 5.0),
        FilterOutcome::Pending { run_len: 2 }
    );
    assert_eq!(map.accepted_count(), 4);
    // end_run breaks it even though the next one is close.
    map.end_run();
    assert_eq!(map.current_run(), (0, false));
    assert_eq!(o(&mut map, 21.5, 6.0), FilterOutcome::NewRun);
    assert_eq!(map.accepted_count(), 4);
}

#[test]
fn a_detection_exactly_d_obs_away_continues_the_run() {
    let prior = straight(50, 1.0, 0.0, 0.0);
    let mut host = Host::new(50, 50, 32);
    let mut map = paper_map(&prior, &mut host);
    map.add_observation(CablePoint::new(10.0, 0.0), 0.0)
        .unwrap();
    let next = map
        .add_observation(CablePoint::new(10.0, 2.0), 1.0)
        .unwrap();
    assert_eq!(next, FilterOutcome::Pending { run_len: 2 });
    let far = map
        .add_observation(CablePoint::new(10.0, 4.0 + 1e-9), 2.0)
        .unwrap();
    assert_eq!(far, FilterOutcome::NewRun);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(miri) { 1 } else { 64 }))]

    /// However many detections arrive, none is accepted if each is more than d_obs from the
    /// previous one.
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn isolated_detections_are_never_accepted(
        steps in proptest::collection::vec((2.01f64..6.0, -3.0f64..3.0), 1..40),
        y0 in -10.0f64..10.0,
    ) {
        let prior = straight(80, 1.2, 0.0, 0.0);
        let mut host = Host::new(80, 80, 64);
        let mut map = RouteMap::try_new(
            RouteMapConfig::paper_trial(), envelope(), &prior, host.storage(),
        ).unwrap();
        let before = snapshot(&map);
        let mut p = CablePoint::new(1.0, y0);
        for (i, (dist, angle)) in steps.iter().enumerate() {
            let q = CablePoint::new(p.along_m + dist * angle.cos().abs(), p.normal_m + dist * angle.sin());
            // Keep it on the route: wrap to the start.
            let q = if q.along_m > 94.0 { CablePoint::new(q.along_m - 90.0, q.normal_m) } else { q };
            prop_assume!(((q.along_m - p.along_m).powi(2) + (q.normal_m - p.normal_m).powi(2)).sqrt() > 2.0);
            let out = map.add_observation(q, i as f64).unwrap();
            prop_assert_eq!(out, FilterOutcome::NewRun);
            p = q;
        }
        prop_assert_eq!(map.accepted_count(), 0);
        prop_assert_eq!(snapshot(&map), before);
    }

    /// A run whose consecutive observations are within d_obs is always accepted at its N_obs-th
    /// observation, and every later one is accepted too.
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn clean_runs_are_always_accepted(
        x0 in 0.0f64..60.0,
        y0 in -12.0f64..12.0,
        steps in proptest::collection::vec((0.0f64..1.99, -1.0f64..1.0), 2..12),
        n_obs in 2usize..5,
    ) {
        let config = RouteMapConfig::try_new(3.0, 2.0, n_obs).unwrap();
        let prior = straight(80, 1.2, 0.0, 0.0);
        let mut host = Host::new(80, 160, 64);
        let mut map = RouteMap::try_new(config, envelope(), &prior, host.storage()).unwrap();
        let mut p = CablePoint::new(x0, y0);
        prop_assert_eq!(map.add_observation(p, 0.0).unwrap(), FilterOutcome::NewRun);
        for (i, (dist, angle)) in steps.iter().enumerate() {
            p = CablePoint::new(p.along_m + dist * angle.cos(), p.normal_m + dist * angle.sin());
            let out = map.add_observation(p, 1.0 + i as f64).unwrap();
            let run_len = i + 2;
            if run_len < n_obs {
                prop_assert_eq!(out, FilterOutcome::Pending { run_len });
            } else {
                let accepted = matches!(out, FilterOutcome::Accepted { run_len: r, .. } if r == run_len);
                prop_assert!(accepted, "{:?}", out);
            }
        }
        let total = steps.len() + 1;
        prop_assert_eq!(map.accepted_count(), if total >= n_obs { total } else { 0 });
    }

    /// Translating the prior and the observations (along and across) translates the solution.
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn translation_equivariance(
        shape in proptest::collection::vec(-2.0f64..2.0, 40),
        obs_y in -10.0f64..10.0,
        obs_x in 5.0f64..35.0,
        dx in -1e4f64..1e4,
        dy in -50.0f64..50.0,
    ) {
        let solve = |dx: f64, dy: f64| -> Vec<RouteNode> {
            let prior: Vec<CablePoint> = shape
                .iter()
                .enumerate()
                .map(|(i, y)| CablePoint::new(dx + i as f64, dy + y))
                .collect();
            let mut host = Host::new(40, 40, 16);
            let mut map = RouteMap::try_new(
                RouteMapConfig::paper_trial(), envelope(), &prior, host.storage(),
            ).unwrap();
            for i in 0..4 {
                let p = CablePoint::new(dx + obs_x + 0.9 * i as f64, dy + obs_y + 0.2 * i as f64);
                map.add_observation(p, i as f64).unwrap();
            }
            snapshot(&map)
        };
        let base = solve(0.0, 0.0);
        let moved = solve(dx, dy);
        for (a, b) in base.iter().zip(&moved) {
            prop_assert!((b.estimate.along_m - a.estimate.along_m - dx).abs() < 1e-6);
            prop_assert!((b.estimate.normal_m - a.estimate.normal_m - dy).abs() < 1e-6,
                "{} vs {}", b.estimate.normal_m - dy, a.estimate.normal_m);
            prop_assert!((b.sigma_m - a.sigma_m).abs() < 1e-9);
            prop_assert!((b.marginal_std_m - a.marginal_std_m).abs() < 1e-6 * a.marginal_std_m.max(1.0));
        }
    }

    /// The envelope: never below sigma_min, never above sigma_max, sigma_max with nothing
    /// observed; at nodes it is exactly sigma of the brute-force nearest distance, and between
    /// nodes never narrower than that and at most half a spacing wider.
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn envelope_bounds_and_brute_force(
        runs in proptest::collection::vec((-1.0f64..98.0, -5.0f64..5.0, 3usize..6), 0..5),
        queries in proptest::collection::vec(-5.0f64..110.0, 20),
    ) {
        let prior = straight(85, 1.2, 0.0, 0.0);
        let mut host = Host::new(85, 400, 64);
        let mut map = RouteMap::try_new(
            RouteMapConfig::paper_trial(), envelope(), &prior, host.storage(),
        ).unwrap();
        let env = envelope();
        let limits = SigmaLimits::PAPER_TRIAL;
        for q in &queries {
            prop_assert_eq!(map.sigma_m(*q), limits.max_m());
        }
        let mut t = 0.0;
        for (x, y, count) in &runs {
            map.end_run();
            for i in 0..*count {
                map.add_observation(CablePoint::new(x + 0.7 * i as f64, *y), t).unwrap();
                t += 1.0;
            }
        }
        let sources: Vec<f64> = map.observations().map(|(p, _)| p.along_m.clamp(0.0, 100.8)).collect();
        let brute = |p: f64| -> Option<f64> {
            let pc = p.clamp(0.0, 100.8);
            sources.iter().map(|a| (pc - a).abs()).reduce(f64::min).map(|d| d + (p - pc).abs())
        };
        for node in map.nodes() {
            prop_assert!(node.sigma_m >= limits.min_m() && node.sigma_m <= limits.max_m());
            let expected = brute(node.prior.along_m).map_or(limits.max_m(), |d| env.sigma_m(d));
            prop_assert!((node.sigma_m - expected).abs() < 1e-12);
        }
        for q in &queries {
            let s = map.sigma_m(*q);
            // The one-lookup query answers both, bit for bit, where the centre is defined.
            let bits = |(y, s): (f64, f64)| (y.to_bits(), s.to_bits());
            prop_assert_eq!(
                map.lateral_and_sigma_m(*q).map(bits),
                map.lateral_m(*q).map(|y| bits((y, s)))
            );
            prop_assert!(s >= limits.min_m() && s <= limits.max_m());
            match brute(*q) {
                None => prop_assert_eq!(s, limits.max_m()),
                Some(d) => {
                    prop_assert!(s >= env.sigma_m(d) - 1e-12);
                    prop_assert!(s <= env.sigma_m(d + 0.6) + 1e-12);
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(miri) { 1 } else { 32 }))]

    /// Any clean run pulls every node towards it (none overshoots), the nodes at the run
    /// end up closer to it than anything else, and the displacement stays smooth.
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn a_run_pulls_the_route_smoothly(
        x0 in 2.0f64..110.0,
        offset in prop_oneof![-12.0f64..-1.0, 1.0f64..12.0],
        wiggle in proptest::collection::vec(-1.0f64..1.0, 100),
        count in 3usize..8,
    ) {
        let prior: Vec<CablePoint> = wiggle
            .iter()
            .enumerate()
            .map(|(i, w)| CablePoint::new(1.2 * i as f64, 0.5 * w))
            .collect();
        let mut host = Host::new(100, 100, 32);
        let mut map = RouteMap::try_new(
            RouteMapConfig::paper_trial(), envelope(), &prior, host.storage(),
        ).unwrap();
        // The run follows the prior's shape, `offset` to one side.
        let step = 0.9;
        let mut run = Vec::new();
        for i in 0..count {
            let x = (x0 + step * i as f64).min(118.8);
            // The prior's own lateral at x (linear between nodes), not the moving estimate.
            let k = ((x / 1.2) as usize).min(98);
            let t = (x - 1.2 * k as f64) / 1.2;
            let y = prior[k].normal_m + t * (prior[k + 1].normal_m - prior[k].normal_m) + offset;
            map.add_observation(CablePoint::new(x, y), i as f64).unwrap();
            run.push((x, y));
        }
        // Association interpolates the run between its own observations, whose breakpoints
        // are not the prior's: at a node inside the run the target can lie a little beyond
        // `offset` from the prior node when the prior bends there. No node may move further
        // than the furthest such target.
        let furthest_target = prior
            .iter()
            .filter_map(|node| {
                run.windows(2).find_map(|w| {
                    let ((xa, ya), (xb, yb)) = (w[0], w[1]);
                    (xb > xa && node.along_m >= xa && node.along_m <= xb).then(|| {
                        let y = ya + (node.along_m - xa) / (xb - xa) * (yb - ya);
                        (y - node.normal_m) / offset
                    })
                })
            })
            .fold(1.0_f64, f64::max);
        let shift: Vec<f64> = map
            .nodes()
            .map(|n| (n.estimate.normal_m - n.prior.normal_m) / offset)
            .collect();
        for s in &shift {
            prop_assert!(*s > 0.0 && *s < furthest_target + 1e-9, "{} > {}", s, furthest_target);
        }
        for w in shift.windows(3) {
            prop_assert!((w[0] - 2.0 * w[1] + w[2]).abs() < 0.01, "{:?}", w);
        }
        // Largest at the run: the node nearest its middle moved (nearly) the most.
        let middle = (x0 + step * (count - 1) as f64 / 2.0).min(118.8);
        let k = ((middle / 1.2).round() as usize).min(99);
        let most = shift.iter().copied().fold(0.0, f64::max);
        prop_assert!(shift[k] > most - 1e-3, "{} vs {}", shift[k], most);
    }
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn one_run_pulls_the_route_smoothly() {
    let n = 100;
    let prior = straight(n, 1.2, 0.0, 7.5);
    let mut host = Host::new(n, n, 32);
    let mut map = paper_map(&prior, &mut host);
    feed_run(&mut map, 60.0, 0.9, 0.0, 4, 0.0);
    let nodes = snapshot(&map);
    let shift: Vec<f64> = nodes
        .iter()
        .map(|n| n.prior.normal_m - n.estimate.normal_m)
        .collect();
    // Every node moves towards the run, none overshoots it.
    for s in &shift {
        assert!(*s > 0.0 && *s < 7.5 + 1e-9, "{s}");
    }
    // Smooth: the displacement's second difference is tiny next to the displacement.
    for w in shift.windows(3) {
        assert!((w[0] - 2.0 * w[1] + w[2]).abs() < 0.05, "{w:?}");
    }
    // Closest to the run, less far away.
    let at_run = map.lateral_m(61.35).unwrap();
    assert!(at_run.abs() < 1.0, "{at_run}");
    assert!(nodes[0].estimate.normal_m > at_run);
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn strong_straight_run_is_interpolated_onto_the_nodes() {
    // A run along a sloped straight line with a tiny sigma and no kernel: the nodes in its
    // span go onto the line (checked against the line itself, not the implementation).
    let config = RouteMapConfig::try_new(1e-3, 2.0, 3)
        .unwrap()
        .with_kernel(Kernel::Quadratic)
        .unwrap();
    let prior = straight(60, 1.0, 0.0, 0.0);
    let mut host = Host::new(60, 60, 32);
    let mut map = RouteMap::try_new(config, envelope(), &prior, host.storage()).unwrap();
    let line = |x: f64| 3.0 + 0.05 * (x - 20.0);
    for (i, x) in [20.3, 21.9, 21.1, 22.9, 24.5, 25.0].iter().enumerate() {
        map.add_observation(CablePoint::new(*x, line(*x)), i as f64)
            .unwrap();
    }
    for node in map.nodes() {
        let x = node.prior.along_m;
        if (20.3..=25.0).contains(&x) {
            assert!(
                (node.estimate.normal_m - line(x)).abs() < 5e-3,
                "{x}: {} vs {}",
                node.estimate.normal_m,
                line(x)
            );
        }
    }
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn bad_input_leaves_the_map_exactly_as_it_was() {
    let prior = straight(30, 1.0, 0.0, 2.0);
    // Room for 6 observations and 3 factors.
    let mut host = Host::new(30, 3, 6);
    let mut map = paper_map(&prior, &mut host);
    feed_run(&mut map, 10.0, 0.5, 0.0, 3, 0.0); // spans 1 m: nodes 10 and 11
    let before = snapshot(&map);
    let state = (map.accepted_count(), map.current_run());
    let check = |map: &RouteMap<'_, E>| {
        assert_eq!(snapshot(map), before);
        assert_eq!((map.accepted_count(), map.current_run()), state);
    };
    let bad = [
        (
            CablePoint::new(f64::NAN, 0.0),
            5.0,
            RouteError::NonFiniteObservation,
        ),
        (
            CablePoint::new(11.5, f64::INFINITY),
            5.0,
            RouteError::NonFiniteObservation,
        ),
        (
            CablePoint::new(11.5, 0.0),
            f64::NAN,
            RouteError::NonFiniteObservation,
        ),
        (
            CablePoint::new(-1.01, 0.0),
            5.0,
            RouteError::ObservationOffRoute,
        ),
        (
            CablePoint::new(30.01, 0.0),
            5.0,
            RouteError::ObservationOffRoute,
        ),
        (
            CablePoint::new(11.5, 1.000_000_1 * MAX_COORDINATE_M),
            5.0,
            RouteError::ObservationOffRoute,
        ),
        (
            CablePoint::new(11.5, -f64::MAX),
            5.0,
            RouteError::ObservationOffRoute,
        ),
        (CablePoint::new(11.5, 0.0), 1.0, RouteError::TimeReversed),
    ];
    for (p, t, e) in bad {
        assert_eq!(map.add_observation(p, t), Err(e));
        check(&map);
    }
    // Factor capacity: extending the run to 13.9 m needs 4 factors, only 3 fit.
    assert_eq!(
        map.add_observation(CablePoint::new(12.0, 0.0), 5.0)
            .map(|o| o.is_accepted()),
        Ok(true)
    ); // 10..12: 3 factors
    let before = snapshot(&map);
    let state = (map.accepted_count(), map.current_run());
    // Everything the map holds, its storage's free slots included.
    let whole = format!("{map:?}");
    assert_eq!(
        map.add_observation(CablePoint::new(13.9, 0.0), 6.0),
        Err(RouteError::CapacityExhausted {
            what: Capacity::Factors,
            capacity: 3
        })
    );
    assert_eq!(format!("{map:?}"), whole);
    assert_eq!(snapshot(&map), before);
    assert_eq!((map.accepted_count(), map.current_run()), state);
    // Observation capacity: 4 stored, 2 more fit, the 7th does not.
    map.add_observation(CablePoint::new(12.5, 0.0), 7.0)
        .unwrap(); // span 2.5: 3 factors
    map.add_observation(CablePoint::new(12.9, 0.0), 8.0)
        .unwrap();
    let before = snapshot(&map);
    let state = (map.accepted_count(), map.current_run());
    assert_eq!(
        map.add_observation(CablePoint::new(12.95, 0.0), 9.0),
        Err(RouteError::CapacityExhausted {
            what: Capacity::Observations,
            capacity: 6
        })
    );
    assert_eq!(
        map.add_observation(CablePoint::new(20.0, 0.0), 9.0),
        Err(RouteError::CapacityExhausted {
            what: Capacity::Observations,
            capacity: 6
        })
    );
    assert_eq!(snapshot(&map), before);
    assert_eq!((map.accepted_count(), map.current_run()), state);
}

/// At the coordinate limit, with the prior at one edge and the observations at the other and
/// the smallest observation sigma, every weighted square stays finite: the run is accepted and
/// solved, and the estimate is finite.
#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn opposite_coordinate_limits_solve_finitely() {
    let prior = straight(30, 1.0, 0.0, -MAX_COORDINATE_M);
    let config = RouteMapConfig::try_new(MIN_SIGMA_M, 3.0, 3)
        .unwrap()
        .with_kernel(Kernel::Quadratic)
        .unwrap();
    let mut host = Host::new(30, 30, 8);
    let mut map = RouteMap::try_new(config, envelope(), &prior, host.storage()).unwrap();
    for (i, x) in [10.0, 10.5, 11.0, 11.5].into_iter().enumerate() {
        map.add_observation(CablePoint::new(x, MAX_COORDINATE_M), i as f64)
            .unwrap();
    }
    assert_eq!(map.accepted_count(), 4);
    assert!(map.solve_full().is_ok());
    assert!(map.nodes().all(|node| node.estimate.is_finite()));
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn construction_errors() {
    let config = RouteMapConfig::paper_trial();
    let ok = straight(10, 1.0, 0.0, 0.0);
    let mut host = Host::new(10, 10, 4);
    let try_prior = |prior: &[CablePoint], host: &mut Host| {
        RouteMap::try_new(config, envelope(), prior, host.storage()).map(|_| ())
    };
    assert_eq!(try_prior(&ok[..1], &mut host), Err(RouteError::TooFewNodes));
    assert_eq!(try_prior(&[], &mut host), Err(RouteError::TooFewNodes));
    let mut nan = ok.clone();
    nan[3].normal_m = f64::NAN;
    assert_eq!(
        try_prior(&nan, &mut host),
        Err(RouteError::NonFinitePrior { index: 3 })
    );
    let mut far = ok.clone();
    far[2].normal_m = -2.0 * MAX_COORDINATE_M;
    assert_eq!(
        try_prior(&far, &mut host),
        Err(RouteError::NonFinitePrior { index: 2 })
    );
    let mut back = ok.clone();
    back.swap(4, 5);
    assert!(matches!(
        try_prior(&back, &mut host),
        Err(RouteError::PriorNotIncreasing { .. })
    ));
    let mut uneven = ok.clone();
    uneven[5].along_m += 0.1;
    assert!(matches!(
        try_prior(&uneven, &mut host),
        Err(RouteError::PriorNotEvenlySpaced { .. })
    ));
    let long = straight(11, 1.0, 0.0, 0.0);
    assert!(matches!(
        try_prior(&long, &mut host),
        Err(RouteError::StorageTooSmall {
            what: Capacity::Nodes,
            required: 11,
            provided: 10
        })
    ));
    let other = Envelope::<E>::try_new(
        CableParams::PAPER_TRIAL,
        SigmaLimits::try_new(1.0, 10.0).unwrap(),
        0.1,
    )
    .unwrap();
    // The envelope owns the limits: the map takes them from it.
    let map = RouteMap::try_new(config, other, &ok, host.storage()).unwrap();
    assert_eq!(map.sigma_m(5.0), 10.0);
    assert_eq!(
        map.envelope().limits(),
        SigmaLimits::try_new(1.0, 10.0).unwrap()
    );
    assert!(RouteMapConfig::try_new(3.0, 2.0, 1).is_err());
    assert!(RouteMapConfig::try_new(f64::NAN, 2.0, 3).is_err());
    assert!(RouteMapConfig::try_new(3.0, -2.0, 3).is_err());
    assert!(config.with_max_iterations(0).is_err());
    assert!(config.with_along_sigma_m(0.0).is_err());
    assert!(
        config
            .with_anchor(f64::INFINITY, AnchorCorrelation::Independent)
            .is_err()
    );
    // Storage: fewer than two nodes, or too few unary entries.
    let (mut a, mut b, mut c, mut d, mut e, mut f, mut g, mut h) = (
        vec![NodeSlot::ZERO; 1],
        vec![FactorSlot::ZERO; 1],
        vec![Vector2::zeros(); 1],
        vec![Matrix2::zeros(); 1],
        vec![BETWEEN_ZERO; 1],
        vec![UNARY_ZERO; 1],
        vec![NodeScratch::ZERO; 1],
        vec![ObservationSlot::ZERO; 1],
    );
    assert!(matches!(
        RouteStorage::try_new(RouteSlices {
            nodes: &mut a,
            factors: &mut b,
            estimate: &mut c,
            covariance: &mut d,
            between: &mut e,
            unary: &mut f,
            workspace: &mut g,
            observations: &mut h,
        }),
        Err(RouteError::StorageTooSmall {
            what: Capacity::Nodes,
            ..
        })
    ));
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn static_buffers_give_the_same_map_as_vectors() {
    let prior = straight(100, 1.2, 0.0, 7.5);
    let mut host = Host::new(100, 200, 64);
    let mut buffers = Box::new(RouteBuffers::<100, 64>::new());
    let mut a = paper_map(&prior, &mut host);
    let mut b = RouteMap::try_new(
        RouteMapConfig::paper_trial(),
        envelope(),
        &prior,
        buffers.storage(),
    )
    .unwrap();
    feed_run(&mut a, 30.0, 0.9, 0.0, 5, 0.0);
    feed_run(&mut b, 30.0, 0.9, 0.0, 5, 0.0);
    assert_eq!(snapshot(&a), snapshot(&b));
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn follow_up_keeps_route_and_envelope_and_resets_the_filter() {
    let prior = straight(100, 1.2, 0.0, 7.5);
    let mut host = Host::new(100, 100, 64);
    let mut map = paper_map(&prior, &mut host);
    feed_run(&mut map, 30.0, 0.9, 0.0, 4, 0.0);
    map.add_observation(CablePoint::new(80.0, 0.0), 10.0)
        .unwrap(); // pending
    let first = snapshot(&map);
    map.start_follow_up().unwrap();
    let second = snapshot(&map);
    assert_eq!(map.accepted_count(), 4);
    assert_eq!(map.current_run(), (0, false));
    for (a, b) in first.iter().zip(&second) {
        assert_eq!(b.prior.along_m, a.prior.along_m);
        assert!((b.prior.normal_m - a.estimate.normal_m).abs() < 1e-12);
        assert!((b.estimate.normal_m - a.estimate.normal_m).abs() < 1e-9);
        assert_eq!(b.sigma_m, a.sigma_m);
    }
    // Solving again with no new observation changes nothing.
    map.solve().unwrap();
    for (a, b) in second.iter().zip(snapshot(&map).iter()) {
        assert!((b.estimate.normal_m - a.estimate.normal_m).abs() < 1e-9);
    }
    // A new run in the follow-up pulls the updated route further.
    feed_run(&mut map, 60.0, -0.9, -2.0, 4, 20.0);
    assert!(map.lateral_m(58.5).unwrap() < second[49].estimate.normal_m - 1.0);
}

#[test]
fn queries_outside_the_route_and_nan() {
    let prior = straight(10, 1.0, 5.0, 1.0);
    let mut host = Host::new(10, 10, 8);
    let map = paper_map(&prior, &mut host);
    assert_eq!(map.lateral_m(4.999), None);
    assert_eq!(map.lateral_m(14.001), None);
    assert_eq!(map.lateral_m(f64::NAN), None);
    assert_eq!(map.lateral_m(5.0), Some(1.0));
    assert_eq!(map.lateral_m(14.0), Some(1.0));
    assert_eq!(map.sigma_m(f64::NAN), 14.14);
    assert_eq!(map.len(), 10);
    assert_eq!(map.spacing_m(), 1.0);
    assert_eq!(map.interval().start_m(), 5.0);
    assert_eq!(map.interval().end_m(), 14.0);
    // Nothing observed: marginal std is finite and positive.
    assert!(
        map.nodes()
            .all(|n| n.marginal_std_m.is_finite() && n.marginal_std_m > 0.0)
    );
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn a_hundred_thousand_nodes() {
    let n = 100_000;
    let prior = straight(n, 1.0, 0.0, 0.0);
    let mut host = Host::new(n, 1000, 1000);
    let mut map = paper_map(&prior, &mut host);
    feed_run(&mut map, 50_000.0, 0.9, 5.0, 4, 0.0);
    let y = map.lateral_m(50_001.0).unwrap();
    assert!(y > 4.0 && y < 5.0 + 1e-9, "{y}");
    assert!(map.nodes().all(|n| n.estimate.is_finite()));
}
