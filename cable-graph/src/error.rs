//! The crate's one error type.
//!
//! Every error is detected before the solver writes to anything the caller owns: a call that
//! returns `Err` has left the caller's node estimates exactly as they were. Variants carry the
//! index of the offending item so that a caller with 100,000 factors can find it.

use core::fmt;

/// Which kind of input an [`Error`] refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum Input {
    /// A node estimate (the `nodes` slice given to a solve).
    Node,
    /// A [`Between`](crate::Between) factor (index into the between slice).
    Between,
    /// A [`Unary`](crate::Unary) factor (index into the unary slice).
    Unary,
    /// A [`Bend`](crate::Bend) factor (index into the bend slice).
    Bend,
    /// An output slice, such as the marginal covariances.
    Output,
    /// A field of [`SolverConfig`](crate::SolverConfig).
    Config,
}

impl fmt::Display for Input {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Input::Node => "node",
            Input::Between => "between factor",
            Input::Unary => "unary factor",
            Input::Bend => "bend factor",
            Input::Output => "output",
            Input::Config => "solver configuration",
        })
    }
}

/// Everything that can go wrong in `cable-graph`.
///
/// Small and `Copy`, so that firmware can store or forward it freely.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum Error {
    /// A chain needs at least two nodes (one between factor).
    TooFewNodes {
        /// The number of nodes given.
        nodes: usize,
    },
    /// A NaN or infinity in an input.
    NonFinite {
        /// The kind of input.
        input: Input,
        /// Its index in its slice (0 for a configuration field).
        index: usize,
    },
    /// An information matrix that is not symmetric positive definite (zero, negative, indefinite
    /// or asymmetric).
    NotPositiveDefinite {
        /// The kind of factor.
        input: Input,
        /// Its index in its slice.
        index: usize,
    },
    /// A robust kernel whose scale `c` is not finite and strictly positive.
    InvalidKernelScale {
        /// The index of the unary factor.
        index: usize,
    },
    /// A slice whose length does not match the chain.
    LengthMismatch {
        /// The slice in question.
        input: Input,
        /// The length the chain requires.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// The caller-provided workspace holds fewer entries than the chain has nodes.
    StorageTooSmall {
        /// Entries needed (one per node).
        required: usize,
        /// Entries provided.
        provided: usize,
    },
    /// A unary factor refers to a node that does not exist.
    NodeOutOfRange {
        /// The index of the unary factor.
        factor: usize,
        /// The node it names.
        node: usize,
        /// The number of nodes in the chain.
        nodes: usize,
    },
    /// A solver setting outside its valid range (for example zero iterations or a negative
    /// tolerance).
    InvalidConfig,
    /// The Hessian is not positive definite at the given estimate, so it has no inverse
    /// (a chain with no unary factor at all, for example). Only the marginal computation
    /// reports this as an error; a solve reports it in its [`Report`](crate::Report).
    SingularHessian,
    /// [`Solver::solve_decoupled`](crate::Solver::solve_decoupled) given a problem whose
    /// information matrices are not all diagonal, or whose unary factors are not sorted by
    /// node: it needs the general path, [`Solver::solve`](crate::Solver::solve).
    NotDecoupled,
    /// A bent problem ([`ChainProblem::try_new_bent`](crate::ChainProblem::try_new_bent) with
    /// bend factors) whose unary factors are not sorted by node: its elimination meets each
    /// node's unary factors in order, and has no scatter passes for unsorted ones.
    UnsortedUnary {
        /// The first unary factor whose node is below its predecessor's.
        index: usize,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Error::TooFewNodes { nodes } => {
                write!(f, "a chain needs at least 2 nodes, got {nodes}")
            }
            Error::NonFinite { input, index } => {
                write!(f, "{input} {index} contains NaN or infinity")
            }
            Error::NotPositiveDefinite { input, index } => write!(
                f,
                "{input} {index} has an information matrix that is not symmetric positive definite"
            ),
            Error::InvalidKernelScale { index } => write!(
                f,
                "unary factor {index} has a robust kernel scale that is not finite and positive"
            ),
            Error::LengthMismatch {
                input,
                expected,
                found,
            } => write!(f, "{input} slice has length {found}, expected {expected}"),
            Error::StorageTooSmall { required, provided } => write!(
                f,
                "workspace too small: {required} node entries required, {provided} provided"
            ),
            Error::NodeOutOfRange {
                factor,
                node,
                nodes,
            } => write!(
                f,
                "unary factor {factor} refers to node {node}, but the chain has {nodes} nodes"
            ),
            Error::InvalidConfig => f.write_str("solver configuration out of range"),
            Error::NotDecoupled => f.write_str(
                "the problem is not diagonal with sorted unary factors: solve it with the general path",
            ),
            Error::UnsortedUnary { index } => write!(
                f,
                "unary factor {index} is out of node order: a problem with bend factors needs them sorted"
            ),
            Error::SingularHessian => f.write_str("the Hessian is not positive definite"),
        }
    }
}

impl core::error::Error for Error {}
