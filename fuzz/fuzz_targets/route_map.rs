//! cable-graph's route map from outside data: arbitrary configurations, priors and envelope
//! limits, then arbitrary sequences of observations (any position, any time), run breaks,
//! re-solves, follow-up surveys and queries.
//!
//! Asserts: no panic; a refused operation leaves the map bit for bit as it was (nodes,
//! estimates, envelope, marginals, accepted observations, the current run, query answers,
//! at once; and its whole internal state, at the end of the input, against a twin map that
//! saw only the accepted operations);
//! after every operation the estimates are finite, every envelope value is within
//! `[sigma_min, sigma_max]`, the marginal standard deviations are positive (infinite only
//! when the solve reports no marginals), `lateral_m` answers exactly inside the route.
#![no_main]

use arbitrary::Arbitrary;
use cable_catenary::{CableParams, Envelope, SigmaLimits};
use cable_frame::CablePoint;
use cable_graph::route::{ConfigField, MAX_COORDINATE_M, MAX_SIGMA_M, MIN_SIGMA_M};
use cable_graph::{
    AnchorCorrelation, FilterOutcome, Kernel, RouteBuffers, RouteError, RouteMap, RouteMapConfig,
};
use fuzz_inputs::Real;
use fuzz_inputs::route::{check, fingerprint, state};
use libfuzzer_sys::fuzz_target;

/// Largest route fed in.
const NODES: usize = 24;
/// Observation storage: small, so that running out of it is exercised.
const OBS: usize = 16;
/// Envelope table capacity (the paper's cable at 0.5 m needs about 260).
const E: usize = 320;
/// Operations per input.
const MAX_OPS: usize = 48;

#[derive(Arbitrary, Debug)]
enum ConfigChoice {
    Paper,
    Any {
        observation_sigma: Real,
        d_obs: Real,
        n_obs: u8,
        sigma_min: Real,
        sigma_max: Real,
        kernel: KernelChoice,
        max_iterations: u8,
        anchor: Option<(Real, bool)>,
        along_sigma: Option<Real>,
        run_gap: Option<Real>,
        free_heading: bool,
    },
}

#[derive(Arbitrary, Debug)]
enum KernelChoice {
    Default,
    Quadratic,
    Huber(Real),
    Cauchy(Real),
}

#[derive(Arbitrary, Debug)]
enum PriorChoice {
    /// Evenly spaced: `n` nodes from `start`, `spacing` apart, at the given normals (cycled).
    Even {
        n: u8,
        start: Real,
        spacing: Real,
        normals: Vec<Real>,
    },
    /// Anything (mostly refused).
    Any(Vec<(Real, Real)>),
}

#[derive(Arbitrary, Debug)]
enum Along {
    /// A fraction `k / 255` of the way along the route, stretched by 10 % beyond each end.
    OnRoute(u8),
    /// Any value.
    Any(Real),
}

#[derive(Arbitrary, Debug)]
enum Op {
    Observe {
        along: Along,
        normal: Real,
        dt: Real,
    },
    EndRun,
    Solve,
    FollowUp,
    Query(Real),
}

#[derive(Arbitrary, Debug)]
struct Input {
    config: ConfigChoice,
    /// Widen the envelope's `sigma_max` by 1 m (the map takes its limits from the envelope).
    wider_limits: bool,
    prior: PriorChoice,
    ops: Vec<Op>,
}

