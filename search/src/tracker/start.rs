//! The short paths from a prior route to a tracker: fit the cable frame (or build the route
//! frame), take the prior's interval, resample, build ([`Tracker::from_prior`],
//! [`Tracker::from_route_prior`]), and the storage a route needs ([`RouteStorageLengths`]).

use cable_detect_tiles::SurveyDirection;
use cable_frame::nalgebra::{Matrix2, Point2, Vector2};
use cable_frame::{CableFrame, CablePoint, RouteFrame, RouteVertex};
use cable_graph::{
    Between, FactorSlot, NodeScratch, NodeSlot, ObservationSlot, RouteStorage, RouteStore, Unary,
};

use super::config::TrackerConfig;
use super::error::TrackerError;
use super::machine::Tracker;

impl<'a, const N: usize, const E: usize, S: RouteStore> Tracker<'a, N, E, CableFrame, S> {
    /// A tracker for a survey of the whole of `prior`, a polyline of world (NED) points in
    /// survey order: the cable frame is fitted to it ([`CableFrame::fit`]), the survey
    /// interval is its extent along the frame ([`CableFrame::prior_interval`]), and it is
    /// resampled into `nodes.len()` evenly spaced route nodes written to `nodes` (scratch:
    /// the route map copies them into `storage`, which must hold that many nodes).
    ///
    /// ```
    /// use cable_detect_tiles::{Camera, SurveyDirection};
    /// use cable_frame::{CablePoint, Pose2};
    /// use cable_graph::RouteBuffers;
    /// use cable_search::nalgebra::Point2;
    /// use cable_search::{Mode, StepInput, Tracker, TrackerSettings};
    /// let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0)?;
    /// let config = TrackerSettings::paper_trial(camera).build()?;
    /// let prior = [Point2::new(0.0, 0.0), Point2::new(60.0, 5.0), Point2::new(120.0, 0.0)];
    /// let mut buffers = Box::new(RouteBuffers::<100, 256>::new());
    /// let mut nodes = [CablePoint::default(); 100];
    /// let mut tracker = Tracker::<3, 2048>::from_prior(
    ///     config, &prior, &mut nodes, SurveyDirection::Increasing, buffers.storage(),
    /// )?;
    /// assert_eq!(tracker.route().len(), 100);
    /// let pose = Pose2::try_new(0.0, 0.0, 0.0)?;
    /// let report = tracker.step(&StepInput::new(0.0, pose, None))?;
    /// assert_eq!(report.command.mode, Mode::Search);
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// [`TrackerError::Frame`] when no frame fits the prior (fewer than two points, a
    /// non-finite one, all one point, or a polyline that doubles back along its axis:
    /// [`DoublesBack`](cable_frame::Error::DoublesBack), a curved route, for which
    /// [`Tracker::from_route_prior`] is the constructor) or `nodes` holds fewer than two;
    /// then those of [`Tracker::try_new`], among them
    /// [`RouteError::StorageTooSmall`](cable_graph::RouteError::StorageTooSmall) when
    /// `storage` holds fewer than `nodes.len()` nodes.
    pub fn from_prior(
        config: TrackerConfig,
        prior: &[Point2<f64>],
        nodes: &mut [CablePoint],
        direction: SurveyDirection,
        storage: S,
    ) -> Result<Self, TrackerError> {
        let frame = CableFrame::fit(prior)?;
        let interval = frame.prior_interval(prior)?;
        let count = nodes.len();
        let nodes = frame.resample_into(prior, interval, count, nodes)?;
        Self::try_new(config, frame, interval, direction, nodes, storage)
    }
}

