//! The route map allocates nothing: construction, the filter, association, solves, queries
//! and the follow-up, with a counting global allocator (per thread) and a positive control.

use cable_catenary::{CableParams, Envelope, SigmaLimits};
use cable_frame::CablePoint;
use cable_graph::{RouteBuffers, RouteMap, RouteMapConfig};
use cable_graph_alloc_counter::{Counting, allocations_during};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn positive_control_counts_allocations() {
    let n = allocations_during(|| {
        std::hint::black_box(vec![1u8; 16]);
    });
    assert!(n >= 1);
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn the_route_map_never_allocates() {
    let prior: Vec<CablePoint> = (0..100)
        .map(|i| CablePoint::new(1.2 * i as f64, 7.5))
        .collect();
    let mut buffers = Box::new(RouteBuffers::<100, 64>::new());
    let mut sum = 0.0;
    let count = allocations_during(|| {
        let envelope =
            Envelope::<2048>::try_new(CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.1)
                .unwrap();
        let mut map = RouteMap::try_new(
            RouteMapConfig::paper_trial(),
            envelope,
            &prior,
            buffers.storage(),
        )
        .unwrap();
        for (i, x) in [40.0, 40.9, 41.8, 42.7, 43.6].into_iter().enumerate() {
            map.add_observation(CablePoint::new(x, 0.0), i as f64)
                .unwrap();
        }
        map.end_run();
        assert!(
            map.add_observation(CablePoint::new(f64::NAN, 0.0), 9.0)
                .is_err()
        );
        map.solve().unwrap();
        sum += map.lateral_m(41.0).unwrap() + map.sigma_m(80.0);
        sum += map.nodes().map(|n| n.marginal_std_m).sum::<f64>();
        map.start_follow_up().unwrap();
        map.add_observation(CablePoint::new(60.0, -1.0), 10.0)
            .unwrap();
    });
    assert_eq!(count, 0);
    assert!(sum.is_finite());
}
