//! The tracker's mode machine (see the [module docs](super) and the rule table in
//! [`phase`](super::phase)).

use cable_catenary::Envelope;
use cable_detect_tiles::{CableObservation, Detection, SurveyDirection};
use cable_frame::{CableFrame, CablePoint, Pose2, SurveyInterval, wrap_angle_rad};
use cable_graph::{FilterOutcome, RouteError, RouteMap, RouteStorage, RouteStore};

use super::bearing::{fused_bearing_rad, observed_bearing_sigma_rad, route_direction_rad};
use super::config::TrackerConfig;
use super::error::TrackerError;
use super::phase::{Facts, Next, Phase, decide};
use super::route_corridor::RouteCorridor;
use super::search::Context;
use super::types::{Command, Mode, StepInput, StepReport};
use crate::{Ilos, LosOutput, PathSegment, ReturnToRoute, ZigZag};

/// Relative tolerance when checking that the survey interval lies within the route.
const INTERVAL_TOLERANCE: f64 = 1e-9;

/// The cable tracker: one allocation-free object that turns poses and classifier results
/// into guidance commands, and keeps the route map up to date.
///
/// `N` is the tile grid size, `E` the catenary envelope table's capacity, `S` where the
/// route map's arrays live: borrowed slices (the default, `'a` their lifetime) or owned
/// arrays ([`OwnedTracker`](super::OwnedTracker)).
#[derive(Debug)]
pub struct Tracker<'a, const N: usize, const E: usize, S = RouteStorage<'a>> {
    pub(super) config: TrackerConfig,
    pub(super) frame: CableFrame,
    pub(super) interval: SurveyInterval,
    pub(super) direction: SurveyDirection,
    pub(super) route: RouteMap<'a, E, S>,
    pub(super) state: State,
    pub(super) last_time_s: f64,
}

/// The guidance state: the phase, the controllers it drives, and the survey-level facts.
#[derive(Clone, Copy, Debug)]
pub(super) struct State {
    /// The mode and its data; only [`State::transition`] changes the mode.
    pub(super) phase: Phase,
    pub(super) ilos: Ilos,
    pub(super) zigzag: ZigZag,
    pub(super) ret: ReturnToRoute,
    /// The last confirmed observation that steered (the local search's anchor), if still
    /// trusted.
    pub(super) anchor: Option<CablePoint>,
    /// Acquisition legs still to complete in this survey (change 6 of the module docs).
    pub(super) acquisition_left: u32,
}

/// What the route map must do once the step's command is made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum RouteAction {
    /// Nothing.
    Keep,
    /// End the consecutive filter's run (a follow ended).
    EndRun,
    /// The final solve of a survey, then end the run.
    FinalSolve,
}

/// The interval check of [`Tracker::try_new`]: whether `interval` lies within the route's
/// extent `[start_m, end_m]`, up to a relative tolerance.
pub(super) fn interval_within(interval: SurveyInterval, start_m: f64, end_m: f64) -> bool {
    let scale =
        INTERVAL_TOLERANCE * libm::fmax(1.0, libm::fmax(libm::fabs(start_m), libm::fabs(end_m)));
    !(interval.start_m() < start_m - scale || interval.end_m() > end_m + scale)
}

/// The largest distance from the cable frame's origin, along or across, that a step accepts,
/// metres: a hundred thousand kilometres, beyond any route, and far below where the
/// guidance's squared distances overflow.
pub const MAX_RANGE_M: f64 = 1e8;

