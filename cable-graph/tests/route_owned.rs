//! The route map over owned storage ([`RouteBuffers`] inside the map) against the same map
//! over borrowed storage, and building a map in place: [`RouteMap::idle`] and
//! [`RouteMap::restart`] give what [`RouteMap::try_new`] gives, and a refused restart leaves
//! the map as it was.

mod route_common;

use cable_catenary::{CableParams, SigmaLimits};
use cable_frame::CablePoint;
use cable_graph::route::{Capacity, ConfigField};
use cable_graph::{
    FilterOutcome, OwnedRouteMap, RouteBuffers, RouteError, RouteMap, RouteMapConfig, RouteNode,
    RouteStore,
};
use route_common::{E, envelope};

const NODES: usize = 100;
const OBS: usize = 64;
type Owned = OwnedRouteMap<E, NODES, OBS>;

fn prior(n: usize, offset_m: f64) -> Vec<CablePoint> {
    (0..n)
        .map(|i| CablePoint::new(1.2 * i as f64, offset_m))
        .collect()
}

/// Feeds two runs of observations (on the cable at `y_c = 0`) and returns the outcomes.
fn survey<S: RouteStore>(map: &mut RouteMap<'_, E, S>) -> Vec<Result<FilterOutcome, RouteError>> {
    let mut outcomes = Vec::new();
    let mut t = 0.0;
    for (x0, count) in [(30.0, 5), (80.0, 4)] {
        for k in 0..count {
            outcomes
                .push(map.add_observation(CablePoint::new(x0 + 0.9 * k as f64, 0.1 * k as f64), t));
            t += 4.5;
        }
        map.end_run();
    }
    outcomes
}

/// Everything a map answers, to compare two maps bit for bit.
#[derive(Debug, PartialEq)]
struct State {
    nodes: Vec<RouteNode>,
    observations: Vec<(CablePoint, f64)>,
    accepted: usize,
    run: (usize, bool),
    envelope: Vec<f64>,
    anchor_information: f64,
}

