//! The node index of the observation factors (module `index`) against a brute-force filter of
//! all the factors in use, after every operation of random surveys: runs on overlapping
//! nodes, run breaks, both kinds of follow-up, and refused observations (time reversed, off
//! the route, out of observation or factor storage). The index is internal (the storage's
//! slots are opaque), so this test lives in the crate.

extern crate std;

use std::format;
use std::vec::Vec;

use proptest::prelude::*;

use super::*;
use crate::route::RouteBuffers;
use crate::route::storage::{NO_FACTOR, UNARY_ZERO};
use crate::route::store::sealed::Access;

const NODES: usize = 48;
/// Small, so that observations and (over several follow-ups) factors run out.
const OBS: usize = 40;
const E: usize = 512;

type Map = OwnedRouteMap<E, NODES, OBS>;

#[derive(Clone, Debug)]
enum Op {
    /// An observation `along` of the way along the route (10 % beyond each end), at
    /// `lateral_m`, `dt_s` after the previous one (negative: refused).
    Observe {
        along: f64,
        lateral_m: f64,
        dt_s: f64,
    },
    /// A run of `len` observations from `along`, `step_m` apart.
    Run {
        along: f64,
        lateral_m: f64,
        step_m: f64,
        len: usize,
    },
    EndRun,
    Solve,
    SolveFull,
    FollowUp,
    ContinueFollowUp,
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        3 => (-0.1..1.1_f64, -3.0..3.0_f64, -0.5..3.0_f64)
            .prop_map(|(along, lateral_m, dt_s)| Op::Observe { along, lateral_m, dt_s }),
        6 => (0.0..1.0_f64, -3.0..3.0_f64, 0.3..2.5_f64, 1..9_usize).prop_map(
            |(along, lateral_m, step_m, len)| Op::Run { along, lateral_m, step_m, len }
        ),
        1 => Just(Op::EndRun),
        1 => Just(Op::Solve),
        1 => Just(Op::SolveFull),
        1 => Just(Op::FollowUp),
        1 => Just(Op::ContinueFollowUp),
    ]
}

/// Every node's list is the factors in use on it, in increasing index, and ends at its
/// `last_factor`; the unary factors written for any window are those of a brute-force
/// filter of all the factors (each node's anchor, then its factors in index order); and
/// each node's observation curvature is the brute-force sum (and is left alone on a node
/// without factors).
fn check_index(map: &mut Map, window: (usize, usize)) {
    let n = map.grid.n;
    let used = map.factors;
    let view = map.storage.view();
    let (nodes, factors) = (&view.nodes[..n], &view.factors[..used]);
    for (k, s) in nodes.iter().enumerate() {
        let listed: Vec<usize> = node_factors(factors, s).map(|(i, _)| i).collect();
        let brute: Vec<usize> = (0..used).filter(|&i| factors[i].node == k).collect();
        assert_eq!(listed, brute, "node {k}'s factors");
        assert_eq!(s.last_factor, brute.last().copied().unwrap_or(NO_FACTOR));
    }
    let (lo, hi) = (window.0.min(n - 1), window.1.min(n - 1));
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    let kernel = map.config.kernel();
    let w = map.anchor_information;
    let mut indexed = std::vec![UNARY_ZERO; n + used];
    let written = scatter_unary(&nodes[lo..=hi], factors, &mut indexed, w, kernel);
    let mut brute = Vec::new();
    for (k, s) in nodes[lo..=hi].iter().enumerate() {
        let prior = Vector2::new(s.prior.along_m, s.prior.normal_m);
        brute.push(Unary::new(k, prior, Matrix2::new(w, 0.0, 0.0, w)));
        for f in factors.iter().filter(|f| f.node == lo + k) {
            let target = Vector2::new(s.prior.along_m, f.lateral_m);
            let v = f.information;
            brute.push(Unary::new(k, target, Matrix2::new(v, 0.0, 0.0, v)).with_kernel(kernel));
        }
    }
    assert_eq!(&indexed[..written], brute.as_slice(), "window {lo}..={hi}");
    // The curvatures are the map's state between re-solves: put back after the check.
    let kept: Vec<f64> = nodes.iter().map(|s| s.curvature).collect();
    map.observation_curvature(0, n - 1);
    let view = map.storage.view();
    for (k, (s, x)) in view.nodes[..n].iter().zip(view.estimate).enumerate() {
        let mut on_node = view.factors[..used]
            .iter()
            .filter(|f| f.node == k)
            .peekable();
        if on_node.peek().is_none() {
            assert_eq!(
                s.curvature.to_bits(),
                kept[k].to_bits(),
                "node {k} has no factor"
            );
            continue;
        }
        let mut sum = 0.0_f64;
        for f in on_node {
            let e = Vector2::new(x.x - s.prior.along_m, x.y - f.lateral_m);
            let (weight, beta) = kernel.weight_curvature(f.information * e.norm_squared(), true);
            sum += f.information * (weight + beta * f.information * e.y * e.y).max(0.0);
        }
        assert_eq!(s.curvature.to_bits(), sum.to_bits(), "node {k}'s curvature");
    }
    for (s, c) in map.storage.view_mut().nodes.iter_mut().zip(kept) {
        s.curvature = c;
    }
}