impl<'a, const N: usize, const E: usize, S: RouteStore> Tracker<'a, N, E, S> {
    /// A tracker for a survey of `interval` (along `x_c`, within the prior's nodes) in
    /// `direction`, over the route map built from `prior` (cable-frame nodes of `frame`,
    /// evenly spaced) in `storage`. It starts in [`Mode::Search`].
    ///
    /// ```
    /// use cable_frame::{CableFrame, CablePoint, Pose2, SurveyInterval};
    /// use cable_graph::RouteBuffers;
    /// use cable_detect_tiles::{Camera, SurveyDirection};
    /// use nalgebra::Point2;
    /// use cable_search::{Mode, StepInput, Tracker, TrackerSettings};
    /// let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0)?;
    /// let frame = CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), 0.0)?;
    /// let prior: Vec<CablePoint> = (0..100).map(|i| CablePoint::new(1.2 * i as f64, 7.5)).collect();
    /// let mut buffers = Box::new(RouteBuffers::<100, 256>::new());
    /// let mut tracker = Tracker::<3, 2048>::try_new(
    ///     TrackerSettings::paper_trial(camera).build()?,
    ///     frame,
    ///     SurveyInterval::try_new(0.0, 118.8)?,
    ///     SurveyDirection::Increasing,
    ///     &prior,
    ///     buffers.storage(),
    /// )?;
    /// let report = tracker.step(&StepInput { time_s: 0.0, pose: Pose2::try_new(0.0, 7.5, 0.0)?, frame: None })?;
    /// assert_eq!(report.command.mode, Mode::Search);
    /// assert!(report.command.heading_rad.is_finite());
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// [`TrackerError::Catenary`] for the envelope, [`TrackerError::Route`] for the route
    /// map (prior, storage, an envelope `sigma_max` that cannot be the default anchor),
    /// [`TrackerError::IntervalOutsideRoute`]. The settings were checked when the
    /// configuration was built ([`TrackerSettings::build`](super::TrackerSettings::build)).
    pub fn try_new(
        config: TrackerConfig,
        frame: CableFrame,
        interval: SurveyInterval,
        direction: SurveyDirection,
        prior: &[CablePoint],
        storage: S,
    ) -> Result<Self, TrackerError> {
        let envelope =
            Envelope::<E>::try_new(config.cable(), config.limits(), config.envelope_step_m())?;
        let route = RouteMap::try_new(config.route(), envelope, prior, storage)?;
        let span = route.interval();
        if !interval_within(interval, span.start_m(), span.end_m()) {
            return Err(TrackerError::IntervalOutsideRoute);
        }
        Ok(Self {
            config,
            frame,
            interval,
            direction,
            route,
            state: State::start(&config),
            last_time_s: f64::NEG_INFINITY,
        })
    }

