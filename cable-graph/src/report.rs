//! What a solve did and why it stopped.

/// Which convergence test was met.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum Criterion {
    /// `max |∂F/∂x| < gradient_tolerance` at the final estimate.
    Gradient,
    /// The largest component of the last step was below `step_tolerance_m`.
    Step,
}

/// Why a solve stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum Termination {
    /// Converged by the given test.
    Converged(Criterion),
    /// `max_iterations` linear solves were done without convergence. The nodes hold the best
    /// accepted estimate.
    IterationLimit,
    /// The damped Hessian was not positive definite (Gauss-Newton on a chain with no unary
    /// factor, say), a step or cost was not finite, or Levenberg-Marquardt's damping reached
    /// its limit without an acceptable step. The nodes hold the best accepted estimate, which is
    /// the initial one if no step was accepted.
    NumericalFailure,
}

impl Termination {
    /// Whether the solve converged.
    pub fn is_converged(&self) -> bool {
        matches!(self, Termination::Converged(_))
    }
}

/// The outcome of a solve.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Report {
    /// Linear solves (factorisation + substitution) done, accepted or not. A linear problem
    /// reports 1: one Gauss-Newton step is exact, and the gradient test at the new point
    /// confirms it.
    pub iterations: u32,
    /// `F(x)` at the initial estimate.
    pub initial_cost: f64,
    /// `F(x)` at the returned estimate; never above `initial_cost` with Levenberg-Marquardt.
    pub final_cost: f64,
    /// `max |∂F/∂x|` over all node components at the returned estimate.
    pub max_gradient: f64,
    /// The Levenberg-Marquardt damping `λ` at the end (0 when no step was ever rejected).
    pub lambda: f64,
    /// Why the solve stopped.
    pub termination: Termination,
}