fuzz_target!(|input: Input| {
    let Some((config, limits)) = config(&input.config) else {
        return;
    };
    let limits = if input.wider_limits {
        SigmaLimits::try_new(limits.min_m(), limits.max_m() + 1.0).unwrap_or(limits)
    } else {
        limits
    };
    let Ok(envelope) = Envelope::<E>::try_new(CableParams::PAPER_TRIAL, limits, 0.5) else {
        return;
    };
    let prior = prior(&input.prior);
    let mut buffers = Box::new(RouteBuffers::<NODES, OBS>::new());
    let mut twin_buffers = Box::new(RouteBuffers::<NODES, OBS>::new());
    let mut map = match RouteMap::try_new(config, envelope.clone(), &prior, buffers.storage()) {
        Ok(map) => map,
        Err(e) => {
            // The envelope's sigma_max is the default anchor: one outside the sigma range is
            // refused, naming it, and nothing else is refused for it.
            let anchor_ok = (MIN_SIGMA_M..=MAX_SIGMA_M).contains(&limits.max_m());
            if prior_ok(&prior) && !anchor_ok {
                assert_eq!(e, RouteError::InvalidConfig(ConfigField::SigmaMax));
            }
            if e == RouteError::InvalidConfig(ConfigField::SigmaMax) {
                assert!(!anchor_ok, "{limits:?}");
            }
            if prior.len() < 2 {
                assert_eq!(e, RouteError::TooFewNodes);
            }
            return;
        }
    };
    assert!(prior.len() >= 2 && prior.len() <= NODES);
    assert_eq!(map.len(), prior.len());
    check(&map, None);
    // The twin sees only the operations the map accepts: at the end both must be the same
    // to the last bit of their internal state, so a refused operation changed nothing.
    let Ok(mut twin) = RouteMap::try_new(config, envelope, &prior, twin_buffers.storage()) else {
        panic!("the same construction was refused the second time");
    };

    let mut time_s = 0.0_f64;
    let mut refused = false;
    for op in input.ops.iter().take(MAX_OPS) {
        let before = fingerprint(&map);
        let result: Result<Option<bool>, RouteError> = match op {
            Op::Observe { along, normal, dt } => {
                let interval = map.interval();
                let x = match along {
                    Along::OnRoute(k) => {
                        let margin = 0.1 * interval.length_m();
                        interval.start_m() - margin
                            + (interval.length_m() + 2.0 * margin) * f64::from(*k) / 255.0
                    }
                    Along::Any(x) => x.get(),
                };
                let t = time_s + dt.get();
                let accepted_before = map.accepted_count();
                let observation = CablePoint::new(x, normal.get());
                let result = map.add_observation(observation, t);
                if result.is_ok() {
                    time_s = t;
                    assert_eq!(state(&twin.add_observation(observation, t)), state(&result));
                }
                if let Ok(outcome) = result {
                    match outcome {
                        FilterOutcome::Accepted { run_len, report } => {
                            assert!(run_len >= map.config().n_obs());
                            assert!(map.accepted_count() > accepted_before);
                            assert_eq!(report.accepted_observations, map.accepted_count());
                        }
                        FilterOutcome::Pending { run_len } => {
                            assert!(run_len >= 2 && run_len < map.config().n_obs());
                            assert_eq!(map.accepted_count(), accepted_before);
                        }
                        FilterOutcome::NewRun => {
                            assert_eq!(map.current_run().0, 1);
                        }
                        other => panic!("an outcome this target does not check: {other:?}"),
                    }
                }
                result.map(|o| match o {
                    FilterOutcome::Accepted { report, .. } => Some(report.marginals),
                    _ => None,
                })
            }
            Op::EndRun => {
                map.end_run();
                twin.end_run();
                assert_eq!(map.current_run(), (0, false));
                Ok(None)
            }
            Op::Solve => {
                let result = map.solve();
                if result.is_ok() {
                    assert_eq!(state(&twin.solve()), state(&result));
                }
                result.map(|r| Some(r.marginals))
            }
            Op::FollowUp => {
                let result = map.start_follow_up();
                if result.is_ok() {
                    assert_eq!(state(&twin.start_follow_up()), state(&result));
                }
                result.map(|()| None)
            }
            Op::Query(x) => {
                let x = x.get();
                let sigma = map.sigma_m(x);
                let limits = map.envelope().limits();
                assert!(
                    sigma >= limits.min_m() && sigma <= limits.max_m(),
                    "sigma({x}) = {sigma}"
                );
                let interval = map.interval();
                let inside = x >= interval.start_m() && x <= interval.end_m();
                let lateral = map.lateral_m(x);
                assert_eq!(lateral.is_some(), inside, "lateral_m({x}) = {lateral:?}");
                assert!(lateral.is_none_or(f64::is_finite));
                Ok(None)
            }
        };
        match result {
            Ok(marginals) => check(&map, marginals),
            Err(e) => {
                refused = true;
                assert_eq!(
                    fingerprint(&map),
                    before,
                    "{op:?} was refused ({e}) but changed the map"
                );
            }
        }
    }
    // Without a refusal the twin saw the same operations: nothing to compare.
    if refused {
        assert_eq!(
            state(&map),
            state(&twin),
            "a refused operation changed the map's internal state"
        );
    }
});