impl<'a, const N: usize, const E: usize> Tracker<'a, N, E, RouteFrame<'a>> {
    /// A tracker for a survey of the whole of a curved `prior`, a polyline of world (NED)
    /// alter-course points in survey order, in its route frame (KP, DCC): the frame is built
    /// into `vertices` ([`RouteFrame::build`]), the survey interval is `[0, route length]`
    /// ([`RouteFrame::prior_interval`]), and the route is resampled into `nodes.len()` nodes
    /// evenly spaced in KP ([`RouteFrame::resample_into`]), written to `nodes` (scratch: the
    /// route map copies them into `storage`, which must hold that many nodes).
    ///
    /// `vertices` needs one [`RouteVertex`] per distinct prior point
    /// (`size_of::<RouteVertex>()` = 72 bytes each on 64-bit and 32-bit targets alike: nine
    /// `f64`); the tracker borrows it for as long as `storage`.
    ///
    /// ```
    /// use cable_detect_tiles::{Camera, SurveyDirection};
    /// use cable_frame::{CablePoint, Pose2, RouteVertex};
    /// use cable_graph::RouteBuffers;
    /// use cable_search::nalgebra::Point2;
    /// use cable_search::{Mode, StepInput, Tracker, TrackerSettings};
    /// let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0)?;
    /// let config = TrackerSettings::paper_trial(camera).build()?;
    /// // An L-shaped route: north 60 m, then east 60 m.
    /// let prior = [Point2::new(0.0, 0.0), Point2::new(60.0, 0.0), Point2::new(60.0, 60.0)];
    /// let mut vertices = [RouteVertex::default(); 3];
    /// let mut buffers = Box::new(RouteBuffers::<101, 256>::new());
    /// let mut nodes = [CablePoint::default(); 101];
    /// let mut tracker = Tracker::<3, 2048, _>::from_route_prior(
    ///     config, &prior, &mut vertices, &mut nodes, SurveyDirection::Increasing,
    ///     buffers.storage(),
    /// )?;
    /// assert_eq!(tracker.interval().end_m(), 120.0);
    /// // On the second leg, 30 m past the alter course: KP 90, on the route.
    /// let pose = Pose2::try_new(60.0, 30.0, core::f64::consts::FRAC_PI_2)?;
    /// let report = tracker.step(&StepInput::new(0.0, pose, None))?;
    /// assert_eq!(report.command.mode, Mode::Search);
    /// let start = report.command.segment_start;
    /// assert!((start.along_m - 90.0).abs() < 1e-9 && start.normal_m.abs() < 1e-9);
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// [`TrackerError::Frame`] when the route frame cannot be built (fewer than two
    /// distinct points, a non-finite one, an alter course beyond
    /// [`RouteFrame::MAX_TURN_RAD`], or `vertices` shorter than the distinct points:
    /// [`CapacityExceeded`](cable_frame::Error::CapacityExceeded)) or `nodes` holds fewer
    /// than two; then those of [`Tracker::try_new`]. `vertices` is untouched when the frame
    /// fails.
    pub fn from_route_prior(
        config: TrackerConfig,
        prior: &[Point2<f64>],
        vertices: &'a mut [RouteVertex],
        nodes: &mut [CablePoint],
        direction: SurveyDirection,
        storage: RouteStorage<'a>,
    ) -> Result<Self, TrackerError> {
        let frame = RouteFrame::build(prior, vertices)?;
        let interval = frame.prior_interval()?;
        let count = nodes.len();
        let nodes = frame.resample_into(interval, count, nodes)?;
        Self::try_new(config, frame, interval, direction, nodes, storage)
    }
}

