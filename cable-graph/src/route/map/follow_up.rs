//! The follow-up survey that keeps the evidence: the graph of the first survey, continued.
//!
//! [`RouteMap::start_follow_up`] is the paper's hand-over: the updated route becomes the
//! follow-up's prior and the observation factors are dropped, so what the first survey
//! confirmed is held afterwards only by the anchors (`sigma_max`, shared over a catenary
//! length) and by the shape factors' copy of the estimate's steps; the follow-up's first run
//! can then drag a confirmed section away. [`RouteMap::continue_follow_up`] keeps the graph
//! as it is instead: the same prior, the same anchors, every accepted observation's factor
//! with the weight and kernel it had, and the estimate as the starting point. The follow-up's
//! runs are added to that graph as the first survey's were, so the two surveys together
//! are one problem whose solution refines, and never silently replaces, what either saw.
//! Nothing is counted twice: the prior is not moved, so the kept factors are the only place
//! the first survey's information lives.
//!
//! # Storage
//!
//! Observations were always kept across surveys (they are the envelope's sources); now their
//! factors are too, so the factor storage must hold both surveys' factors: about one per node
//! that each survey's accepted runs span (a run's observations are interpolated to the nodes
//! between its ends), so `2 n` for two surveys that each observe the whole route, which is
//! what [`RouteBuffers`](crate::RouteBuffers) provides. When it is full, the follow-up's run
//! that does not fit is refused with [`RouteError::CapacityExhausted`] and the map keeps
//! everything it had: the first survey's evidence is never dropped to make room.

use super::{RouteError, RouteMap, RouteStore};

impl<const E: usize, S: RouteStore> RouteMap<'_, E, S> {
    /// Starts a follow-up survey on the graph as it stands (module docs above): the prior,
    /// the anchors and every accepted observation's factor are kept, the estimate is the
    /// starting point, the filter starts afresh (a pending run is dropped) and the whole
    /// chain is solved exactly ([`Self::solve_full`]). The paper's hand-over, which makes the
    /// estimate the prior and drops the factors, is [`Self::start_follow_up`].
    ///
    /// ```
    /// use cable_catenary::{CableParams, Envelope, SigmaLimits};
    /// use cable_frame::CablePoint;
    /// use cable_graph::{RouteBuffers, RouteMap, RouteMapConfig};
    /// let envelope =
    ///     Envelope::<2048>::try_new(CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.1)?;
    /// let prior: Vec<CablePoint> =
    ///     (0..100).map(|i| CablePoint::new(1.2 * i as f64, 7.5)).collect();
    /// let mut buffers = Box::new(RouteBuffers::<100, 64>::new());
    /// let mut map =
    ///     RouteMap::try_new(RouteMapConfig::paper_trial(), envelope, &prior, buffers.storage())?;
    /// for (i, x) in [40.0, 40.9, 41.8].into_iter().enumerate() {
    ///     map.add_observation(CablePoint::new(x, 0.0), 4.5 * i as f64)?;
    /// }
    /// let before = map.lateral_m(41.0).unwrap();
    /// map.continue_follow_up()?;
    /// // The first survey's factors are still in the graph: the route stays where it was seen.
    /// assert!((map.lateral_m(41.0).unwrap() - before).abs() < 1e-6);
    /// assert_eq!((map.accepted_count(), map.current_run()), (3, (0, false)));
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// [`RouteError::TooFewNodes`] for an idle map (nothing changes), [`RouteError::Solver`]
    /// if the solve is refused (not expected; the estimate is then unchanged).
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn continue_follow_up(&mut self) -> Result<(), RouteError> {
        let n = self.grid.n;
        if n < 2 {
            return Err(RouteError::TooFewNodes);
        }
        self.run = None;
        self.evidence = None;
        self.solve_full().map(|_| ())
    }
}