/// The paper trial's map over a straight prior of `NODES` nodes `spacing_m` apart at
/// `y_c = 0`, in owned storage on the heap.
fn straight_map(spacing_m: f64) -> std::boxed::Box<Map> {
    let prior: Vec<CablePoint> = (0..NODES)
        .map(|i| CablePoint::new(spacing_m * i as f64, 0.0))
        .collect();
    let mut map = std::boxed::Box::new(Map::idle(RouteBuffers::new()));
    map.restart(
        RouteMapConfig::paper_trial(),
        CableParams::PAPER_TRIAL,
        SigmaLimits::PAPER_TRIAL,
        0.5,
        &prior,
    )
    .unwrap();
    map
}

/// Feeds `op` to `map` and returns the refusals; a refused observation must leave the whole
/// map as it was.
fn apply(map: &mut Map, op: &Op, time_s: &mut f64) -> Vec<RouteError> {
    let interval = map.interval();
    let at = |along: f64| interval.start_m() + interval.length_m() * (1.2 * along - 0.1);
    let mut refusals = Vec::new();
    let mut observe = |map: &mut Map, x: f64, y: f64, time_s: &mut f64, dt_s: f64| {
        let before = format!("{map:?}");
        let t = *time_s + dt_s;
        match map.add_observation(CablePoint::new(x, y), t) {
            Ok(_) => *time_s = t,
            Err(e) => {
                assert_eq!(
                    format!("{map:?}"),
                    before,
                    "a refusal ({e}) changed the map"
                );
                refusals.push(e);
            }
        }
    };
    match *op {
        Op::Observe {
            along,
            lateral_m,
            dt_s,
        } => observe(map, at(along), lateral_m, time_s, dt_s),
        Op::Run {
            along,
            lateral_m,
            step_m,
            len,
        } => {
            let x0 = at(along);
            for i in 0..len {
                let x = x0 + step_m * i as f64;
                observe(map, x, lateral_m + 0.05 * i as f64, time_s, 1.0);
            }
        }
        Op::EndRun => map.end_run(),
        Op::Solve => {
            map.solve().unwrap();
        }
        Op::SolveFull => {
            map.solve_full().unwrap();
        }
        Op::FollowUp => map.start_follow_up().unwrap(),
        Op::ContinueFollowUp => map.continue_follow_up().unwrap(),
    }
    refusals
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn the_node_index_is_a_filter_of_all_factors(
        ops in proptest::collection::vec(op(), 1..40),
        spacing_m in prop_oneof![Just(0.5), Just(1.0), 0.3..3.0_f64],
        window in (0..NODES, 0..NODES),
    ) {
        let mut map = straight_map(spacing_m);
        let mut time_s = 0.0;
        for op in &ops {
            apply(&mut map, op, &mut time_s);
            check_index(&mut map, window);
        }
    }
}

/// Surveys kept one after the other ([`RouteMap::continue_follow_up`]) until the factor
/// storage (`2 n`) runs out: the run whose re-association does not fit is refused, and the
/// index is still the brute-force filter.
#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn surveys_that_fill_the_factor_storage_keep_the_index() {
    // 0.3 m spacing: a run of 0.9 m steps makes about three factors per observation.
    let mut map = straight_map(0.3);
    let mut time_s = 0.0;
    let mut refusals = Vec::new();
    for survey in 0..5 {
        let run = Op::Run {
            along: 0.2 + 0.01 * survey as f64,
            lateral_m: 0.5,
            step_m: 0.9,
            len: 8,
        };
        refusals.extend(apply(&mut map, &run, &mut time_s));
        check_index(&mut map, (3, NODES - 5));
        map.continue_follow_up().unwrap();
    }
    let factors_full = RouteError::CapacityExhausted {
        what: Capacity::Factors,
        capacity: 2 * NODES,
    };
    assert!(refusals.contains(&factors_full), "{refusals:?}");
}