/// The length of each slice of a [`RouteStorage`] (the fields of
/// [`RouteSlices`](cable_graph::RouteSlices)) for a route of `nodes` nodes with room for
/// `observation_factors` observation factors and `observations` observations, and the bytes
/// they take: [`RouteStorage::node_len`], [`RouteStorage::between_len`] and
/// [`RouteStorage::unary_len`] gathered in one value. For a host, where each slice is a
/// `Vec`; on a microcontroller [`RouteBuffers`](cable_graph::RouteBuffers) holds them in one
/// `static`.
///
/// ```
/// use cable_graph::route::{BETWEEN_ZERO, UNARY_ZERO};
/// use cable_graph::{FactorSlot, NodeScratch, NodeSlot, ObservationSlot, RouteSlices, RouteStorage};
/// use cable_search::RouteStorageLengths;
/// use cable_search::nalgebra::{Matrix2, Vector2};
/// const LENGTHS: RouteStorageLengths = RouteStorageLengths::for_route(100_000, 10_000);
/// let mut nodes = vec![NodeSlot::ZERO; LENGTHS.nodes];
/// let mut estimate = vec![Vector2::zeros(); LENGTHS.estimate];
/// let mut covariance = vec![Matrix2::zeros(); LENGTHS.covariance];
/// let mut between = vec![BETWEEN_ZERO; LENGTHS.between];
/// let mut factors = vec![FactorSlot::ZERO; LENGTHS.factors];
/// let mut unary = vec![UNARY_ZERO; LENGTHS.unary];
/// let mut workspace = vec![NodeScratch::ZERO; LENGTHS.workspace];
/// let mut observations = vec![ObservationSlot::ZERO; LENGTHS.observations];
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
/// assert_eq!(storage.node_capacity(), 100_000);
/// assert_eq!(storage.factor_capacity(100_000), 200_000);
/// assert_eq!(LENGTHS.bytes(), RouteStorage::bytes_for(100_000, 200_000, 10_000));
/// # Ok::<(), cable_graph::RouteError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct RouteStorageLengths {
    /// `nodes`: one per node.
    pub nodes: usize,
    /// `estimate`: one per node.
    pub estimate: usize,
    /// `covariance`: one per node.
    pub covariance: usize,
    /// `between`: one per segment, one fewer than the nodes.
    pub between: usize,
    /// `factors`: one per observation factor.
    pub factors: usize,
    /// `unary`: one anchor per node and one per observation factor.
    pub unary: usize,
    /// `workspace`: one per node.
    pub workspace: usize,
    /// `observations`: accepted observations and the pending run.
    pub observations: usize,
}

impl RouteStorageLengths {
    /// The slices for `nodes` nodes, `observation_factors` observation factors and
    /// `observations` observations (saturating at `usize::MAX`).
    #[must_use]
    pub const fn new(nodes: usize, observation_factors: usize, observations: usize) -> Self {
        let per_node = RouteStorage::node_len(nodes);
        Self {
            nodes: per_node,
            estimate: per_node,
            covariance: per_node,
            between: RouteStorage::between_len(nodes),
            factors: observation_factors,
            unary: RouteStorage::unary_len(nodes, observation_factors),
            workspace: per_node,
            observations,
        }
    }

    /// The slices for a route of `nodes` nodes observed twice over (`2 nodes` observation
    /// factors: an initial survey and a follow-up, as [`RouteBuffers`](cable_graph::RouteBuffers)
    /// holds) with `observations` observations.
    #[must_use]
    pub const fn for_route(nodes: usize, observations: usize) -> Self {
        Self::new(nodes, nodes.saturating_mul(2), observations)
    }

    /// The bytes the slices take (saturating at `usize::MAX`): for lengths from
    /// [`Self::new`], [`RouteStorage::bytes_for`] of the same counts.
    #[must_use]
    pub const fn bytes(&self) -> usize {
        use core::mem::size_of;
        self.nodes
            .saturating_mul(size_of::<NodeSlot>())
            .saturating_add(self.estimate.saturating_mul(size_of::<Vector2<f64>>()))
            .saturating_add(self.covariance.saturating_mul(size_of::<Matrix2<f64>>()))
            .saturating_add(self.between.saturating_mul(size_of::<Between>()))
            .saturating_add(self.factors.saturating_mul(size_of::<FactorSlot>()))
            .saturating_add(self.unary.saturating_mul(size_of::<Unary>()))
            .saturating_add(self.workspace.saturating_mul(size_of::<NodeScratch>()))
            .saturating_add(
                self.observations
                    .saturating_mul(size_of::<ObservationSlot>()),
            )
    }
}
