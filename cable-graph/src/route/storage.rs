//! Caller-provided storage of the route map.
//!
//! The map never allocates. Its working set lives in slices the caller owns, so that a
//! 100,000-node route works on a host (each slice a `Vec`) without the library touching the
//! heap or the stack, and a 100-node route fits a microcontroller ([`RouteBuffers`] in a
//! `static`). The slices are separate because the solver layer needs contiguous arrays of
//! each kind (estimates, factors, covariances, scratch); [`RouteSlices`] names them.
//!
//! | slice | length | per entry |
//! |---|---|---|
//! | `nodes` | `>= n` | 64 B: prior node, envelope bookkeeping, its factor list's ends, solve scratch |
//! | `estimate` | `>= n` | 16 B |
//! | `covariance` | `>= n` | 32 B |
//! | `between` | `>= n - 1` | 48 B |
//! | `factors` | `F` | 32 B: observation factor sources (node, lateral target, information, next on the node) |
//! | `unary` | `n + F` | 72 B: the solver's factors, `n` anchors and `F` observations |
//! | `workspace` | `>= n` | 64 B |
//! | `observations` | `O` | 32 B: position, time, standard deviation |
//! | `bend` (optional) | `>= n - 2` | 48 B: bend factors, for a curvature shape prior |
//! | `bend_workspace` (optional) | `>= n` | 32 B: the bent solve's scratch |
//!
//! In all `296 n − 48 + 104 F + 32 O` bytes (without the optional bend slices, which a map
//! with a curvature shape prior needs: [`RouteStorage::with_bend`], 80 B more per node) for
//! `n` nodes, `F` observation factors and `O`
//! observations ([`RouteStorage::bytes_for`], with the slice lengths from
//! [`RouteStorage::node_len`], [`RouteStorage::between_len`] and [`RouteStorage::unary_len`];
//! `tests/route_storage.rs` checks the table against `size_of` of the slot types): about
//! 400 B per node with one observation factor per node, 3.0 GB for a 1,000 km route of
//! 10 million nodes before any observation (sizes on a 64-bit host; on a 32-bit target the
//! indices are 4 B and the slots of `nodes` and `factors` 56 B and 24 B). The windowed
//! re-solve ([`RouteMap::solve`]) uses no more of it than the full one.
//!
//! [`RouteMap::solve`]: super::RouteMap::solve
//!
//! The solver layer wants unary factors sorted by node; observation factors come run by run,
//! so they are kept as sources, indexed by node, and copied into `unary` by node at every
//! solve, each node's anchor first. The index is a list per node in increasing factor index
//! (the order the factors were added in): the node's first and last factor in its
//! [`NodeSlot`], the next one in each [`FactorSlot`]. Factors are only appended (a run's
//! block after the others) and removed from the end (the current run's block, re-associated
//! as the run grows), so both are O(1) per factor (a removal walks the node's list to its new
//! end), and a window of `w` nodes with `F_w` factors on them is written in O(w + F_w),
//! whatever the number of factors elsewhere.

use cable_frame::CablePoint;
use nalgebra::{Matrix2, Vector2};

use super::error::{Capacity, RouteError};
use super::store::sealed::View;
use crate::{Bend, BendScratch, Between, NodeScratch, Unary};

/// Per-node state of the route map. Opaque: initialise arrays with [`NodeSlot::ZERO`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodeSlot {
    /// The prior node (updated by a follow-up survey).
    pub(crate) prior: CablePoint,
    /// Along of the nearest accepted observation (clamped onto the route), NaN if none.
    pub(crate) nearest_m: f64,
    /// Smallest along of an accepted observation in `[x_i, x_{i+1})`, +inf if none.
    pub(crate) cell_lo_m: f64,
    /// Largest along of an accepted observation in `[x_i, x_{i+1})`, -inf if none.
    pub(crate) cell_hi_m: f64,
    /// Index in `factors` of the node's first observation factor, [`NO_FACTOR`] if none: the
    /// head of the node's list, which runs in increasing index ([`FactorSlot::next`]).
    pub(crate) first_factor: usize,
    /// Index of the node's last observation factor (its list's tail), [`NO_FACTOR`] if none.
    pub(crate) last_factor: usize,
    /// Lateral curvature of the node's observation factors at the estimate, 1/m^2 (the
    /// windowed re-solve's scratch, written for the nodes it reads and those of the latest
    /// run; 0 on a node that never had one).
    pub(crate) curvature: f64,
}

