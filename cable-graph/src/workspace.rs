//! Caller-provided working storage.
//!
//! The solver needs a few numbers per node (the step and the elimination results; the
//! current estimate is the caller's node slice itself, and the Hessian blocks and gradients
//! are formed on the fly and never stored). They live in one slice of
//! [`NodeScratch`] that the caller owns, so that the library never allocates and never puts an
//! O(n) array on the stack:
//!
//! * on a host, `vec![NodeScratch::ZERO; n]` (or a `Box<[_]>`) for 100,000 nodes;
//! * on a microcontroller, a `static` array or a [`FixedWorkspace`] with const capacity.
//!
//! One array of structs rather than several parallel slices: each pass of the solver touches
//! all the fields of a node together, so this keeps them in one or two cache lines, and the
//! caller has a single length to get right.
//!
//! A problem with bend factors ([`ChainProblem::is_bent`](crate::ChainProblem::is_bent)) needs
//! a second gain per node (its elimination couples each node to the next two): one
//! [`BendScratch`] per node as well, 32 bytes, given with [`Workspace::with_bend`]. Problems
//! without bend factors never touch it, so [`NodeScratch`] keeps its size.

use nalgebra::{Matrix2, Vector2};

/// Per-node working storage for the solver. Opaque: its contents between calls mean nothing
/// to the caller. 64 bytes per node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeScratch {
    /// The estimate before the last back substitution moved it (to undo a rejected step);
    /// part of `Dᵢ⁻¹` during a marginal computation.
    pub(crate) dx: Vector2<f64>,
    /// `Gᵢ = Dᵢ⁻¹ Ωᵢ` from the forward elimination (all of it, or its first column for a
    /// diagonal block), then the unary terms parked for the next elimination.
    pub(crate) gain: Matrix2<f64>,
    /// `uᵢ = Dᵢ⁻¹ yᵢ` from the forward elimination, then the parked unary gradient.
    pub(crate) u: Vector2<f64>,
}

impl NodeScratch {
    /// An all-zero entry, for initialising arrays (`[NodeScratch::ZERO; N]`, including in
    /// `static`s).
    pub const ZERO: NodeScratch = NodeScratch {
        dx: Vector2::new(0.0, 0.0),
        gain: Matrix2::new(0.0, 0.0, 0.0, 0.0),
        u: Vector2::new(0.0, 0.0),
    };
}

impl Default for NodeScratch {
    fn default() -> Self {
        NodeScratch::ZERO
    }
}

/// Per-node working storage that only problems with bend factors use (module docs): the gain
/// `Eᵢ` of the node two along ([`block_pentadiagonal`](crate::block_pentadiagonal)). Opaque;
/// 32 bytes per node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BendScratch {
    /// `Eᵢ = Dᵢ⁻¹ C̃ᵢ` (all of it, or its diagonal in the first column for diagonal blocks).
    pub(crate) gain: Matrix2<f64>,
}

impl BendScratch {
    /// An all-zero entry, for initialising arrays.
    pub const ZERO: BendScratch = BendScratch {
        gain: Matrix2::new(0.0, 0.0, 0.0, 0.0),
    };
}

impl Default for BendScratch {
    fn default() -> Self {
        BendScratch::ZERO
    }
}

/// A view of caller-provided working storage: one [`NodeScratch`] per node, at least.
///
/// ```
/// use cable_graph::{NodeScratch, Workspace};
/// let mut storage = vec![NodeScratch::ZERO; 1000];
/// let workspace = Workspace::new(&mut storage);
/// assert_eq!(workspace.capacity(), 1000);
/// ```
#[derive(Debug)]
pub struct Workspace<'a> {
    storage: &'a mut [NodeScratch],
    bend: &'a mut [BendScratch],
}

impl<'a> Workspace<'a> {
    /// Wrap caller storage. Any length is accepted here; a solve checks that it holds at least
    /// one entry per node and returns [`Error::StorageTooSmall`](crate::Error) otherwise.
    /// It has no bend storage: a solve of a problem with bend factors returns
    /// [`Error::StorageTooSmall`](crate::Error) (use [`Self::with_bend`]).
    pub fn new(storage: &'a mut [NodeScratch]) -> Self {
        Workspace {
            storage,
            bend: &mut [],
        }
    }

    /// Wrap caller storage for problems with bend factors as well: `bend` needs one entry per
    /// node too (a solve checks both lengths).
    ///
    /// ```
    /// use cable_graph::{BendScratch, NodeScratch, Workspace};
    /// let mut storage = vec![NodeScratch::ZERO; 1000];
    /// let mut bend = vec![BendScratch::ZERO; 1000];
    /// let workspace = Workspace::with_bend(&mut storage, &mut bend);
    /// assert_eq!(workspace.capacity(), 1000);
    /// assert_eq!(workspace.bend_capacity(), 1000);
    /// ```
    pub fn with_bend(storage: &'a mut [NodeScratch], bend: &'a mut [BendScratch]) -> Self {
        Workspace { storage, bend }
    }

    /// The largest bent chain (in nodes) the bend storage can solve (0 from [`Self::new`]).
    pub fn bend_capacity(&self) -> usize {
        self.bend.len()
    }

    /// The largest chain (in nodes) this workspace can solve.
    pub fn capacity(&self) -> usize {
        self.storage.len()
    }

    /// The first `n` entries, or the size error.
    pub(crate) fn nodes_mut(&mut self, n: usize) -> Result<&mut [NodeScratch], crate::Error> {
        let provided = self.storage.len();
        self.storage
            .get_mut(..n)
            .ok_or(crate::Error::StorageTooSmall {
                required: n,
                provided,
            })
    }

    /// The first `n` entries of both storages, or the size error (of the node storage first).
    pub(crate) fn bent_mut(
        &mut self,
        n: usize,
    ) -> Result<(&mut [NodeScratch], &mut [BendScratch]), crate::Error> {
        let provided = self.bend.len();
        let provided_nodes = self.storage.len();
        let nodes = self
            .storage
            .get_mut(..n)
            .ok_or(crate::Error::StorageTooSmall {
                required: n,
                provided: provided_nodes,
            })?;
        let bend = self
            .bend
            .get_mut(..n)
            .ok_or(crate::Error::StorageTooSmall {
                required: n,
                provided,
            })?;
        Ok((nodes, bend))
    }
}

/// Working storage with a compile-time capacity of `N` nodes, holding its own array: for a
/// microcontroller (100 nodes take 6.4 kB) or for small chains on a host. Place it in a
/// `static` or inside a larger state struct; it is too big to be a casual stack local for large
/// `N`.
///
/// ```
/// use cable_graph::FixedWorkspace;
/// let mut fixed = FixedWorkspace::<100>::new();
/// assert_eq!(fixed.workspace().capacity(), 100);
/// ```
#[derive(Debug, Clone)]
pub struct FixedWorkspace<const N: usize> {
    storage: [NodeScratch; N],
}

impl<const N: usize> FixedWorkspace<N> {
    /// Zeroed storage for `N` nodes. `N < 2` is rejected at compile time: no chain fits.
    pub const fn new() -> Self {
        const { assert!(N >= 2, "a chain has at least two nodes") };
        FixedWorkspace {
            storage: [NodeScratch::ZERO; N],
        }
    }

    /// A [`Workspace`] view of the storage.
    pub fn workspace(&mut self) -> Workspace<'_> {
        Workspace::new(&mut self.storage)
    }
}

impl<const N: usize> Default for FixedWorkspace<N> {
    fn default() -> Self {
        Self::new()
    }
}