    /// One control step: the pose now, the time now, and the classifier result that arrived
    /// since the last step (if any). Call it at the control rate. O(1) without a re-solve,
    /// O(n) with one (an accepted observation, or the final solve). Never allocates, never
    /// panics.
    ///
    /// # Errors
    /// [`TrackerError::NonFinite`] for a non-finite time, a pose farther than
    /// [`MAX_RANGE_M`] from the cable frame's origin (where squared distances in the guidance
    /// would overflow; found by fuzzing at 1e130 m), or an observation that overflows in the
    /// cable frame; [`TrackerError::TimeReversed`] for a time before the previous step's. The
    /// tracker is unchanged on error; finite input within range never errors.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn step(&mut self, input: &StepInput<N>) -> Result<StepReport, TrackerError> {
        let position = self.validate(input)?;
        let seen = self.observe(input)?;
        // Validated: nothing below fails.
        let dt_s = self.advance_time(input.time_s);
        let (mut facts, recorded) = self.record(seen, input, position);
        let corridor =
            RouteCorridor::new(&self.route, self.interval.start_m(), self.interval.end_m());
        self.state
            .sense(&corridor, &self.config, &mut facts, position, dt_s);
        let next = decide(&self.state.phase, &facts);
        let action = self.state.transition(next, &facts);
        let context = Context {
            corridor: &corridor,
            envelope: self.route.envelope(),
            accepted: self.route.accepted_count(),
            config: &self.config,
            frame: &self.frame,
            direction: self.direction,
        };
        let command = self.state.command(&context, &input.pose, position, dt_s);
        Ok(self.report(command, seen, recorded, action))
    }

    /// Starts a follow-up survey in the opposite direction from the updated route and
    /// envelope ([`RouteMap::start_follow_up`]), in [`Mode::Search`] from wherever the vehicle
    /// is. Only from [`Mode::Done`].
    ///
    /// # Errors
    /// [`TrackerError::NotDone`] in any other mode (nothing changes),
    /// [`TrackerError::Route`] if the route map cannot recompute its marginals (not expected).
    pub fn start_follow_up(&mut self) -> Result<(), TrackerError> {
        if self.state.phase != Phase::Done {
            return Err(TrackerError::NotDone);
        }
        self.route.start_follow_up()?;
        self.direction = self.direction.reversed();
        // A new survey: the search from scratch, and none of the last survey's facts.
        self.state.transition(Next::Search, &Facts::default());
        self.state.ret.reset();
        self.state.anchor = None;
        self.state.acquisition_left = if self.route.accepted_count() == 0 {
            self.config.acquisition().map_or(0, |a| a.legs)
        } else {
            0
        };
        Ok(())
    }

    /// The current mode.
    #[must_use]
    pub fn mode(&self) -> Mode {
        self.state.phase.mode()
    }

    /// The route map.
    #[must_use]
    pub fn route(&self) -> &RouteMap<'a, E, S> {
        &self.route
    }

    /// The cable frame.
    #[must_use]
    pub fn frame(&self) -> &CableFrame {
        &self.frame
    }

    /// The current survey direction.
    #[must_use]
    pub fn direction(&self) -> SurveyDirection {
        self.direction
    }

    /// The planned survey interval along `x_c`.
    #[must_use]
    pub fn interval(&self) -> SurveyInterval {
        self.interval
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &TrackerConfig {
        &self.config
    }

    /// The segment being followed (Follow) or flown (Search), if any.
    #[must_use]
    pub fn segment(&self) -> Option<PathSegment> {
        self.state.phase.segment()
    }

    /// The vehicle's cable-frame position, once the time and the pose are checked.
    fn validate(&self, input: &StepInput<N>) -> Result<CablePoint, TrackerError> {
        if self.route.is_empty() {
            return Err(TrackerError::NoRoute);
        }
        if !input.time_s.is_finite() {
            return Err(TrackerError::NonFinite);
        }
        if input.time_s < self.last_time_s {
            return Err(TrackerError::TimeReversed);
        }
        let vehicle = self.frame.pose_to_cable(&input.pose);
        let in_range = vehicle.position.along_m.abs() <= MAX_RANGE_M
            && vehicle.position.normal_m.abs() <= MAX_RANGE_M;
        if !(in_range && vehicle.heading_rad.is_finite()) {
            return Err(TrackerError::NonFinite);
        }
        Ok(vehicle.position)
    }

    /// The frame result as a cable-frame observation and its waypoint, if it is
    /// a line. Changes nothing.
    fn observe(
        &self,
        input: &StepInput<N>,
    ) -> Result<Option<(CableObservation, CablePoint)>, TrackerError> {
        let Some(result) = input.frame else {
            return Ok(None);
        };
        let detector = self.config.detector();
        let Detection::Line(body) = detector.detect(&self.config.camera(), &result.tiles) else {
            return Ok(None);
        };
        let observation = body.to_cable(&self.frame, &result.pose_at_image, self.direction);
        if !(observation.position().is_finite() && observation.bearing_rad().is_finite()) {
            return Err(TrackerError::NonFinite);
        }
        // The observed bearing fused with the route's direction (module `bearing`), over the
        // route as it was before this observation.
        let corridor =
            RouteCorridor::new(&self.route, self.interval.start_m(), self.interval.end_m());
        let at = observation.position().along_m;
        let beta = fused_bearing_rad(
            observation.bearing_rad(),
            observed_bearing_sigma_rad(&self.config.camera(), &result.tiles, &body),
            route_direction_rad(&corridor, at, self.direction),
            self.config.route_bearing_sigma_rad(),
        );
        // x_wp = x_obs + L_wp cos(beta), y_wp = y_obs + L_wp sin(beta); L_wp was validated
        // as finite and positive, so only an overflow is refused.
        let waypoint = cable_detect_tiles::waypoint(
            observation.position(),
            beta,
            self.config.waypoint_distance_m(),
        )
        .map_err(|_| TrackerError::NonFinite)?;
        Ok(Some((observation, waypoint)))
    }

    /// The time step since the previous step, s (0 at the first), and the time kept.
    fn advance_time(&mut self, time_s: f64) -> f64 {
        let dt_s = if self.last_time_s.is_finite() {
            time_s - self.last_time_s
        } else {
            0.0
        };
        self.last_time_s = time_s;
        dt_s
    }

    /// The step's facts that come before the corridor: the frame counted for the miss
    /// budget, the observation handed to the route map's consecutive filter (an accepted
    /// run re-solves the map) with its follow segment, and the end of the interval. Done
    /// holds (rule 1): the map is final until a follow-up starts, so nothing is recorded.
    fn record(
        &mut self,
        seen: Option<(CableObservation, CablePoint)>,
        input: &StepInput<N>,
        position: CablePoint,
    ) -> (Facts, Option<Result<FilterOutcome, RouteError>>) {
        let mut facts = Facts::default();
        if self.state.phase == Phase::Done {
            return (facts, None);
        }
        self.state
            .count_frame(seen.is_some(), input.frame.is_some());
        facts.passed_end = self.passed_end(position);
        let Some((observation, waypoint)) = seen else {
            return (facts, None);
        };
        let outcome = self
            .route
            .add_observation(observation.position(), input.time_s);
        facts.detection = PathSegment::try_new(observation.position(), waypoint).ok();
        // Only an observation that continues a run (a second one within d_obs) anchors the
        // local search: isolated false positives, frequent at a fast classifier rate, would
        // otherwise pin the search to where no cable is.
        if self.route.current_run().0 >= 2 {
            facts.confirmed = Some(observation.position());
        }
        (facts, Some(outcome))
    }

    /// What the route map does once the command is made (end the run, or the final solve),
    /// and the step's report.
    fn report(
        &mut self,
        command: Command,
        seen: Option<(CableObservation, CablePoint)>,
        recorded: Option<Result<FilterOutcome, RouteError>>,
        action: RouteAction,
    ) -> StepReport {
        let (filter, mut route_error) = match recorded {
            Some(Ok(outcome)) => (Some(outcome), None),
            Some(Err(e)) => (None, Some(e)),
            None => (None, None),
        };
        let mut route_updated = filter.is_some_and(|o| o.is_accepted());
        match action {
            RouteAction::Keep => {}
            RouteAction::EndRun => self.route.end_run(),
            RouteAction::FinalSolve => {
                // The end of a survey: the exact solve of the whole route, not the window
                // about the latest evidence that each accepted run re-solves.
                match self.route.solve_full() {
                    Ok(_) => route_updated = true,
                    Err(e) => route_error = Some(e),
                }
                self.route.end_run();
            }
        }
        StepReport {
            command,
            observation: seen.map(|(o, _)| o),
            route_updated,
            filter,
            route_error,
        }
    }

    fn passed_end(&self, position: CablePoint) -> bool {
        match self.direction {
            SurveyDirection::Increasing => position.along_m >= self.interval.end_m(),
            SurveyDirection::Decreasing => position.along_m <= self.interval.start_m(),
        }
    }
}

