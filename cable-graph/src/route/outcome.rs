//! What the route map reports: filter outcomes, solve reports and node views.

use cable_frame::CablePoint;

use crate::Report;

/// What the consecutive-observation filter did with an observation.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum FilterOutcome {
    /// The observation continues a run that is still shorter than `N_obs`: stored, not yet
    /// used by the map.
    Pending {
        /// Observations in the run so far (at least 2).
        run_len: usize,
    },
    /// The run is accepted (it just reached `N_obs`, or it already had): all its
    /// observations are associated with nodes and the map was re-solved.
    Accepted {
        /// Observations in the run so far.
        run_len: usize,
        /// The re-solve.
        report: SolveReport,
    },
    /// The observation starts a new run (the first one, or one more than `d_obs` from the
    /// previous observation, or the first after [`RouteMap::end_run`](super::RouteMap::end_run)).
    /// A pending run it breaks is dropped: an isolated detection never reaches the map.
    NewRun,
}

impl FilterOutcome {
    /// Whether the map was re-solved.
    #[must_use]
    pub fn is_accepted(&self) -> bool {
        matches!(self, Self::Accepted { .. })
    }
}

/// The outcome of a route solve.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SolveReport {
    /// The solver layer's report (iterations, costs, termination).
    pub solver: Report,
    /// Observation factors in the problem.
    pub observation_factors: usize,
    /// Accepted observations (envelope sources) at the time of the solve.
    pub accepted_observations: usize,
    /// Whether the marginal covariances could be computed (always, for a well-posed map; if
    /// not, [`RouteNode::marginal_std_m`] is infinite). Always `false` without the
    /// `marginals` feature, which computes them.
    pub marginals: bool,
    /// First node of the window that was solved (0 for the full solve).
    pub window_start: usize,
    /// Nodes in the window (the route's `n` for the full solve).
    pub window_len: usize,
}

/// One node of the route map.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct RouteNode {
    /// The prior node (for a follow-up survey: the previous survey's estimate).
    pub prior: CablePoint,
    /// The current estimate.
    pub estimate: CablePoint,
    /// The envelope at the node: `sigma(d)` of its along-distance to the nearest accepted
    /// observation, `sigma_max` without one, m.
    pub sigma_m: f64,
    /// Lateral (`y_c`) marginal standard deviation of the estimate, `sqrt((H^-1)_kk,yy)`, m;
    /// infinite when it could not be computed, and always without the `marginals` feature.
    pub marginal_std_m: f64,
}
