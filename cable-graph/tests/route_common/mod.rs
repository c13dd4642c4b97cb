//! Shared helpers for the route-map tests: Vec-backed storage, as a host would hold it, the
//! paper trial's envelope, and a map of the paper trial's configuration over them.
#![allow(dead_code)]

use cable_catenary::{CableParams, Envelope, SigmaLimits};
use cable_frame::CablePoint;
use cable_graph::route::{BETWEEN_ZERO, UNARY_ZERO};
use cable_graph::{
    FactorSlot, NodeScratch, NodeSlot, ObservationSlot, RouteMap, RouteMapConfig, RouteSlices,
    RouteStorage,
};
use nalgebra::{Matrix2, Vector2};

/// Envelope table capacity of the tests' route maps.
pub const E: usize = 2048;

/// A straight prior of `n` nodes `spacing` apart along `x_c` from 0, at `y_c = 0`.
pub fn straight(n: usize, spacing: f64) -> Vec<CablePoint> {
    (0..n)
        .map(|i| CablePoint::new(spacing * i as f64, 0.0))
        .collect()
}

/// The paper trial's envelope at a 0.1 m step.
pub fn envelope() -> Envelope<E> {
    Envelope::try_new(CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.1).unwrap()
}

/// A route map of the paper trial's configuration and envelope over `prior`, in `host`.
pub fn paper_map<'a>(prior: &[CablePoint], host: &'a mut Host) -> RouteMap<'a, E> {
    RouteMap::try_new(
        RouteMapConfig::paper_trial(),
        envelope(),
        prior,
        host.storage(),
    )
    .unwrap()
}

/// Vec-backed storage, as a host would hold it.
pub struct Host {
    nodes: Vec<NodeSlot>,
    estimate: Vec<Vector2<f64>>,
    covariance: Vec<Matrix2<f64>>,
    between: Vec<cable_graph::Between>,
    factors: Vec<FactorSlot>,
    unary: Vec<cable_graph::Unary>,
    workspace: Vec<NodeScratch>,
    observations: Vec<ObservationSlot>,
    bend: Vec<cable_graph::Bend>,
    bend_workspace: Vec<cable_graph::BendScratch>,
}

impl Host {
    /// Storage for `n` nodes, `factors` observation factors and `observations` observations.
    pub fn new(n: usize, factors: usize, observations: usize) -> Self {
        Self {
            nodes: vec![NodeSlot::ZERO; n],
            estimate: vec![Vector2::zeros(); n],
            covariance: vec![Matrix2::zeros(); n],
            between: vec![BETWEEN_ZERO; n],
            factors: vec![FactorSlot::ZERO; factors],
            unary: vec![UNARY_ZERO; n + factors],
            workspace: vec![NodeScratch::ZERO; n],
            observations: vec![ObservationSlot::ZERO; observations],
            bend: Vec::new(),
            bend_workspace: Vec::new(),
        }
    }

    /// The same storage with room for a curvature shape prior.
    pub fn with_bend(mut self) -> Self {
        let n = self.nodes.len();
        self.bend = vec![cable_graph::route::BEND_ZERO; RouteStorage::bend_len(n)];
        self.bend_workspace = vec![cable_graph::BendScratch::ZERO; n];
        self
    }

    /// The slices as the route map's validated storage.
    pub fn storage(&mut self) -> RouteStorage<'_> {
        RouteStorage::try_new(RouteSlices {
            nodes: &mut self.nodes,
            estimate: &mut self.estimate,
            covariance: &mut self.covariance,
            between: &mut self.between,
            factors: &mut self.factors,
            unary: &mut self.unary,
            workspace: &mut self.workspace,
            observations: &mut self.observations,
        })
        .unwrap()
        .with_bend(&mut self.bend, &mut self.bend_workspace)
    }
}