/// The end of a node's list of observation factors ([`NodeSlot::first_factor`],
/// [`FactorSlot::next`]).
pub(crate) const NO_FACTOR: usize = usize::MAX;

impl NodeSlot {
    /// An empty slot, for initialising arrays.
    pub const ZERO: Self = Self {
        prior: CablePoint::new(0.0, 0.0),
        nearest_m: f64::NAN,
        cell_lo_m: f64::INFINITY,
        cell_hi_m: f64::NEG_INFINITY,
        first_factor: NO_FACTOR,
        last_factor: NO_FACTOR,
        curvature: 0.0,
    };
}

impl Default for NodeSlot {
    fn default() -> Self {
        Self::ZERO
    }
}

/// One stored observation. Opaque: initialise arrays with [`ObservationSlot::ZERO`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObservationSlot {
    pub(crate) point: CablePoint,
    pub(crate) time_s: f64,
    /// Its standard deviation, m: the configured one or, from the navigation's covariance,
    /// a larger one (never smaller).
    pub(crate) sigma_m: f64,
}

impl ObservationSlot {
    /// An empty slot, for initialising arrays.
    pub const ZERO: Self = Self {
        point: CablePoint::new(0.0, 0.0),
        time_s: 0.0,
        sigma_m: 0.0,
    };
}

impl Default for ObservationSlot {
    fn default() -> Self {
        Self::ZERO
    }
}

/// One observation factor's source: the node, the interpolated lateral target and its
/// information, and the next factor on the same node. Opaque: initialise arrays with
/// [`FactorSlot::ZERO`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FactorSlot {
    pub(crate) node: usize,
    pub(crate) lateral_m: f64,
    /// `1 / sigma^2` of the observations it is made from (module `association`), 1/m^2,
    /// isotropic.
    pub(crate) information: f64,
    /// Index of the next factor on `node` (a larger one), [`NO_FACTOR`] at the list's end.
    pub(crate) next: usize,
}

impl FactorSlot {
    /// An empty slot, for initialising arrays.
    pub const ZERO: Self = Self {
        node: 0,
        lateral_m: 0.0,
        information: 0.0,
        next: NO_FACTOR,
    };
}

impl Default for FactorSlot {
    fn default() -> Self {
        Self::ZERO
    }
}

/// A placeholder unary factor for initialising storage arrays (any valid factor would do:
/// the map overwrites every entry it uses).
pub const UNARY_ZERO: Unary =
    Unary::new(0, Vector2::new(0.0, 0.0), Matrix2::new(1.0, 0.0, 0.0, 1.0));

/// A placeholder bend factor for initialising storage arrays.
pub const BEND_ZERO: Bend = Bend::new(Vector2::new(0.0, 0.0), Matrix2::new(1.0, 0.0, 0.0, 1.0));

/// The nodes a curvature shape prior fits in with these bend slices: `min(bend + 2,
/// workspace)`, 0 when either is empty.
pub(crate) fn bend_capacity(bend: &[Bend], workspace: &[BendScratch]) -> usize {
    if bend.is_empty() || workspace.is_empty() {
        0
    } else {
        bend.len().saturating_add(2).min(workspace.len())
    }
}

/// A placeholder between factor for initialising storage arrays.
pub const BETWEEN_ZERO: Between =
    Between::new(Vector2::new(0.0, 0.0), Matrix2::new(1.0, 0.0, 0.0, 1.0));

/// The caller's slices, by name, for [`RouteStorage::try_new`].
#[derive(Debug)]
pub struct RouteSlices<'a> {
    /// Per-node state, one per node.
    pub nodes: &'a mut [NodeSlot],
    /// Node estimates, one per node.
    pub estimate: &'a mut [Vector2<f64>],
    /// Marginal covariances, one per node.
    pub covariance: &'a mut [Matrix2<f64>],
    /// Shape factors, one per node (the last one is unused).
    pub between: &'a mut [Between],
    /// Observation factor sources, one per observation factor.
    pub factors: &'a mut [FactorSlot],
    /// The solver's unary factors, rebuilt sorted by node at every solve: one anchor per
    /// node plus one per observation factor.
    pub unary: &'a mut [Unary],
    /// Solver scratch, one per node.
    pub workspace: &'a mut [NodeScratch],
    /// Accepted and pending observations.
    pub observations: &'a mut [ObservationSlot],
}