fn config(choice: &ConfigChoice) -> Option<(RouteMapConfig, SigmaLimits)> {
    let ConfigChoice::Any {
        observation_sigma,
        d_obs,
        n_obs,
        sigma_min,
        sigma_max,
        kernel,
        max_iterations,
        anchor,
        along_sigma,
        run_gap,
        free_heading,
    } = choice
    else {
        return Some((RouteMapConfig::paper_trial(), SigmaLimits::PAPER_TRIAL));
    };
    let limits = SigmaLimits::try_new(sigma_min.get(), sigma_max.get()).ok()?;
    let (sigma, d) = (observation_sigma.get(), d_obs.get());
    let result = RouteMapConfig::try_new(sigma, d, usize::from(*n_obs));
    let positive = |v: f64| v.is_finite() && v > 0.0;
    let in_range = |s: f64| (MIN_SIGMA_M..=MAX_SIGMA_M).contains(&s);
    let valid = in_range(sigma) && positive(d) && *n_obs >= 2;
    assert_eq!(result.is_ok(), valid, "RouteMapConfig::try_new: {result:?}");
    let mut config = result.ok()?;
    let kernel = match kernel {
        KernelChoice::Default => None,
        KernelChoice::Quadratic => Some(Kernel::Quadratic),
        KernelChoice::Huber(c) => Some(Kernel::Huber { c: c.get() }),
        KernelChoice::Cauchy(c) => Some(Kernel::Cauchy { c: c.get() }),
    };
    if let Some(kernel) = kernel {
        let result = config.with_kernel(kernel);
        assert_eq!(result.is_ok(), kernel.is_valid());
        config = result.ok()?;
    }
    if *max_iterations != 50 {
        let result = config.with_max_iterations(u32::from(*max_iterations));
        assert_eq!(result.is_ok(), *max_iterations > 0);
        config = result.ok()?;
    }
    if let Some((a, independent)) = anchor {
        let correlation = if *independent {
            AnchorCorrelation::Independent
        } else {
            AnchorCorrelation::CatenaryLength
        };
        let result = config.with_anchor(a.get(), correlation);
        assert_eq!(result.is_ok(), in_range(a.get()));
        config = result.ok()?;
    }
    if let Some(a) = along_sigma {
        let result = config.with_along_sigma_m(a.get());
        assert_eq!(result.is_ok(), in_range(a.get()));
        config = result.ok()?;
    }
    if run_gap.is_some() || *free_heading {
        let gap = run_gap.map_or(0.0, |g| g.get());
        let mut settings = config.settings();
        settings.run_gap_m = gap;
        settings.free_heading = *free_heading;
        let result = settings.build();
        let valid = gap.is_finite() && gap >= 0.0;
        assert_eq!(
            result.err(),
            (!valid).then_some(RouteError::InvalidConfig(ConfigField::RunGap)),
            "run gap {gap}"
        );
        config = result.ok()?;
    }
    Some((config, limits))
}

fn prior(choice: &PriorChoice) -> Vec<CablePoint> {
    match choice {
        PriorChoice::Even {
            n,
            start,
            spacing,
            normals,
        } => {
            let n = usize::from(*n) % (NODES + 4);
            let (start, spacing) = (start.get(), spacing.get());
            (0..n)
                .map(|i| {
                    let y = if normals.is_empty() {
                        0.0
                    } else {
                        normals[i % normals.len()].get()
                    };
                    CablePoint::new(start + spacing * i as f64, y)
                })
                .collect()
        }
        PriorChoice::Any(points) => points
            .iter()
            .take(NODES + 4)
            .map(|(x, y)| CablePoint::new(x.get(), y.get()))
            .collect(),
    }
}

/// Whether the prior passes the checks that come before the limits check.
fn prior_ok(prior: &[CablePoint]) -> bool {
    prior.len() >= 2
        && prior.len() <= NODES
        && prior.iter().all(|p| {
            p.is_finite()
                && p.along_m.abs() <= MAX_COORDINATE_M
                && p.normal_m.abs() <= MAX_COORDINATE_M
        })
        && {
            let h = prior[1].along_m - prior[0].along_m;
            h > 0.0
                && prior
                    .windows(2)
                    .all(|w| ((w[1].along_m - w[0].along_m) - h).abs() <= 1e-9 * h)
        }
}
