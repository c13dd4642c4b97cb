//! Calls every entry point that carries `#[no_panic]`, so that a release build with the
//! `no-panic` feature links them and fails if the compiler cannot prove one panic-free:
//!
//! ```text
//! CARGO_PROFILE_RELEASE_CODEGEN_UNITS=1 cargo test --release -p catenary --features no-panic --test no_panic
//! ```

use cable_catenary::{CableParams, Envelope, SigmaLimits};
use std::hint::black_box;

#[test]
fn per_frame_entry_points_link_without_panics() {
    let params = CableParams::try_new(black_box(12.7), 1.0, 0.1, 1540.0, 200_000.0).unwrap();
    let envelope = Envelope::<512>::try_new(params, SigmaLimits::PAPER_TRIAL, 0.5).unwrap();
    let sigma = envelope.sigma_m(black_box(40.0));
    let raw = envelope.unclamped_lateral_m(black_box(40.0));
    let allowance = envelope.segment_allowance_m(black_box(40.0), black_box(1.2));
    assert!((3.0..=14.14).contains(&sigma) && raw > 0.0 && allowance > 0.0);
}
