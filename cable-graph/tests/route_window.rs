//! The windowed re-solve against the exact one: a route map that re-solves a window about
//! each accepted run stays within the window tolerance (1 mm) of one that solves the whole
//! chain after every accepted observation, run after run, as the tracker feeds it.

mod route_common;

use cable_frame::CablePoint;
use cable_graph::{
    FilterOutcome, Kernel, RouteError, RouteMap, RouteMapConfig, SolveReport, SolverConfig,
};
use proptest::prelude::*;
use route_common::{Host, envelope, paper_map};

const TOLERANCE_M: f64 = 1e-3;

/// One observation run: where it starts along the route, its lateral position (on a smooth
/// cable, plus noise: observations of one place that contradict each other by metres make a
/// robust cost with several minima, which no solver can be compared on), the along step
/// between its observations and how many there are.
#[derive(Clone, Debug)]
struct Run {
    along_fraction: f64,
    lateral_m: f64,
    step_m: f64,
    len: usize,
}

fn run() -> impl Strategy<Value = Run> {
    (
        prop_oneof![Just(0.0), Just(1.0), 0.0..1.0_f64],
        -1.0..1.0_f64,
        0.2..1.5_f64,
        3..8_usize,
    )
        .prop_map(|(along_fraction, lateral_m, step_m, len)| Run {
            along_fraction,
            lateral_m,
            step_m,
            len,
        })
}

/// The true cable's lateral position: 6 m off the route's axis, waving by 4 m over 600 m.
fn cable_m(along_m: f64) -> f64 {
    6.0 + 4.0 * (along_m / 600.0 * core::f64::consts::TAU).sin()
}

fn max_estimate_diff<const E: usize>(a: &RouteMap<'_, E>, b: &RouteMap<'_, E>) -> f64 {
    a.nodes()
        .zip(b.nodes())
        .map(|(p, q)| {
            f64::max(
                (p.estimate.along_m - q.estimate.along_m).abs(),
                (p.estimate.normal_m - q.estimate.normal_m).abs(),
            )
        })
        .fold(0.0, f64::max)
}

/// Feeds `runs` to a windowed map and to one that solves the whole chain after every accepted
/// observation; returns the largest difference of their estimates after any observation, and
/// the narrowest window used.
fn compare(
    n: usize,
    spacing_m: f64,
    prior_lateral_m: f64,
    kernel: Kernel,
    runs: &[Run],
) -> (f64, usize) {
    let prior: Vec<CablePoint> = (0..n)
        .map(|i| CablePoint::new(spacing_m * i as f64, prior_lateral_m))
        .collect();
    let config = RouteMapConfig::paper_trial().with_kernel(kernel).unwrap();
    let capacity = runs.iter().map(|r| r.len).sum::<usize>() + 8;
    let factors = capacity * (2 + (1.5 / spacing_m) as usize) + 8;
    let (mut ha, mut hb) = (
        Host::new(n, factors, capacity),
        Host::new(n, factors, capacity),
    );
    let mut windowed = RouteMap::try_new(config, envelope(), &prior, ha.storage()).unwrap();
    let mut full = RouteMap::try_new(config, envelope(), &prior, hb.storage()).unwrap();
    let last_m = spacing_m * (n - 1) as f64;
    let (mut worst, mut narrowest) = (0.0_f64, n);
    let mut time_s = 0.0;
    for r in runs {
        let start = r.along_fraction * last_m;
        for j in 0..r.len {
            // Runs that start at the far end walk back onto the route.
            let along = if r.along_fraction >= 1.0 {
                start - r.step_m * j as f64
            } else {
                start + r.step_m * j as f64
            };
            let along = along.min(last_m);
            let seen = CablePoint::new(along, cable_m(along) + r.lateral_m);
            time_s += 1.0;
            let a = windowed.add_observation(seen, time_s);
            let b = full.add_observation(seen, time_s);
            match (a, b) {
                (
                    Ok(FilterOutcome::Accepted { report, .. }),
                    Ok(FilterOutcome::Accepted { .. }),
                ) => {
                    narrowest = narrowest.min(report.window_len);
                    full.solve_full().unwrap();
                    worst = worst.max(max_estimate_diff(&windowed, &full));
                }
                (Ok(x), Ok(y)) => assert_eq!(x.is_accepted(), y.is_accepted()),
                (Err(x), Err(y)) => assert_eq!(x, y),
                (x, y) => panic!("the maps disagree: {x:?} vs {y:?}"),
            }
        }
        windowed.end_run();
        full.end_run();
    }
    // The end-of-survey full solve brings the windowed map onto the exact one.
    windowed.solve_full().unwrap();
    full.solve_full().unwrap();
    let end = max_estimate_diff(&windowed, &full);
    assert!(end < 1e-6, "after the full solves: {end}");
    (worst, narrowest)
}

// Why the robust cases keep the prior near the cable: a first run many observation sigmas off
// the estimate is an outlier for the Cauchy kernel, whose cost then has several minima. The
// full solve and the windowed one (whose held ends keep the rest of the route where it was)
// can then settle in different ones, and the windowed map can stay up to metres from the
// full one until the next full solve; the window's bound assumes the convex regime.

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn windowed_stays_within_tolerance_of_full(
        n in 2..1500_usize,
        spacing_m in 1.0..12.0_f64,
        // Quadratic factors take any prior; with a robust kernel the prior is within a few
        // metres of the cable (see the note above).
        prior_lateral_m in -10.0..10.0_f64,
        robust in 0..3_usize,
        runs in prop::collection::vec(run(), 1..12),
    ) {
        let kernel = [Kernel::Quadratic, Kernel::Cauchy { c: 1.0 }, Kernel::Huber { c: 1.0 }][robust];
        let prior_lateral_m = if robust == 0 { prior_lateral_m } else { 6.0 + 0.3 * prior_lateral_m };
        let (worst, _) = compare(n, spacing_m, prior_lateral_m, kernel, &runs);
        prop_assert!(worst <= TOLERANCE_M, "windowed moved {worst} m from the full solve");
    }
}

