//! Calls every entry point that carries `#[no_panic]` (the solver, and `RouteMap`'s
//! `add_observation`, `end_run`, `solve`, `solve_full`, `lateral_m`, `sigma_m` and `start_follow_up`), so
//! that a release build with the `no-panic` feature links them and fails if the compiler cannot
//! prove one panic-free.
//!
//! ```text
//! CARGO_PROFILE_RELEASE_LTO=fat CARGO_PROFILE_RELEASE_CODEGEN_UNITS=1 \
//!     cargo test --release -p cable-graph --features no-panic --test no_panic
//! ```

use cable_catenary::{CableParams, Envelope, SigmaLimits};
use cable_frame::CablePoint;
use cable_graph::{RouteBuffers, RouteMap, RouteMapConfig};
use std::hint::black_box;

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn route_map_entry_points_link_without_panics() {
    let prior: Vec<CablePoint> = (0..40)
        .map(|i| CablePoint::new(1.2 * i as f64, 7.5))
        .collect();
    let envelope =
        Envelope::<256>::try_new(CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.5).unwrap();
    let mut buffers = Box::new(RouteBuffers::<40, 32>::new());
    let mut map = RouteMap::try_new(
        RouteMapConfig::paper_trial(),
        envelope,
        &prior,
        buffers.storage(),
    )
    .unwrap();
    for i in 0..4 {
        let seen = CablePoint::new(black_box(20.0 + 0.9 * i as f64), black_box(0.0));
        map.add_observation(seen, i as f64).unwrap();
    }
    map.end_run();
    map.solve().unwrap();
    map.solve_full().unwrap();
    let lateral = map.lateral_m(black_box(21.0)).unwrap();
    let sigma = map.sigma_m(black_box(30.0));
    assert!(lateral.abs() < 3.0 && (3.0..=14.14).contains(&sigma));
    map.start_follow_up().unwrap();
}
