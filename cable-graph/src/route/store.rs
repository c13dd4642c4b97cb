//! Where the route map's arrays live: one map, two kinds of storage.
//!
//! [`RouteMap`](super::RouteMap) is written once, generic over a [`RouteStore`], and the
//! store has two faces (heapless writes its `Vec` the same way, once over owned and slice
//! storage):
//!
//! * [`RouteStorage<'a>`](RouteStorage): validated caller slices, borrowed. The host's face:
//!   each slice a `Vec` of any length, chosen at run time (a 100,000-node route).
//! * [`RouteBuffers<NODES, OBS>`](RouteBuffers): arrays with const-generic capacities, owned.
//!   The microcontroller's face: the map, and a tracker around it, hold their storage, so the
//!   whole tracker can be one `static` built by a `const` initialiser.
//!
//! The trait is sealed: the map trusts a store to hand out the same slices, of the same
//! lengths, every time, which only these two are checked to do. Both hand out their slices
//! through a [`RouteStorage`] (mutable) or a shared view, so the map's code never knows which
//! one it holds.

use nalgebra::{Matrix2, Vector2};

use super::storage::{FactorSlot, NodeSlot, ObservationSlot, RouteBuffers, RouteStorage};
use crate::{Bend, BendScratch, Between, NodeScratch, Unary};

/// Storage a [`RouteMap`](super::RouteMap) can live in: [`RouteStorage`] (borrowed caller
/// slices) or [`RouteBuffers`] (owned arrays). Sealed.
pub trait RouteStore: sealed::Access {}

impl RouteStore for RouteStorage<'_> {}

impl<const NODES: usize, const OBS: usize> RouteStore for RouteBuffers<NODES, OBS> {}

pub(crate) mod sealed {
    use super::{
        Bend, BendScratch, Between, FactorSlot, Matrix2, NodeScratch, NodeSlot, ObservationSlot,
        RouteStorage, Unary, Vector2,
    };

    /// The store's slices, shared.
    #[derive(Clone, Copy, Debug)]
    pub struct View<'s> {
        pub(crate) nodes: &'s [NodeSlot],
        pub(crate) estimate: &'s [Vector2<f64>],
        pub(crate) covariance: &'s [Matrix2<f64>],
        pub(crate) between: &'s [Between],
        pub(crate) factors: &'s [FactorSlot],
        pub(crate) unary: &'s [Unary],
        pub(crate) workspace: &'s [NodeScratch],
        pub(crate) observations: &'s [ObservationSlot],
        pub(crate) bend: &'s [Bend],
        pub(crate) bend_workspace: &'s [BendScratch],
    }

    impl View<'_> {
        /// Observation factors the store holds for a route of `nodes` nodes (as
        /// [`RouteStorage::factor_capacity`]).
        pub(crate) fn factor_capacity(&self, nodes: usize) -> usize {
            self.factors
                .len()
                .min(self.unary.len().saturating_sub(nodes))
        }

        /// The largest route, in nodes, the store holds (as
        /// [`RouteStorage::node_capacity`]).
        pub(crate) fn node_capacity(&self) -> usize {
            self.nodes
                .len()
                .min(self.estimate.len())
                .min(self.covariance.len())
                .min(self.workspace.len())
                .min(self.between.len().saturating_add(1))
        }

        /// The largest route whose curvature shape prior the store holds (as
        /// [`RouteStorage::bend_capacity`]).
        pub(crate) fn bend_capacity(&self) -> usize {
            crate::route::storage::bend_capacity(self.bend, self.bend_workspace)
        }
    }

    /// How the map reaches a store's slices. Private to the crate: the [`RouteStore`]
    /// implementations are the only ones.
    ///
    /// [`RouteStore`]: super::RouteStore
    pub trait Access {
        /// The slices, shared.
        fn view(&self) -> View<'_>;
        /// The slices, mutable, as a [`RouteStorage`] that borrows the store.
        fn view_mut(&mut self) -> RouteStorage<'_>;
    }
}

impl sealed::Access for RouteStorage<'_> {
    #[inline(always)]
    fn view(&self) -> sealed::View<'_> {
        sealed::View {
            nodes: self.nodes,
            estimate: self.estimate,
            covariance: self.covariance,
            between: self.between,
            factors: self.factors,
            unary: self.unary,
            workspace: self.workspace,
            observations: self.observations,
            bend: self.bend,
            bend_workspace: self.bend_workspace,
        }
    }

    #[inline(always)]
    fn view_mut(&mut self) -> RouteStorage<'_> {
        self.reborrow()
    }
}

impl<const NODES: usize, const OBS: usize> sealed::Access for RouteBuffers<NODES, OBS> {
    #[inline(always)]
    fn view(&self) -> sealed::View<'_> {
        self.shared()
    }

    #[inline(always)]
    fn view_mut(&mut self) -> RouteStorage<'_> {
        self.storage()
    }
}