fn survey(n: usize, spacing_m: f64, first_m: f64, every_m: f64, count: usize) -> Vec<Run> {
    let last_m = spacing_m * (n - 1) as f64;
    (0..count)
        .map(|k| Run {
            along_fraction: (first_m + every_m * k as f64) / last_m,
            lateral_m: 0.5 * ((k as f64) * 0.7).sin(),
            step_m: 0.9,
            len: 3,
        })
        .collect()
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn a_survey_uses_windows_narrower_than_the_route() {
    let (n, spacing_m) = (2_000, 10.0);
    let runs = survey(n, spacing_m, 5_000.0, 5.0, 60);
    let (worst, narrowest) = compare(n, spacing_m, 7.5, Kernel::Cauchy { c: 1.0 }, &runs);
    assert!(worst <= TOLERANCE_M, "{worst}");
    assert!(
        narrowest < n / 4,
        "narrowest window {narrowest} of {n} nodes"
    );
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn observations_at_either_end() {
    for (n, spacing_m) in [(800, 10.0), (300, 2.0)] {
        let at_ends = [0.0, 1.0, 0.0, 1.0].map(|along_fraction| Run {
            along_fraction,
            lateral_m: -0.5,
            step_m: 0.7,
            len: 4,
        });
        for kernel in [Kernel::Quadratic, Kernel::Cauchy { c: 1.0 }] {
            let (worst, narrowest) = compare(n, spacing_m, 7.5, kernel, &at_ends);
            assert!(worst <= TOLERANCE_M, "{worst}");
            // A window at an end holds only its inner neighbour (a 600 m route of 2 m spacing
            // is solved whole: the envelope's table alone spans a third of it).
            assert!(spacing_m < 5.0 || narrowest < n, "{narrowest}");
        }
    }
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn short_routes_are_solved_whole() {
    for n in [2, 3, 40, 100] {
        let runs = [Run {
            along_fraction: 0.3,
            lateral_m: 0.3,
            step_m: 0.5,
            len: 4,
        }];
        let prior: Vec<CablePoint> = (0..n)
            .map(|i| CablePoint::new(1.2 * i as f64, 7.5))
            .collect();
        let mut host = Host::new(n, 64, 16);
        let mut map = paper_map(&prior, &mut host);
        let last_m = 1.2 * (n - 1) as f64;
        let mut reports: Vec<SolveReport> = Vec::new();
        for j in 0..runs[0].len {
            let along = (runs[0].along_fraction * last_m + runs[0].step_m * j as f64).min(last_m);
            if let FilterOutcome::Accepted { report, .. } = map
                .add_observation(CablePoint::new(along, cable_m(along)), j as f64)
                .unwrap()
            {
                reports.push(report);
            }
        }
        assert!(!reports.is_empty());
        for r in reports {
            assert_eq!((r.window_start, r.window_len), (0, n), "n = {n}");
        }
        let (worst, narrowest) = compare(n, 1.2, 7.5, Kernel::Cauchy { c: 1.0 }, &runs);
        assert!(
            worst <= TOLERANCE_M && narrowest == n,
            "n = {n}: {worst}, {narrowest}"
        );
    }
}

/// A re-solve stops once its step is below a hundredth of the window tolerance, without
/// taking it: on a route every re-solve of which is the whole route (as on the embedded
/// tracker's), the estimate stays within a tenth of the tolerance of the exact solve's.
#[test]
#[cfg_attr(miri, ignore)] // slow under Miri
fn whole_route_resolves_stop_within_a_tenth_of_the_tolerance() {
    let runs: Vec<Run> = (0..6)
        .map(|k| Run {
            along_fraction: 0.1 + 0.13 * k as f64,
            lateral_m: 0.05 * k as f64 - 0.1,
            step_m: 0.5,
            len: 5,
        })
        .collect();
    let (worst, narrowest) = compare(100, 1.2, 7.5, Kernel::Cauchy { c: 1.0 }, &runs);
    assert_eq!(narrowest, 100, "every re-solve is the whole route");
    assert!(worst <= 0.1 * TOLERANCE_M, "{worst} m from the exact solve");
    println!("whole-route re-solves: at most {worst:e} m from the exact solve");
}

#[test]
fn window_tolerance_is_validated() {
    for bad in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let config = SolverConfig {
            window_tolerance_m: bad,
            ..SolverConfig::default()
        };
        assert!(cable_graph::Solver::try_new(config).is_err(), "{bad}");
    }
    assert_eq!(SolverConfig::default().window_tolerance_m, 1e-3);
    let prior: Vec<CablePoint> = (0..10).map(|i| CablePoint::new(i as f64, 0.0)).collect();
    let mut host = Host::new(10, 8, 8);
    let mut map = paper_map(&prior, &mut host);
    assert_eq!(
        map.set_window_tolerance_m(-1.0),
        Err(RouteError::Solver(cable_graph::Error::InvalidConfig))
    );
    assert_eq!(map.set_window_tolerance_m(1e-4), Ok(()));
}