/// Validated caller storage for a [`RouteMap`](super::RouteMap): capacity for
/// [`Self::node_capacity`] nodes, [`Self::observation_capacity`] observations and
/// `unary.len() - nodes` observation factors.
#[derive(Debug)]
pub struct RouteStorage<'a> {
    pub(crate) nodes: &'a mut [NodeSlot],
    pub(crate) estimate: &'a mut [Vector2<f64>],
    pub(crate) covariance: &'a mut [Matrix2<f64>],
    pub(crate) between: &'a mut [Between],
    pub(crate) factors: &'a mut [FactorSlot],
    pub(crate) unary: &'a mut [Unary],
    pub(crate) workspace: &'a mut [NodeScratch],
    pub(crate) observations: &'a mut [ObservationSlot],
    /// Bend factors, `n - 2` for `n` nodes, or empty without a curvature shape prior.
    pub(crate) bend: &'a mut [Bend],
    /// The solver's bend scratch, one per node, or empty.
    pub(crate) bend_workspace: &'a mut [BendScratch],
    node_capacity: usize,
}

impl<'a> RouteStorage<'a> {
    /// Storage from caller slices. The node capacity is the shortest of the per-node
    /// slices (`between` counts one more than it holds, as a chain of `n` nodes has `n - 1`
    /// shape factors); `unary` must hold at least one anchor per node of that capacity.
    ///
    /// ```
    /// use cable_graph::route::{BETWEEN_ZERO, UNARY_ZERO};
    /// use cable_graph::{
    ///     FactorSlot, NodeScratch, NodeSlot, ObservationSlot, RouteSlices, RouteStorage,
    /// };
    /// use nalgebra::{Matrix2, Vector2};
    /// let n = 100_000; // on a host: every slice on the heap, none on the stack
    /// let mut nodes = vec![NodeSlot::ZERO; n];
    /// let mut estimate = vec![Vector2::zeros(); n];
    /// let mut covariance = vec![Matrix2::zeros(); n];
    /// let mut between = vec![BETWEEN_ZERO; n];
    /// let mut factors = vec![FactorSlot::ZERO; n];
    /// let mut unary = vec![UNARY_ZERO; 2 * n];
    /// let mut workspace = vec![NodeScratch::ZERO; n];
    /// let mut observations = vec![ObservationSlot::ZERO; 10_000];
    /// let storage = RouteStorage::try_new(RouteSlices {
    ///     nodes: &mut nodes,
    ///     estimate: &mut estimate,
    ///     covariance: &mut covariance,
    ///     between: &mut between,
    ///     factors: &mut factors,
    ///     unary: &mut unary,
    ///     workspace: &mut workspace,
    ///     observations: &mut observations,
    /// })?;
    /// assert_eq!(storage.node_capacity(), n);
    /// assert_eq!(storage.factor_capacity(n), n);
    /// # Ok::<(), cable_graph::RouteError>(())
    /// ```
    ///
    /// # Errors
    /// [`RouteError::StorageTooSmall`] when the per-node slices hold fewer than two nodes or
    /// `unary` holds fewer than one entry per node.
    pub fn try_new(slices: RouteSlices<'a>) -> Result<Self, RouteError> {
        let node_capacity = slices
            .nodes
            .len()
            .min(slices.estimate.len())
            .min(slices.covariance.len())
            .min(slices.workspace.len())
            .min(slices.between.len().saturating_add(1));
        if node_capacity < 2 {
            return Err(RouteError::StorageTooSmall {
                what: Capacity::Nodes,
                required: 2,
                provided: node_capacity,
            });
        }
        if slices.unary.len() < node_capacity {
            return Err(RouteError::StorageTooSmall {
                what: Capacity::Factors,
                required: node_capacity,
                provided: slices.unary.len(),
            });
        }
        Ok(Self {
            nodes: slices.nodes,
            estimate: slices.estimate,
            covariance: slices.covariance,
            between: slices.between,
            factors: slices.factors,
            unary: slices.unary,
            workspace: slices.workspace,
            observations: slices.observations,
            bend: &mut [],
            bend_workspace: &mut [],
            node_capacity,
        })
    }