impl State {
    /// Counts a classified frame for the follow's miss budget (change 4).
    fn count_frame(&mut self, line: bool, classified: bool) {
        if let Phase::Follow { misses, .. } = &mut self.phase {
            if line {
                *misses = 0;
            } else if classified {
                *misses = misses.saturating_add(1);
            }
        }
    }

    /// The step's facts that need the corridor: the return-to-route hysteresis and whether
    /// the follow holds (not in Done, nor past the end: rules 1 and 2 come first).
    fn sense<const E: usize, S: RouteStore>(
        &mut self,
        corridor: &RouteCorridor<'_, '_, E, S>,
        config: &TrackerConfig,
        facts: &mut Facts,
        position: CablePoint,
        dt_s: f64,
    ) {
        if self.phase == Phase::Done || facts.passed_end {
            return;
        }
        // Outside the corridor's along range there is no route to return to: no return.
        facts.back = self.ret.update(corridor, position).ok().flatten();
        facts.follow_holds = self.follow_holds(facts.detection, position, dt_s, config);
    }

    /// Whether the follow (a new detection's segment, else the current follow's) holds:
    /// the vehicle has not passed the segment's end and the miss budget is not spent.
    fn follow_holds(
        &self,
        detection: Option<PathSegment>,
        position: CablePoint,
        dt_s: f64,
        config: &TrackerConfig,
    ) -> bool {
        let follow = match (detection, self.phase) {
            (Some(segment), _) => Some((segment, 0)),
            (None, Phase::Follow { segment, misses }) => Some((segment, misses)),
            (None, _) => None,
        };
        // A finite time step: what ILOS needs to steer along the segment.
        follow.is_some_and(|(segment, misses)| {
            dt_s.is_finite()
                && segment.remaining_m(position) >= 0.0
                && misses < config.follow_miss_frames()
        })
    }

