//! The layout of the caller's storage: the tracker itself, then the route map's slices.
//!
//! | region | entries | per entry |
//! |---|---|---|
//! | the tracker and its last report | 1 | [`CT_TRACKER_HEADER_SIZE`] |
//! | world route points (scratch while the tracker is built) | `n` | 16 B |
//! | resampled prior (scratch while the tracker is built) | `n` | 16 B |
//! | node slots, estimates, covariances, shape factors, solver scratch | `n` each | |
//! | observation factor sources | `2 n` | 32 B (24 B on a 32-bit target) |
//! | unary factors (one anchor per node, then the observation factors) | `3 n` | 72 B |
//! | observations | `m` | 32 B |
//!
//! Every entry's size is a multiple of [`CT_TRACKER_ALIGN`] and no alignment exceeds it, so
//! the regions follow one another with no padding and the size is exactly
//! `CT_TRACKER_HEADER_SIZE + n CT_TRACKER_NODE_SIZE + m CT_TRACKER_OBSERVATION_SIZE`, which
//! a C compiler can evaluate for a static buffer. The constants are checked against the
//! Rust layout at compile time, on every target.

use core::mem::{align_of, size_of};

use cable_frame::CablePoint;
use cable_graph::{Between, FactorSlot, NodeScratch, NodeSlot, ObservationSlot, Unary};
use cable_search::{StepReport, Tracker};
use nalgebra::{Matrix2, Point2, Vector2};

use crate::types::CT_TILE_GRID_SIZE;

/// Capacity of the catenary envelope table: 2048 steps, 204.8 m at the presets' 0.1 m step
/// (the trial cable reaches `sigma_max` within about 60 m).
pub const CT_ENVELOPE_CAPACITY: usize = 2048;

/// Observation factors per route node (the route observed twice over).
const FACTORS_PER_NODE: usize = 2;

/// What sits at the start of the storage: the tracker and its last step's report.
pub(crate) struct Handle {
    /// The tracker, with the C API's grid size and envelope capacity; its route map's
    /// slices are the storage's regions after this header.
    pub(crate) tracker: Tracker<'static, CT_TILE_GRID_SIZE, CT_ENVELOPE_CAPACITY>,
    pub(crate) last: Option<StepReport>,
    /// The storage's first byte and its length in use, to refuse outputs inside it.
    pub(crate) start: usize,
    pub(crate) len: usize,
}

/// The alignment the storage needs, bytes.
pub const CT_TRACKER_ALIGN: usize = 8;

/// Bytes of the storage's fixed part (the tracker, its envelope table and its last report).
#[cfg(target_pointer_width = "64")]
pub const CT_TRACKER_HEADER_SIZE: usize = 19976;
/// Bytes of the storage's fixed part (the tracker, its envelope table and its last report).
#[cfg(target_pointer_width = "32")]
pub const CT_TRACKER_HEADER_SIZE: usize = 19768;

/// Bytes of storage per route node.
#[cfg(target_pointer_width = "64")]
pub const CT_TRACKER_NODE_SIZE: usize = 536;
/// Bytes of storage per route node.
#[cfg(target_pointer_width = "32")]
pub const CT_TRACKER_NODE_SIZE: usize = 512;

/// Bytes of storage per observation.
pub const CT_TRACKER_OBSERVATION_SIZE: usize = 32;

/// Route nodes of the fixed-capacity storage [`CT_TRACKER_FIXED_STORAGE_SIZE`].
pub const CT_TRACKER_FIXED_NODES: usize = 100;

/// Observations of the fixed-capacity storage [`CT_TRACKER_FIXED_STORAGE_SIZE`].
pub const CT_TRACKER_FIXED_OBSERVATIONS: usize = 256;

/// Bytes of storage for a tracker of [`CT_TRACKER_FIXED_NODES`] route nodes and
/// [`CT_TRACKER_FIXED_OBSERVATIONS`] observations (the paper's 118.8 m trial route at 1.2 m).
pub const CT_TRACKER_FIXED_STORAGE_SIZE: usize = CT_TRACKER_HEADER_SIZE
    + CT_TRACKER_FIXED_NODES * CT_TRACKER_NODE_SIZE
    + CT_TRACKER_FIXED_OBSERVATIONS * CT_TRACKER_OBSERVATION_SIZE;

/// The per-node bytes, region by region.
const NODE_BYTES: usize = size_of::<Point2<f64>>()
    + size_of::<CablePoint>()
    + size_of::<NodeSlot>()
    + size_of::<Vector2<f64>>()
    + size_of::<Matrix2<f64>>()
    + size_of::<Between>()
    + FACTORS_PER_NODE * size_of::<FactorSlot>()
    + (1 + FACTORS_PER_NODE) * size_of::<Unary>()
    + size_of::<NodeScratch>();