    /// The same storage with room for a curvature shape prior
    /// ([`RouteMapSettings::curvature_scale`](super::RouteMapSettings::curvature_scale)):
    /// `bend` holds the bend factors (`n - 2` for `n` nodes, [`Self::bend_len`]) and
    /// `workspace` the solver's scratch for them (one per node), 48 B and 32 B per entry.
    /// A map whose configuration has no curvature prior never touches them.
    ///
    /// ```
    /// use cable_graph::route::{BEND_ZERO, BETWEEN_ZERO, UNARY_ZERO};
    /// use cable_graph::{
    ///     BendScratch, FactorSlot, NodeScratch, NodeSlot, ObservationSlot, RouteSlices,
    ///     RouteStorage,
    /// };
    /// use nalgebra::{Matrix2, Vector2};
    /// let n = 1_000;
    /// let (mut nodes, mut estimate) = (vec![NodeSlot::ZERO; n], vec![Vector2::zeros(); n]);
    /// let (mut covariance, mut between) = (vec![Matrix2::zeros(); n], vec![BETWEEN_ZERO; n]);
    /// let (mut factors, mut unary) = (vec![FactorSlot::ZERO; n], vec![UNARY_ZERO; 2 * n]);
    /// let (mut workspace, mut observations) =
    ///     (vec![NodeScratch::ZERO; n], vec![ObservationSlot::ZERO; 1_000]);
    /// let mut bend = vec![BEND_ZERO; RouteStorage::bend_len(n)];
    /// let mut bend_workspace = vec![BendScratch::ZERO; n];
    /// let storage = RouteStorage::try_new(RouteSlices {
    ///     nodes: &mut nodes,
    ///     estimate: &mut estimate,
    ///     covariance: &mut covariance,
    ///     between: &mut between,
    ///     factors: &mut factors,
    ///     unary: &mut unary,
    ///     workspace: &mut workspace,
    ///     observations: &mut observations,
    /// })?
    /// .with_bend(&mut bend, &mut bend_workspace);
    /// assert_eq!(storage.bend_capacity(), n);
    /// # Ok::<(), cable_graph::RouteError>(())
    /// ```
    #[must_use]
    pub fn with_bend(self, bend: &'a mut [Bend], workspace: &'a mut [BendScratch]) -> Self {
        Self {
            bend,
            bend_workspace: workspace,
            ..self
        }
    }

    /// Entries needed in the bend slice for `nodes` nodes: one bend factor per three
    /// consecutive nodes.
    #[must_use]
    pub const fn bend_len(nodes: usize) -> usize {
        nodes.saturating_sub(2)
    }

    /// The largest route, in nodes, whose curvature shape prior the bend slices hold (0
    /// without them).
    #[must_use]
    pub fn bend_capacity(&self) -> usize {
        bend_capacity(self.bend, self.bend_workspace)
    }

    /// Entries needed in each per-node slice (`nodes`, `estimate`, `covariance`,
    /// `workspace`) for a route of `nodes` nodes.
    #[must_use]
    pub const fn node_len(nodes: usize) -> usize {
        nodes
    }

    /// Entries needed in `between` for `nodes` nodes: one shape factor per segment.
    #[must_use]
    pub const fn between_len(nodes: usize) -> usize {
        nodes.saturating_sub(1)
    }

    /// Entries needed in `unary` for `nodes` nodes and `factors` observation factors: one
    /// anchor per node and one entry per factor.
    #[must_use]
    pub const fn unary_len(nodes: usize, factors: usize) -> usize {
        nodes.saturating_add(factors)
    }

    /// Bytes of all slices for a route of `nodes` nodes with capacity for `factors`
    /// observation factors and `observations` observations (the module docs' table), with
    /// every slice at its minimum length. Saturates at `usize::MAX`.
    ///
    /// ```
    /// use cable_graph::RouteStorage;
    /// // A 100 km route at 10 m spacing, one factor per node, 20,000 observations.
    /// let (n, f, o) = (10_001, 10_001, 20_000);
    /// let bytes = RouteStorage::bytes_for(n, f, o);
    /// assert_eq!(bytes, 296 * n - 48 + 104 * f + 32 * o); // the module docs' formula
    /// assert!(bytes < 5 << 20); // under 5 MiB
    /// ```
    #[must_use]
    pub const fn bytes_for(nodes: usize, factors: usize, observations: usize) -> usize {
        use core::mem::size_of;
        let per_node = size_of::<NodeSlot>()
            + size_of::<Vector2<f64>>()
            + size_of::<Matrix2<f64>>()
            + size_of::<NodeScratch>();
        Self::node_len(nodes)
            .saturating_mul(per_node)
            .saturating_add(Self::between_len(nodes).saturating_mul(size_of::<Between>()))
            .saturating_add(factors.saturating_mul(size_of::<FactorSlot>()))
            .saturating_add(Self::unary_len(nodes, factors).saturating_mul(size_of::<Unary>()))
            .saturating_add(observations.saturating_mul(size_of::<ObservationSlot>()))
    }