    /// The only place the mode changes, and the resets that go with it (rule table of
    /// [`phase`](super::phase)); returns what the route map must do.
    fn transition(&mut self, next: Next, facts: &Facts) -> RouteAction {
        // A follow ends with this step: one under way, or one that this step's detection
        // began and that does not hold.
        let following = facts.detection.is_some() || matches!(self.phase, Phase::Follow { .. });
        if let Next::Return(_) = next {
            // Far beyond where the cable can be: the last observation was not the cable.
            self.anchor = None;
        } else if let Some(anchor) = facts.confirmed {
            self.anchor = Some(anchor);
        }
        let (phase, action) = match next {
            Next::Stay => return RouteAction::Keep,
            Next::Done => (Phase::Done, RouteAction::FinalSolve),
            Next::Return(command) => (Phase::Return { command }, end_run_if(following)),
            Next::Follow(segment) => (Phase::Follow { segment, misses: 0 }, RouteAction::Keep),
            Next::Search => {
                // A search (re)starts from scratch, even from a search that a detection
                // interrupted for no more than this step.
                self.zigzag.reset();
                self.ilos.reset();
                (Phase::SEARCH, end_run_if(following))
            }
        };
        if phase.mode() != self.phase.mode() {
            self.ilos.reset();
        }
        self.phase = phase;
        action
    }

    /// The command of the phase the step ended in.
    fn command<const E: usize, S: RouteStore>(
        &mut self,
        context: &Context<'_, '_, '_, E, S>,
        pose: &Pose2,
        position: CablePoint,
        dt_s: f64,
    ) -> Command {
        match self.phase {
            Phase::Done => hold(pose, position),
            Phase::Return { command } => Command {
                mode: Mode::Return,
                heading_rad: context.frame.heading_to_world_rad(command.heading_rad),
                segment_start: position,
                target: command.target,
                cross_track_m: command.offset_m,
            },
            Phase::Follow { segment, .. } => match self.ilos.steer(&segment, position, dt_s) {
                Ok(out) => steer_command(context.frame, Mode::Follow, &segment, &out),
                // Not reached: the follow holds only for a finite time step.
                Err(_) => direct(context.frame, Mode::Follow, position, segment.end()),
            },
            Phase::Search {
                segment,
                acquisition_leg,
            } => {
                let (command, segment, acquisition_leg) =
                    self.search(context, segment, acquisition_leg, position, dt_s);
                self.phase = Phase::Search {
                    segment,
                    acquisition_leg,
                };
                command
            }
        }
    }
}

fn end_run_if(following: bool) -> RouteAction {
    if following {
        RouteAction::EndRun
    } else {
        RouteAction::Keep
    }
}

/// The command along `segment` from a LOS output.
pub(super) fn steer_command(
    frame: &CableFrame,
    mode: Mode,
    segment: &PathSegment,
    out: &LosOutput,
) -> Command {
    Command {
        mode,
        heading_rad: frame.heading_to_world_rad(out.desired_rad),
        segment_start: segment.start(),
        target: segment.end(),
        cross_track_m: out.cross_track_m,
    }
}

/// Straight at `target` (only if LOS itself could not steer).
pub(super) fn direct(
    frame: &CableFrame,
    mode: Mode,
    position: CablePoint,
    target: CablePoint,
) -> Command {
    let heading = libm::atan2(
        target.normal_m - position.normal_m,
        target.along_m - position.along_m,
    );
    Command {
        mode,
        heading_rad: frame.heading_to_world_rad(heading),
        segment_start: position,
        target,
        cross_track_m: 0.0,
    }
}

/// Done's command: the heading kept, the target the vehicle itself.
fn hold(pose: &Pose2, position: CablePoint) -> Command {
    Command {
        mode: Mode::Done,
        heading_rad: wrap_angle_rad(pose.heading_rad()),
        segment_start: position,
        target: position,
        cross_track_m: 0.0,
    }
}