const _: () = {
    assert!(CT_TRACKER_HEADER_SIZE == size_of::<Handle>());
    assert!(CT_TRACKER_NODE_SIZE == NODE_BYTES);
    assert!(CT_TRACKER_OBSERVATION_SIZE == size_of::<ObservationSlot>());
    assert!(no_padding::<Handle>());
    assert!(no_padding::<Point2<f64>>());
    assert!(no_padding::<CablePoint>());
    assert!(no_padding::<NodeSlot>());
    assert!(no_padding::<Vector2<f64>>());
    assert!(no_padding::<Matrix2<f64>>());
    assert!(no_padding::<Between>());
    assert!(no_padding::<FactorSlot>());
    assert!(no_padding::<Unary>());
    assert!(no_padding::<NodeScratch>());
    assert!(no_padding::<ObservationSlot>());
};

/// Whether `T` can follow any region without padding and be followed by any region.
const fn no_padding<T>() -> bool {
    align_of::<T>() <= CT_TRACKER_ALIGN && size_of::<T>().is_multiple_of(CT_TRACKER_ALIGN)
}

/// Byte offsets of the regions for `n` nodes and `m` observations, and the total.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Layout {
    pub(crate) n: usize,
    pub(crate) m: usize,
    pub(crate) world: usize,
    pub(crate) prior: usize,
    pub(crate) nodes: usize,
    pub(crate) estimate: usize,
    pub(crate) covariance: usize,
    pub(crate) between: usize,
    pub(crate) factors: usize,
    pub(crate) unary: usize,
    pub(crate) workspace: usize,
    pub(crate) observations: usize,
    /// Observation factor slots.
    pub(crate) factor_count: usize,
    /// Unary factor slots.
    pub(crate) unary_count: usize,
    pub(crate) total: usize,
}

impl Layout {
    /// The layout, or `None` for fewer than two nodes or a size beyond `isize::MAX`.
    pub(crate) fn new(n: usize, m: usize) -> Option<Self> {
        if n < 2 {
            return None;
        }
        let mut at = CT_TRACKER_HEADER_SIZE;
        let mut region = |count: usize, size: usize| -> Option<usize> {
            let start = at;
            at = at.checked_add(count.checked_mul(size)?)?;
            Some(start)
        };
        let world = region(n, size_of::<Point2<f64>>())?;
        let prior = region(n, size_of::<CablePoint>())?;
        let nodes = region(n, size_of::<NodeSlot>())?;
        let estimate = region(n, size_of::<Vector2<f64>>())?;
        let covariance = region(n, size_of::<Matrix2<f64>>())?;
        let between = region(n, size_of::<Between>())?;
        let factor_count = n.checked_mul(FACTORS_PER_NODE)?;
        let unary_count = n.checked_add(factor_count)?;
        let factors = region(factor_count, size_of::<FactorSlot>())?;
        let unary = region(unary_count, size_of::<Unary>())?;
        let workspace = region(n, size_of::<NodeScratch>())?;
        let observations = region(m, size_of::<ObservationSlot>())?;
        let total = at;
        if total > isize::MAX as usize {
            return None;
        }
        Some(Self {
            n,
            m,
            world,
            prior,
            nodes,
            estimate,
            covariance,
            between,
            factors,
            unary,
            workspace,
            observations,
            factor_count,
            unary_count,
            total,
        })
    }
}

/// The bytes of storage a tracker needs for a route of `n_nodes` nodes and up to
/// `n_observations` stored observations (accepted ones plus the pending run): exactly
/// `CT_TRACKER_HEADER_SIZE + n_nodes CT_TRACKER_NODE_SIZE + n_observations
/// CT_TRACKER_OBSERVATION_SIZE`. 0 for fewer than two nodes or a size that overflows.
#[unsafe(no_mangle)]
#[cfg_attr(feature = "no-panic", no_panic::no_panic)]
pub extern "C" fn ct_tracker_storage_size(n_nodes: usize, n_observations: usize) -> usize {
    Layout::new(n_nodes, n_observations).map_or(0, |l| l.total)
}

/// The alignment the storage needs, bytes: [`CT_TRACKER_ALIGN`].
#[unsafe(no_mangle)]
#[cfg_attr(feature = "no-panic", no_panic::no_panic)]
pub extern "C" fn ct_tracker_storage_align() -> usize {
    CT_TRACKER_ALIGN
}