    /// The same slices, borrowed for a shorter time.
    #[inline(always)]
    pub(crate) fn reborrow(&mut self) -> RouteStorage<'_> {
        RouteStorage {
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
            node_capacity: self.node_capacity,
        }
    }

    /// The largest route (in nodes) this storage holds.
    #[must_use]
    pub fn node_capacity(&self) -> usize {
        self.node_capacity
    }

    /// The number of observations (accepted plus one pending run) it holds.
    #[must_use]
    pub fn observation_capacity(&self) -> usize {
        self.observations.len()
    }

    /// The number of observation factors it holds for a route of `nodes` nodes:
    /// `min(factors.len(), unary.len() - nodes)`.
    #[must_use]
    pub fn factor_capacity(&self, nodes: usize) -> usize {
        self.factors
            .len()
            .min(self.unary.len().saturating_sub(nodes))
    }
}

/// Route storage that owns its arrays, for static memory on a microcontroller: `NODES` nodes,
/// `OBS` observations and `2 NODES` observation factors (the route observed twice over).
///
/// `RouteStorage::bytes_for(NODES, 2 NODES, OBS) + 48` bytes (`between` holds `NODES`
/// entries, one unused): `504 NODES + 32 OBS` on a 64-bit host (`480 NODES + 32 OBS` on a
/// 32-bit target), so 100 nodes and 256 observations take about 59 kB (56 kB). Too big to
/// be a casual stack local for large `NODES`; put it in a `static` or a
/// `Box`, or hand it to the map, which then owns it ([`OwnedRouteMap`](super::OwnedRouteMap):
/// map and storage in one value, built in place by `RouteMap::idle` and
/// [`RouteMap::restart`](super::RouteMap::restart)).
///
/// ```
/// use cable_graph::RouteBuffers;
/// let mut buffers = RouteBuffers::<100, 64>::new();
/// let storage = buffers.storage();
/// assert_eq!(storage.node_capacity(), 100);
/// assert_eq!(storage.factor_capacity(100), 200);
/// ```
#[derive(Debug, Clone)]
pub struct RouteBuffers<const NODES: usize, const OBS: usize> {
    nodes: [NodeSlot; NODES],
    estimate: [Vector2<f64>; NODES],
    covariance: [Matrix2<f64>; NODES],
    between: [Between; NODES],
    factors: [[FactorSlot; 2]; NODES],
    unary: [[Unary; 3]; NODES],
    workspace: [NodeScratch; NODES],
    observations: [ObservationSlot; OBS],
}

impl<const NODES: usize, const OBS: usize> RouteBuffers<NODES, OBS> {
    /// Zeroed buffers. `NODES < 2` is rejected at compile time: no route fits.
    #[must_use]
    pub const fn new() -> Self {
        const { assert!(NODES >= 2, "a route has at least two nodes") };
        Self {
            nodes: [NodeSlot::ZERO; NODES],
            estimate: [Vector2::new(0.0, 0.0); NODES],
            covariance: [Matrix2::new(0.0, 0.0, 0.0, 0.0); NODES],
            between: [BETWEEN_ZERO; NODES],
            factors: [[FactorSlot::ZERO; 2]; NODES],
            unary: [[UNARY_ZERO; 3]; NODES],
            workspace: [NodeScratch::ZERO; NODES],
            observations: [ObservationSlot::ZERO; OBS],
        }
    }

    /// A [`RouteStorage`] view of the buffers.
    pub fn storage(&mut self) -> RouteStorage<'_> {
        RouteStorage {
            nodes: &mut self.nodes,
            estimate: &mut self.estimate,
            covariance: &mut self.covariance,
            between: &mut self.between,
            factors: self.factors.as_flattened_mut(),
            unary: self.unary.as_flattened_mut(),
            workspace: &mut self.workspace,
            observations: &mut self.observations,
            bend: &mut [],
            bend_workspace: &mut [],
            node_capacity: NODES,
        }
    }

    /// The arrays as shared slices.
    #[inline(always)]
    pub(crate) fn shared(&self) -> View<'_> {
        View {
            nodes: &self.nodes,
            estimate: &self.estimate,
            covariance: &self.covariance,
            between: &self.between,
            factors: self.factors.as_flattened(),
            unary: self.unary.as_flattened(),
            workspace: &self.workspace,
            observations: &self.observations,
            bend: &[],
            bend_workspace: &[],
        }
    }
}

impl<const NODES: usize, const OBS: usize> Default for RouteBuffers<NODES, OBS> {
    fn default() -> Self {
        Self::new()
    }
}
