//! The paper's trial geometry: a straight cable, a prior offset 7.5 m from it, one accepted
//! run of four observations on the cable.

use cable_catenary::{CableParams, Envelope, SigmaLimits, closed_form};
use cable_frame::CablePoint;
use cable_graph::{AnchorCorrelation, FilterOutcome, RouteBuffers, RouteMap, RouteMapConfig};

fn envelope() -> Envelope<2048> {
    Envelope::try_new(CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.1).unwrap()
}

/// 100 nodes, 1.2 m apart (118.8 m), at y_c = 7.5 m; the true cable is y_c = 0.
fn prior() -> Vec<CablePoint> {
    (0..100)
        .map(|i| CablePoint::new(1.2 * i as f64, 7.5))
        .collect()
}

const RUN: [f64; 4] = [40.0, 40.9, 41.8, 42.7];

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn one_run_moves_the_route_onto_the_cable_and_shapes_the_envelope() {
    let mut buffers = Box::new(RouteBuffers::<100, 64>::new());
    let mut map = RouteMap::try_new(
        RouteMapConfig::paper_trial(),
        envelope(),
        &prior(),
        buffers.storage(),
    )
    .unwrap();
    let mut last = None;
    for (i, x) in RUN.iter().enumerate() {
        last = Some(
            map.add_observation(CablePoint::new(*x, 0.0), 4.5 * i as f64)
                .unwrap(),
        );
    }
    let Some(FilterOutcome::Accepted { run_len: 4, report }) = last else {
        panic!("{last:?}");
    };
    assert!(report.solver.termination.is_converged(), "{report:?}");

    let limits = SigmaLimits::PAPER_TRIAL;
    for node in map.nodes() {
        let x = node.prior.along_m;
        // Near the run: within 1 m of the truth.
        if (RUN[0] - 3.0..=RUN[3] + 3.0).contains(&x) {
            assert!(
                node.estimate.normal_m.abs() < 1.0,
                "{x}: {}",
                node.estimate.normal_m
            );
        }
        // The envelope: sigma_min at the run, then the catenary's lateral offset (the closed
        // form, an independent computation) of the distance to the nearest observation.
        let d = if x < RUN[0] {
            RUN[0] - x
        } else if x > RUN[3] {
            x - RUN[3]
        } else {
            RUN.iter()
                .map(|r| (x - r).abs())
                .fold(f64::INFINITY, f64::min)
        };
        let catenary =
            closed_form::lateral_offset_at_m(&CableParams::PAPER_TRIAL, d).unwrap_or(f64::INFINITY);
        let expected = catenary.clamp(limits.min_m(), limits.max_m());
        assert!(
            (node.sigma_m - expected).abs() < 0.01,
            "{x}: {} vs {expected}",
            node.sigma_m
        );
    }
    // sigma_min at the run, growing both ways, sigma_max far away.
    assert_eq!(map.sigma_m(41.0), limits.min_m());
    assert!(map.sigma_m(41.0 - 30.0) > limits.min_m());
    assert!(map.sigma_m(42.7 + 49.0) > 9.0 && map.sigma_m(42.7 + 49.0) < 11.0);
    assert_eq!(map.sigma_m(118.8), limits.max_m());
    // The estimate's lateral marginal std is smallest at the run.
    let (along, std) = map
        .nodes()
        .map(|n| (n.prior.along_m, n.marginal_std_m))
        .fold(
            (f64::NAN, f64::INFINITY),
            |a, b| if b.1 < a.1 { b } else { a },
        );
    assert!((RUN[0] - 1.2..=RUN[3] + 1.2).contains(&along), "{along}");
    assert!(std < 3.0, "{std}");
    assert!(map.nodes().all(|n| n.marginal_std_m > std - 1e-12));
}

/// The literal reading (independent anchors of sigma_max on every node) holds the route far
/// from the run: the reason the default shares the anchors (see the route module docs).
#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn independent_anchors_hold_the_route_near_the_prior() {
    let config = RouteMapConfig::paper_trial()
        .with_anchor(14.14, AnchorCorrelation::Independent)
        .unwrap();
    let mut buffers = Box::new(RouteBuffers::<100, 64>::new());
    let mut map = RouteMap::try_new(config, envelope(), &prior(), buffers.storage()).unwrap();
    for (i, x) in RUN.iter().enumerate() {
        map.add_observation(CablePoint::new(*x, 0.0), 4.5 * i as f64)
            .unwrap();
    }
    let y = map.lateral_m(41.35).unwrap();
    assert!(y > 3.0, "{y}");
}