fn state<S: RouteStore>(map: &RouteMap<'_, E, S>) -> State {
    State {
        nodes: map.nodes().collect(),
        observations: map.observations().collect(),
        accepted: map.accepted_count(),
        run: map.current_run(),
        envelope: map.envelope().table().to_vec(),
        anchor_information: map.anchor_information(),
    }
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn owned_storage_gives_the_borrowed_maps_results_bit_for_bit() {
    let config = RouteMapConfig::paper_trial();
    let mut buffers = Box::new(RouteBuffers::<NODES, OBS>::new());
    let mut borrowed =
        RouteMap::try_new(config, envelope(), &prior(NODES, 7.5), buffers.storage()).unwrap();
    let mut owned: Box<Owned> = Box::new(
        RouteMap::try_new(config, envelope(), &prior(NODES, 7.5), RouteBuffers::new()).unwrap(),
    );
    let a = survey(&mut borrowed);
    let b = survey(owned.as_mut());
    assert_eq!(a, b);
    assert!(a.iter().any(|o| o.is_ok_and(|o| o.is_accepted())));
    assert_eq!(state(&borrowed), state(owned.as_ref()));
    assert_eq!(borrowed.solve_full().unwrap(), owned.solve_full().unwrap());
    assert_eq!(state(&borrowed), state(owned.as_ref()));
}

#[test]
fn an_idle_map_holds_no_route_and_refuses_to_observe_or_solve() {
    let mut map: Box<Owned> = Box::new(OwnedRouteMap::idle(RouteBuffers::new()));
    assert!(map.is_empty());
    assert_eq!(map.len(), 0);
    assert_eq!(
        map.add_observation(CablePoint::new(0.0, 0.0), 0.0),
        Err(RouteError::TooFewNodes)
    );
    assert_eq!(map.solve(), Err(RouteError::TooFewNodes));
    assert_eq!(map.solve_full(), Err(RouteError::TooFewNodes));
    assert_eq!(map.start_follow_up(), Err(RouteError::TooFewNodes));
    assert_eq!(map.lateral_m(0.0), None);
    assert_eq!(map.sigma_m(0.0), SigmaLimits::PAPER_TRIAL.max_m());
    assert_eq!(map.nodes().count() + map.observations().count(), 0);
    assert!(map.envelope().table().is_empty());
}

/// An idle map, restarted in place, against `try_new` over the same inputs.
#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn a_restart_gives_the_map_try_new_builds() {
    let config = RouteMapConfig::paper_trial();
    let mut fresh: Box<Owned> = Box::new(
        RouteMap::try_new(config, envelope(), &prior(NODES, 7.5), RouteBuffers::new()).unwrap(),
    );
    let mut restarted: Box<Owned> = Box::new(OwnedRouteMap::idle(RouteBuffers::new()));
    restarted
        .restart(
            config,
            CableParams::PAPER_TRIAL,
            SigmaLimits::PAPER_TRIAL,
            0.1,
            &prior(NODES, 7.5),
        )
        .unwrap();
    assert!(!restarted.is_empty());
    assert_eq!(state(fresh.as_ref()), state(restarted.as_ref()));
    assert_eq!(survey(fresh.as_mut()), survey(restarted.as_mut()));
    assert_eq!(state(fresh.as_ref()), state(restarted.as_ref()));

    // Mid-survey, onto a shorter route with another envelope: all of the old one goes.
    let short = prior(40, -2.0);
    let limits = SigmaLimits::try_new(2.0, 10.0).unwrap();
    restarted
        .restart(config, CableParams::PAPER_TRIAL, limits, 0.25, &short)
        .unwrap();
    let mut envelope =
        cable_catenary::Envelope::<E>::try_new(CableParams::PAPER_TRIAL, limits, 0.25).unwrap();
    let again: Box<Owned> =
        Box::new(RouteMap::try_new(config, envelope.clone(), &short, RouteBuffers::new()).unwrap());
    assert_eq!(state(again.as_ref()), state(restarted.as_ref()));
    assert_eq!(restarted.accepted_count(), 0);
    // The envelope rebuilt in place is the one built by value.
    envelope
        .rebuild(CableParams::PAPER_TRIAL, limits, 0.25)
        .unwrap();
    assert_eq!(restarted.envelope().table(), envelope.table());
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn a_refused_restart_leaves_the_map_as_it_was() {
    let config = RouteMapConfig::paper_trial();
    let mut map: Box<Owned> = Box::new(
        RouteMap::try_new(config, envelope(), &prior(NODES, 7.5), RouteBuffers::new()).unwrap(),
    );
    // Mid-run: the current run's bookkeeping must survive too.
    survey(map.as_mut());
    map.add_observation(CablePoint::new(100.0, 0.0), 100.0)
        .unwrap();
    let before = state(map.as_ref());
    let cable = CableParams::PAPER_TRIAL;
    let limits = SigmaLimits::PAPER_TRIAL;
    let mut nan = prior(NODES, 7.5);
    nan[17].normal_m = f64::NAN;
    let mut uneven = prior(NODES, 7.5);
    uneven[50].along_m += 0.3;
    let cases: [(Vec<CablePoint>, SigmaLimits, f64, RouteError); 6] = [
        (prior(1, 0.0), limits, 0.1, RouteError::TooFewNodes),
        (nan, limits, 0.1, RouteError::NonFinitePrior { index: 17 }),
        (
            uneven,
            limits,
            0.1,
            RouteError::PriorNotEvenlySpaced { index: 50 },
        ),
        (
            prior(NODES + 1, 0.0),
            limits,
            0.1,
            RouteError::StorageTooSmall {
                what: Capacity::Nodes,
                required: NODES + 1,
                provided: NODES,
            },
        ),
        (
            prior(NODES, 0.0),
            SigmaLimits::try_new(3.0, f64::INFINITY).unwrap(),
            0.1,
            RouteError::InvalidConfig(ConfigField::SigmaMax),
        ),
        (
            prior(NODES, 0.0),
            limits,
            -0.1,
            RouteError::InvalidConfig(ConfigField::EnvelopeStep),
        ),
    ];
    for (p, l, step, expected) in cases {
        assert_eq!(map.restart(config, cable, l, step, &p), Err(expected));
        assert_eq!(state(map.as_ref()), before, "{expected:?}");
    }
    // And it goes on as if nothing had happened: the next observation extends the run.
    let mut reference: Box<Owned> = Box::new(
        RouteMap::try_new(config, envelope(), &prior(NODES, 7.5), RouteBuffers::new()).unwrap(),
    );
    survey(reference.as_mut());
    reference
        .add_observation(CablePoint::new(100.0, 0.0), 100.0)
        .unwrap();
    assert_eq!(
        map.add_observation(CablePoint::new(100.9, 0.0), 104.5),
        reference.add_observation(CablePoint::new(100.9, 0.0), 104.5)
    );
    assert_eq!(state(map.as_ref()), state(reference.as_ref()));
}
