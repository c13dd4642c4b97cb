//! The route storage's byte counts against the real slot types.

use cable_graph::route::{BETWEEN_ZERO, UNARY_ZERO};
use cable_graph::{
    Between, FactorSlot, NodeScratch, NodeSlot, ObservationSlot, RouteBuffers, RouteSlices,
    RouteStorage, Unary,
};
use core::mem::{size_of, size_of_val};
use nalgebra::{Matrix2, Vector2};

#[test]
fn per_entry_sizes_are_the_documented_ones() {
    // The table in the `route::storage` module docs.
    assert_eq!(size_of::<NodeSlot>(), 64);
    assert_eq!(size_of::<Vector2<f64>>(), 16);
    assert_eq!(size_of::<Matrix2<f64>>(), 32);
    assert_eq!(size_of::<Between>(), 48);
    assert_eq!(size_of::<FactorSlot>(), 32);
    assert_eq!(size_of::<Unary>(), 72);
    assert_eq!(size_of::<NodeScratch>(), 64);
    assert_eq!(size_of::<ObservationSlot>(), 32);
}

#[test]
fn bytes_for_is_the_size_of_the_smallest_storage_that_fits() {
    for (n, f, o) in [
        (2, 0, 0),
        (100, 200, 256),
        (10_001, 10_001, 20_000),
        (1234, 7, 99),
    ] {
        let mut nodes = vec![NodeSlot::ZERO; RouteStorage::node_len(n)];
        let mut estimate = vec![Vector2::zeros(); RouteStorage::node_len(n)];
        let mut covariance = vec![Matrix2::zeros(); RouteStorage::node_len(n)];
        let mut between = vec![BETWEEN_ZERO; RouteStorage::between_len(n)];
        let mut factors = vec![FactorSlot::ZERO; f];
        let mut unary = vec![UNARY_ZERO; RouteStorage::unary_len(n, f)];
        let mut workspace = vec![NodeScratch::ZERO; RouteStorage::node_len(n)];
        let mut observations = vec![ObservationSlot::ZERO; o];
        let bytes = size_of_val(nodes.as_slice())
            + size_of_val(estimate.as_slice())
            + size_of_val(covariance.as_slice())
            + size_of_val(between.as_slice())
            + size_of_val(factors.as_slice())
            + size_of_val(unary.as_slice())
            + size_of_val(workspace.as_slice())
            + size_of_val(observations.as_slice());
        assert_eq!(RouteStorage::bytes_for(n, f, o), bytes);
        assert_eq!(
            bytes,
            296 * n - 48 + 104 * f + 32 * o,
            "the module docs' formula"
        );
        let storage = RouteStorage::try_new(RouteSlices {
            nodes: &mut nodes,
            estimate: &mut estimate,
            covariance: &mut covariance,
            between: &mut between,
            factors: &mut factors,
            unary: &mut unary,
            workspace: &mut workspace,
            observations: &mut observations,
        })
        .unwrap();
        assert_eq!(storage.node_capacity(), n);
        assert_eq!(storage.factor_capacity(n), f);
        assert_eq!(storage.observation_capacity(), o);
    }
    assert_eq!(RouteStorage::bytes_for(usize::MAX, 1, 1), usize::MAX);
}

#[test]
fn route_buffers_take_what_their_docs_say() {
    assert_eq!(
        size_of::<RouteBuffers<100, 256>>(),
        RouteStorage::bytes_for(100, 200, 256) + size_of::<Between>()
    );
    assert_eq!(size_of::<RouteBuffers<100, 256>>(), 504 * 100 + 32 * 256);
}
