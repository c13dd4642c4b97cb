//! Two settings of the route map beyond the paper: the free heading of the shape factors
//! (`RouteMapSettings::free_heading`) and the lateral run test (`RouteMapSettings::run_gap_m`).

mod route_common;

use cable_frame::CablePoint;
use cable_graph::route::{ConfigField, RouteMapSettings};
use cable_graph::{FilterOutcome, RouteError, RouteMap, RouteMapConfig};
use proptest::prelude::*;
use route_common::{E, Host, envelope, straight};

fn config(run_gap_m: f64, free_heading: bool) -> RouteMapConfig {
    RouteMapSettings {
        run_gap_m,
        free_heading,
        ..RouteMapSettings::paper_trial()
    }
    .build()
    .unwrap()
}

#[test]
fn the_run_gap_is_checked_and_named() {
    for bad in [-0.1, f64::NAN, f64::INFINITY] {
        let settings = RouteMapSettings {
            run_gap_m: bad,
            ..RouteMapSettings::paper_trial()
        };
        assert_eq!(
            settings.build(),
            Err(RouteError::InvalidConfig(ConfigField::RunGap)),
            "{bad}"
        );
    }
    let paper = RouteMapSettings::paper_trial();
    assert_eq!((paper.run_gap_m, paper.free_heading), (0.0, false));
    assert_eq!(config(10.0, true).run_gap_m(), 10.0);
    assert!(config(10.0, true).free_heading());
    assert_eq!(
        config(10.0, true).settings().build(),
        Ok(config(10.0, true))
    );
}

/// Observations 2.6 m apart along the route and 0.2 m across: the paper's distance test
/// breaks the run between every pair, the lateral test keeps them one run.
#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn a_line_seen_every_few_metres_is_one_run_with_the_run_gap() {
    let prior = straight(60, 1.2);
    let xs = [20.0, 22.6, 25.2, 27.8];
    let outcomes = |config: RouteMapConfig| {
        let mut host = Host::new(60, 120, 32);
        let mut map = RouteMap::try_new(config, envelope(), &prior, host.storage()).unwrap();
        let out: Vec<FilterOutcome> = xs
            .iter()
            .enumerate()
            .map(|(i, &x)| {
                let y = 4.0 + 0.2 * i as f64;
                map.add_observation(CablePoint::new(x, y), i as f64)
                    .unwrap()
            })
            .collect();
        (out, map.accepted_count())
    };
    let (paper, accepted) = outcomes(config(0.0, false));
    assert!(
        paper.iter().all(|o| *o == FilterOutcome::NewRun),
        "{paper:?}"
    );
    assert_eq!(accepted, 0);
    let (lateral, accepted) = outcomes(config(10.0, false));
    assert_eq!(
        lateral[..2],
        [FilterOutcome::NewRun, FilterOutcome::Pending { run_len: 2 }]
    );
    assert!(matches!(
        lateral[2],
        FilterOutcome::Accepted { run_len: 3, .. }
    ));
    assert!(matches!(
        lateral[3],
        FilterOutcome::Accepted { run_len: 4, .. }
    ));
    assert_eq!(accepted, 4);
    // Beyond the gap along, or beyond d_obs across, a new run starts.
    let mut host = Host::new(60, 120, 32);
    let mut map =
        RouteMap::try_new(config(2.0, false), envelope(), &prior, host.storage()).unwrap();
    assert_eq!(
        map.add_observation(CablePoint::new(20.0, 4.0), 0.0),
        Ok(FilterOutcome::NewRun)
    );
    assert_eq!(
        map.add_observation(CablePoint::new(22.6, 4.0), 1.0),
        Ok(FilterOutcome::NewRun)
    );
    assert_eq!(
        map.add_observation(CablePoint::new(23.0, 6.1), 2.0),
        Ok(FilterOutcome::NewRun)
    );
}

/// The route's lateral offset between nodes `a` and `b` after the observations, per metre.
fn slope(map: &RouteMap<'_, E>, a_m: f64, b_m: f64) -> f64 {
    (map.lateral_m(b_m).unwrap() - map.lateral_m(a_m).unwrap()) / (b_m - a_m)
}

