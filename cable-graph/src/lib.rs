#![doc = include_str!("../README.md")]
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

//! # Modules
//!
//! * [`factors`]: the plain-data factor types and their residual conventions.
//! * [`kernel`]: robust kernels on the whitened residual norm.
//! * [`problem`]: the validated problem, its cost and its normal equations.
//! * [`block_tridiagonal`]: the O(n) block LDLᵀ recursion and the marginal covariances.
//! * [`block_pentadiagonal`]: the same for problems with bend (curvature) factors, whose
//!   normal equations are block pentadiagonal.
//! * [`sweep`]: the two fused passes of one iteration (linearise + eliminate, back-substitute +
//!   evaluate).
//! * [`solver`]: the Gauss-Newton / Levenberg-Marquardt loop and its settings.
//! * [`report`]: what a solve did and why it stopped.
//! * [`workspace`]: caller-provided storage.
//! * [`route`]: layer 2, the cable route map (filter, association, envelope, queries).
//! * [`bench_problem`]: the standard benchmark chain.
//! * [`error`]: the crate's error type.

mod algebra;
pub mod bench_problem;
pub mod block_pentadiagonal;
pub mod block_tridiagonal;
pub mod error;
pub mod factors;
pub mod kernel;
pub mod problem;
pub mod report;
pub mod route;
#[cfg(feature = "serde")]
mod serde_impls;
pub mod solver;
pub mod sweep;
pub mod workspace;

/// The `nalgebra` that this crate's API is written in (factors and estimates as
/// [`Vector2`](nalgebra::Vector2) and [`Matrix2`](nalgebra::Matrix2)), re-exported so that a
/// caller builds factors and storage without pinning the same version by hand.
pub use nalgebra;

pub use block_tridiagonal::marginal_covariances;
pub use error::{Error, Input};
pub use factors::{Bend, Between, Unary};
pub use kernel::{Kernel, RobustHessian};
pub use problem::ChainProblem;
pub use report::{Criterion, Report, Termination};
pub use route::{
    AnchorCorrelation, FactorSlot, FilterOutcome, NodeSlot, ObservationSlot, OwnedRouteMap,
    RouteBuffers, RouteError, RouteMap, RouteMapConfig, RouteNode, RouteSlices, RouteStorage,
    RouteStore, SolveReport,
};
pub use solver::{Method, Solver, SolverConfig};
pub use workspace::{BendScratch, FixedWorkspace, NodeScratch, Workspace};