/// A cable that crosses a straight prior at 0.2 rad, seen along 14 m of it by precise
/// observations (0.3 m): with the paper's shape factor the estimate keeps the prior's
/// direction next to the observations (it moves as a piece, to their mean offset), with the
/// free heading it takes the observed direction.
#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn a_cable_at_an_angle_to_the_prior_is_followed_with_the_free_heading() {
    let prior = straight(100, 1.2);
    let heading = 0.2_f64;
    let precise = |free_heading| {
        RouteMapSettings {
            observation_sigma_m: 0.3,
            free_heading,
            ..RouteMapSettings::paper_trial()
        }
        .build()
        .unwrap()
    };
    let solve = |config: RouteMapConfig| {
        let mut host = Host::new(100, 200, 64);
        let mut map = RouteMap::try_new(config, envelope(), &prior, host.storage()).unwrap();
        for i in 0..15 {
            let x = 50.0 + i as f64;
            let y = heading * (x - 57.0);
            map.add_observation(CablePoint::new(x, y), i as f64)
                .unwrap();
        }
        map.solve_full().unwrap();
        (slope(&map, 52.0, 62.0), map.lateral_m(57.0).unwrap())
    };
    let (paper_slope, paper_mid) = solve(precise(false));
    let (free_slope, free_mid) = solve(precise(true));
    assert!(paper_slope.abs() < 0.01, "{paper_slope}");
    assert!((free_slope - heading).abs() < 0.02, "{free_slope}");
    assert!(
        paper_mid.abs() < 0.1 && free_mid.abs() < 0.1,
        "{paper_mid} {free_mid}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(miri) { 1 } else { 32 }))]

    /// With the run gap, an observation continues the run exactly when it lies within
    /// `d_obs` of the last one across the route and within the gap along it.
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn a_run_goes_on_exactly_while_across_and_along_are_within_bounds(
        steps in proptest::collection::vec((0.0f64..4.0, -2.5f64..2.5), 1..12),
        gap in 0.5f64..5.0,
    ) {
        let prior = straight(80, 1.2);
        let mut host = Host::new(80, 160, 64);
        let config = config(gap, false);
        let mut map = RouteMap::try_new(config, envelope(), &prior, host.storage()).unwrap();
        let mut p = CablePoint::new(20.0, 0.0);
        prop_assert_eq!(map.add_observation(p, 0.0).unwrap(), FilterOutcome::NewRun);
        let mut run_len = 1;
        for (i, (dx, dy)) in steps.iter().enumerate() {
            p = CablePoint::new(p.along_m + dx, p.normal_m + dy);
            let out = map.add_observation(p, 1.0 + i as f64).unwrap();
            let continues = dy.abs() <= config.d_obs_m() && *dx <= gap;
            if continues {
                run_len += 1;
                let len = match out {
                    FilterOutcome::Pending { run_len } | FilterOutcome::Accepted { run_len, .. } => {
                        Some(run_len)
                    }
                    _ => None,
                };
                prop_assert_eq!(len, Some(run_len), "{:?}", out);
            } else {
                prop_assert_eq!(out, FilterOutcome::NewRun);
                run_len = 1;
            }
        }
    }

    /// The free heading never makes a shape factor stiffer: the estimate's lateral shape
    /// residuals may only grow, and with no observation nothing changes.
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn with_no_observation_the_free_heading_changes_nothing(y in -5.0f64..5.0) {
        let prior: Vec<CablePoint> =
            (0..40).map(|i| CablePoint::new(1.2 * i as f64, y + 0.1 * i as f64)).collect();
        let mut a = Host::new(40, 80, 16);
        let mut b = Host::new(40, 80, 16);
        let paper = RouteMap::try_new(config(0.0, false), envelope(), &prior, a.storage()).unwrap();
        let free = RouteMap::try_new(config(0.0, true), envelope(), &prior, b.storage()).unwrap();
        for (p, f) in paper.nodes().zip(free.nodes()) {
            prop_assert!((p.estimate.normal_m - f.estimate.normal_m).abs() < 1e-9);
        }
    }
}
