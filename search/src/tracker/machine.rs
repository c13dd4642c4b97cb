//! The tracker's mode machine (see the [module docs](super) and the rule table in
//! [`phase`](super::phase)).

use cable_catenary::Envelope;
use cable_detect_tiles::{CableObservation, Detection, SurveyDirection};
use cable_frame::nalgebra::Point2;
use cable_frame::{
    BodyOffset, CableFrame, CablePoint, KpHint, Pose2, SurveyInterval, TrackFrame, TrackPose,
    wrap_angle_rad,
};
use cable_graph::{FilterOutcome, RouteError, RouteMap, RouteStorage, RouteStore};

use super::bearing::{fused_bearing_rad, observed_bearing_sigma_rad, route_direction_rad};
use super::config::TrackerConfig;
use super::error::TrackerError;
use super::evidence::EvidenceSpan;
use super::frame_guard::{FrameCounts, FrameGuard};
use super::nav_covariance;
use super::nav_guard::{Fix, NavGuard, PoseCheck};
use super::phase::{Facts, Next, Phase, decide};
use super::route_corridor::RouteCorridor;
use super::search::Context;
use super::speed::SpeedRequest;
use super::types::{Command, FrameResult, Mode, StepInput, StepReport};
use crate::{Corridor, Ilos, LosOutput, PathSegment, ReturnToRoute, ZigZag};

/// Relative tolerance when checking that the survey interval lies within the route.
const INTERVAL_TOLERANCE: f64 = 1e-9;

/// The cable tracker: one allocation-free object that turns poses and classifier results
/// into guidance commands, and keeps the route map up to date.
///
/// `N` is the tile grid size, `E` the catenary envelope table's capacity, `F` the frame
/// the tracker works in: a straight [`CableFrame`] (the default) or a
/// [`RouteFrame`](cable_frame::RouteFrame) along a curved prior (see the
/// [module docs](super) for which to use), `S` where the route map's arrays live: borrowed
/// slices (the default, `'a` their lifetime) or owned arrays
/// ([`OwnedTracker`](super::OwnedTracker)).
#[derive(Debug)]
pub struct Tracker<
    'a,
    const N: usize,
    const E: usize,
    F: TrackFrame = CableFrame,
    S = RouteStorage<'a>,
> {
    pub(super) config: TrackerConfig,
    pub(super) frame: F,
    pub(super) interval: SurveyInterval,
    pub(super) direction: SurveyDirection,
    pub(super) route: RouteMap<'a, E, S>,
    pub(super) state: State,
    pub(super) last_time_s: f64,
    /// The last step's vehicle position, in the frame and in the world: the centre of the
    /// next step's [`KpHint`] (nothing for a straight frame, which needs no hint).
    pub(super) last_fix: F::Fix,
    /// The pose check against the speed bound and the distance past the end (module
    /// `nav_guard`).
    pub(super) nav: NavGuard,
    /// The last command made, which a held step repeats.
    pub(super) last_command: Option<Command>,
    /// The pose history that frames are checked against, and the frames ignored (module
    /// `frame_guard`).
    pub(super) frames: FrameGuard,
    /// When the last classifier result that was used arrived, s (for the speed request).
    pub(super) last_frame_time_s: f64,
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
    /// The along-route extent of the accepted observations, both surveys (change 12).
    pub(super) evidence: EvidenceSpan,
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

/// The checks of a configuration against the tracker's const parameters, made before
/// anything is built or written ([`Tracker::try_new`] and [`Tracker::restart`]): the
/// detector is configured for the grid `N`, and a table of `E` envelope nodes holds the
/// profile until it reaches `sigma_max` or ends (a table cut short by `E` would jump to
/// `sigma_max` at its end; a profile that ends, at the breaking load or a right angle, is
/// complete as it is). Time: at most `E` RK4 steps; no table is built.
pub(super) fn check_construction<const N: usize, const E: usize>(
    config: &TrackerConfig,
) -> Result<(), TrackerError> {
    let configured = config.settings().detector_grid;
    if configured != N {
        return Err(TrackerError::DetectorGridMismatch {
            configured,
            grid: N,
        });
    }
    if !Envelope::<E>::table_holds(config.cable(), config.limits(), config.envelope_step_m())? {
        return Err(TrackerError::EnvelopeTableTooSmall);
    }
    Ok(())
}

/// The largest distance from the cable frame's origin, along or across, that a step accepts,
/// metres: a hundred thousand kilometres, beyond any route, and far below where the
/// guidance's squared distances overflow.
pub const MAX_RANGE_M: f64 = 1e8;

impl<'a, const N: usize, const E: usize, F: TrackFrame, S: RouteStore> Tracker<'a, N, E, F, S> {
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
    /// let report = tracker.step(&StepInput::new(0.0, Pose2::try_new(0.0, 7.5, 0.0)?, None))?;
    /// assert_eq!(report.command.mode, Mode::Search);
    /// assert!(report.command.heading_rad.is_finite());
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// [`TrackerError::Catenary`] for the envelope, [`TrackerError::Route`] for the route
    /// map (prior, storage, an envelope `sigma_max` that cannot be the default anchor),
    /// [`TrackerError::IntervalOutsideRoute`]; for the const parameters,
    /// [`TrackerError::DetectorGridMismatch`] when the settings' detector was made for
    /// another grid than `N` and [`TrackerError::EnvelopeTableTooSmall`] when `E` entries at
    /// the envelope step end before the envelope reaches `sigma_max`. The settings were
    /// checked when the configuration was built
    /// ([`TrackerSettings::build`](super::TrackerSettings::build)).
    pub fn try_new(
        config: TrackerConfig,
        frame: F,
        interval: SurveyInterval,
        direction: SurveyDirection,
        prior: &[CablePoint],
        storage: S,
    ) -> Result<Self, TrackerError> {
        check_construction::<N, E>(&config)?;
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
            last_fix: F::Fix::default(),
            nav: NavGuard::NEW,
            last_command: None,
            frames: FrameGuard::NEW,
            last_frame_time_s: f64::NEG_INFINITY,
        })
    }

    /// One control step: the pose now, the time now, and the classifier result that arrived
    /// since the last step (if any). Call it at the control rate. O(1) without a re-solve,
    /// O(n) with one (an accepted observation, or the final solve). Never allocates, never
    /// panics.
    ///
    /// # Errors
    /// [`TrackerError::NonFinite`] for a non-finite time or image time, or a pose or
    /// observation that overflows in the cable frame; [`TrackerError::OutOfRange`] for a
    /// finite pose farther than [`MAX_RANGE_M`] along or across the frame (where squared
    /// distances in the guidance would overflow; found by fuzzing at 1e130 m);
    /// [`TrackerError::TimeReversed`] for a time before the previous step's;
    /// [`TrackerError::NavCovariance`] for a frame whose navigation covariance is not one
    /// (module `nav_covariance`). The
    /// tracker is unchanged on error; finite input within range never errors. A pose beyond
    /// the speed bound is not an error: the step holds the last command and says so in
    /// [`StepReport::pose`] (module docs, "Navigation faults").
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn step(&mut self, input: &StepInput<N>) -> Result<StepReport, TrackerError> {
        let (position, at) = self.validate(input)?;
        let seen = self.observe(input, position)?;
        // Validated: nothing below fails.
        let verdict = self.nav.assess(
            &self.config.navigation(),
            input.pose.position(),
            input.time_s,
            input.nav_reset,
        );
        self.nav.commit(&verdict);
        if !verdict.check.is_trusted() {
            // The time stays that of the last trusted step: the next one integrates over
            // all the time the held command was flown.
            return Ok(self.held(verdict.check, &input.pose, position));
        }
        let now = Fix {
            position: input.pose.position(),
            time_s: input.time_s,
        };
        let frame_refused = input.frame.and_then(|frame| {
            let image = Fix {
                position: frame.pose_at_image.position(),
                time_s: frame.image_time_s.unwrap_or(f64::NAN),
            };
            let settings = self.config.navigation();
            self.frames
                .check(&settings, image, frame.image_time_s.is_some(), &now)
        });
        self.frames
            .commit(now, input.frame.and_then(|f| f.image_time_s), frame_refused);
        // An ignored frame is as if none had arrived.
        let (seen, input) = if frame_refused.is_some() {
            (
                None,
                &StepInput {
                    frame: None,
                    ..*input
                },
            )
        } else {
            (seen, input)
        };
        let dt_s = self.advance_time(input.time_s);
        self.last_fix = F::fix(position.along_m, input.pose.position());
        let (mut facts, recorded) = self.record(seen, input, position, verdict.moved_m);
        let corridor =
            RouteCorridor::new(&self.route, self.interval.start_m(), self.interval.end_m())
                .with_half_width_floor_m(self.half_width_floor_m())
                .with_half_width_cap_m(self.half_width_cap_m(position));
        self.state
            .sense(&corridor, &self.config, &mut facts, position, dt_s);
        let next = decide(&self.state.phase, &facts);
        let action = self.state.transition(next, &facts);
        let context = Context {
            corridor: &corridor,
            envelope: self.route.envelope(),
            accepted: self.route.accepted_count(),
            config: &self.config,
            at,
            direction: self.direction,
        };
        let mut command = self.state.command(&context, &input.pose, position, dt_s);
        if input.frame.is_some() {
            self.last_frame_time_s = input.time_s;
        }
        command.speed = self
            .config
            .speed()
            .request(command.mode, input.time_s - self.last_frame_time_s);
        self.last_command = Some(command);
        let mut report = self.report(command, seen, recorded, action, verdict.check);
        report.frame_refused = frame_refused;
        Ok(report)
    }

    /// The report of a step whose pose is not trusted: the last command again (in the mode
    /// the tracker is in), no observation, nothing recorded.
    fn held(&self, check: PoseCheck, pose: &Pose2, position: CablePoint) -> StepReport {
        // Not reached without a last command: the first step is always trusted.
        let last = self.last_command.unwrap_or_else(|| hold(pose, position));
        StepReport {
            command: Command {
                mode: self.mode(),
                ..last
            },
            observation: None,
            route_updated: false,
            filter: None,
            route_error: None,
            pose: check,
            frame_refused: None,
        }
    }

    /// Leaves [`Mode::Done`] and carries the same survey on, in [`Mode::Search`] from wherever
    /// the vehicle is, in the same direction and over the same interval (for a survey that
    /// ended on a bad fix, or that the operator extends after moving the vehicle back). The
    /// route map keeps everything; the distance past the end counts again from zero, so a
    /// vehicle still past the end is done again once it has flown
    /// [`NavigationSettings::done_distance_m`](super::NavigationSettings::done_distance_m)
    /// more.
    ///
    /// # Errors
    /// [`TrackerError::NotDone`] in any other mode (nothing changes).
    pub fn resume(&mut self) -> Result<(), TrackerError> {
        if self.state.phase != Phase::Done {
            return Err(TrackerError::NotDone);
        }
        self.state.transition(Next::Search, &Facts::default());
        self.state.ret.reset();
        self.nav.restart_end();
        Ok(())
    }

    /// Starts a follow-up survey in the opposite direction from the updated route and
    /// envelope, in [`Mode::Search`] from wherever the vehicle is. Only from [`Mode::Done`].
    /// With [`Improvement::KeptEvidence`](super::Improvement::KeptEvidence) the route map
    /// keeps the first survey's observation factors ([`RouteMap::continue_follow_up`]);
    /// without it, the paper's hand-over ([`RouteMap::start_follow_up`]).
    ///
    /// # Errors
    /// [`TrackerError::NotDone`] in any other mode (nothing changes),
    /// [`TrackerError::Route`] if the route map cannot recompute its marginals (not expected).
    pub fn start_follow_up(&mut self) -> Result<(), TrackerError> {
        if self.state.phase != Phase::Done {
            return Err(TrackerError::NotDone);
        }
        if self.config.keeps_evidence() {
            self.route.continue_follow_up()?;
        } else {
            self.route.start_follow_up()?;
        }
        self.direction = self.direction.reversed();
        self.nav.restart_end();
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

    /// The frame results ignored so far, by reason (module docs, "Navigation faults").
    #[must_use]
    pub fn frame_counts(&self) -> FrameCounts {
        self.frames.counts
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

    /// The frame the tracker works in.
    #[must_use]
    pub fn frame(&self) -> &F {
        &self.frame
    }

    /// The current survey direction.
    #[must_use]
    pub fn direction(&self) -> SurveyDirection {
        self.direction
    }

    /// The planned survey interval along the frame (`x_c`, or KP in a route frame).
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

    /// The vehicle's position in the frame and the frame's tangent and rates there, once
    /// the time and the pose are checked.
    fn validate(&self, input: &StepInput<N>) -> Result<(CablePoint, TrackPose), TrackerError> {
        if self.route.is_empty() {
            return Err(TrackerError::NoRoute);
        }
        let image_time_finite = input
            .frame
            .is_none_or(|f| f.image_time_s.is_none_or(f64::is_finite));
        if !(input.time_s.is_finite() && image_time_finite) {
            return Err(TrackerError::NonFinite);
        }
        if input.time_s < self.last_time_s || input.time_s < self.nav.held_time_s() {
            return Err(TrackerError::TimeReversed);
        }
        if let Some(frame) = input.frame {
            self.frame_sigma_m(&frame)?;
        }
        let located = self
            .frame
            .track_pose(&input.pose, self.vehicle_hint(&input.pose.position()))
            .map_err(frame_error)?;
        let vehicle = located.pose;
        let in_range = vehicle.position.along_m.abs() <= MAX_RANGE_M
            && vehicle.position.normal_m.abs() <= MAX_RANGE_M;
        let rates = located.tangent_rad.is_finite()
            && located.kp_rate.is_finite()
            && located.kp_rate > 0.0
            && located.kp_per_dcc.is_finite();
        if !(vehicle.heading_rad.is_finite() && rates) {
            return Err(TrackerError::NonFinite);
        }
        if !in_range {
            return Err(TrackerError::OutOfRange);
        }
        Ok((vehicle.position, located))
    }

    /// The standard deviation of an observation from `frame` (module `nav_covariance`).
    fn frame_sigma_m(&self, frame: &FrameResult<N>) -> Result<f64, TrackerError> {
        nav_covariance::observation_sigma_m(
            frame.nav_covariance_m2,
            self.route.config().observation_sigma_m(),
        )
        .map_err(TrackerError::NavCovariance)
    }

    /// The corridor's largest half width about `position`: half the frame's cross reach
    /// ([`TrackFrame::cross_reach_m`]) over the along span of what this step can plan, so
    /// that every zig-zag target has a world point (within half the reach the route frame's
    /// KP is the three-piece stretch, 2-Lipschitz). The span is the longest zig-zag leg,
    /// across the widest envelope at the shallowest angle, `2 sigma_max / tan(beta_min)`,
    /// plus `L_wp` ([`TrackerConfig::plan_span_m`]). Infinite for a straight frame, so it
    /// changes nothing there.
    fn half_width_cap_m(&self, position: CablePoint) -> f64 {
        0.5 * self
            .frame
            .cross_reach_m(position.along_m, self.config.plan_span_m())
    }

    /// Where to look for the vehicle at `world`: about the last step's KP, within
    /// [`Self::window`] of the distance moved since. None at the first step (every leg is
    /// searched).
    fn vehicle_hint(&self, world: &Point2<f64>) -> Option<KpHint> {
        let (kp_m, last) = F::fix_position(&self.last_fix)?;
        self.window(kp_m, (world - last).norm())
    }

    /// The window about `kp_m`, the KP of a point `moved_m` from the one sought:
    /// `w = 2 moved + sigma_max + R`.
    ///
    /// Inside the one-to-one reach of a route frame, KP changes at most twice as fast as
    /// the position (the map's stretch near an inner bisector has slope 2; elsewhere 1, in
    /// an outer wedge 0), so the point's KP lies within `2 moved` of `kp_m`. Measuring the
    /// displacement rather than assuming a speed covers any speed and any navigation jump. The
    /// margin `sigma_max + R` (the widest envelope and the return threshold: the largest
    /// offset at which the tracker steers by the route) covers the rest of the places where
    /// KP is not 2-Lipschitz (the inner side of a bend beyond the reach, where a point maps
    /// to its nearest leg). A leg is a candidate when its KP range meets the window, so the
    /// window excludes only parts of the route farther along it than the vehicle can have
    /// come: the far side of a hairpin. None (every leg searched) when it overflows.
    fn window(&self, kp_m: f64, moved_m: f64) -> Option<KpHint> {
        let margin_m = self.config.limits().max_m() + self.config.ret().threshold_m();
        KpHint::try_new(kp_m, 2.0 * moved_m + margin_m).ok()
    }

    /// The frame result as an observation in the frame and its waypoint, if it is a line;
    /// no waypoint for a line beyond the envelope by more than the return threshold, where
    /// the cable cannot physically be (it never steers). Changes nothing.
    fn observe(
        &self,
        input: &StepInput<N>,
        position: CablePoint,
    ) -> Result<Option<(CableObservation, Option<Waypoint>)>, TrackerError> {
        let Some(result) = input.frame else {
            return Ok(None);
        };
        let detector = self.config.detector();
        let Detection::Line(body) = detector.detect(&self.config.camera(), &result.tiles) else {
            return Ok(None);
        };
        let observation = self.project(&body, &result.pose_at_image, input, position)?;
        // The observed bearing fused with the route's direction (module `bearing`), over the
        // route as it was before this observation.
        let corridor =
            RouteCorridor::new(&self.route, self.interval.start_m(), self.interval.end_m())
                .with_half_width_floor_m(self.half_width_floor_m());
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
        let waypoint = Waypoint {
            point: waypoint,
            bearing_rad: beta,
        };
        // Outside the corridor's along range there is no envelope to judge by: it steers.
        let outside = corridor
            .centre_and_half_width_m(at)
            .is_some_and(|(centre, half_width)| {
                let beyond_m = libm::fabs(observation.position().normal_m - centre) - half_width;
                beyond_m > self.config.ret().threshold_m()
            });
        Ok(Some((observation, (!outside).then_some(waypoint))))
    }

    /// The paper's `t_CB' = H_CI H_IB t_BB'` and the line's bearing, in the frame (for a
    /// [`CableFrame`], exactly [`BodyObservation::to_cable`]). The detection is looked for
    /// about the vehicle's KP now, `position`, within the distance from the vehicle now to
    /// the detection (the image was taken a little earlier, a little way off).
    ///
    /// [`BodyObservation::to_cable`]: cable_detect_tiles::BodyObservation::to_cable
    fn project(
        &self,
        body: &cable_detect_tiles::BodyObservation,
        pose_at_image: &Pose2,
        input: &StepInput<N>,
        position: CablePoint,
    ) -> Result<CableObservation, TrackerError> {
        let seen = body.position();
        let offset = BodyOffset::try_new(f64::from(seen.forward_m), f64::from(seen.starboard_m))?;
        // A frame that ignores the hint (a straight one) is not given one: the same answer,
        // without the detection's world point and its distance.
        let hint = if F::USES_HINT {
            let world = pose_at_image.body_to_world(&offset);
            let reach_m = (world - input.pose.position()).norm();
            self.window(position.along_m, reach_m)
        } else {
            None
        };
        let at = self
            .frame
            .track_detection(pose_at_image, &offset, hint)
            .map_err(frame_error)?;
        let bearing_rad = self
            .frame
            .track_body_bearing_rad(at.along_m, pose_at_image, f64::from(body.bearing_rad()))
            .map_err(frame_error)?;
        CableObservation::try_new(at, bearing_rad, self.direction, body.quality())
            .map_err(|_| TrackerError::NonFinite)
    }

    /// The least half width of the searched corridor: `sigma_max` while the accepted
    /// evidence spans less than [`Improvements::CONFIRMED_SPAN_M`] along the route, with
    /// `confirmed_span` on (change 12, module `evidence`); 0 otherwise.
    ///
    /// [`Improvements::CONFIRMED_SPAN_M`]: super::Improvements::CONFIRMED_SPAN_M
    fn half_width_floor_m(&self) -> f64 {
        if self.config.confirms_evidence() {
            self.state.evidence.floor_m(
                super::Improvements::CONFIRMED_SPAN_M,
                self.config.limits().max_m(),
            )
        } else {
            0.0
        }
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
    /// run re-solves the map) with its follow segment, and the end of the interval (once
    /// the vehicle has flown the done distance past it, `moved_m` this step). Done
    /// holds (rule 1): the map is final until a follow-up starts, so nothing is recorded.
    fn record(
        &mut self,
        seen: Option<(CableObservation, Option<Waypoint>)>,
        input: &StepInput<N>,
        position: CablePoint,
        moved_m: f64,
    ) -> (Facts, Option<Result<FilterOutcome, RouteError>>) {
        let mut facts = Facts::default();
        if self.state.phase == Phase::Done {
            return (facts, None);
        }
        // A line that does not steer is not the cable: a miss.
        let steers = seen.is_some_and(|(_, waypoint)| waypoint.is_some());
        self.state.count_frame(steers, input.frame.is_some());
        facts.passed_end = self.nav.stayed_past_end(
            self.beyond_end_m(position),
            moved_m,
            self.config.navigation().done_distance_m,
        );
        let Some((observation, waypoint)) = seen else {
            if input.frame.is_some() {
                self.state.evidence.count_frame(false);
                self.state.evidence.count_miss();
            }
            return (facts, None);
        };
        // Change 14: a run does not reach across more missed frames than a followed cable
        // leaves between its lines.
        let misses = self.state.evidence.take_misses();
        if self
            .config
            .run_gap_frames()
            .is_some_and(|most| misses > most)
        {
            self.route.end_run();
        }
        // Checked in `validate`: a refused covariance never reaches here.
        let sigma_m = match input.frame {
            Some(frame) => self.frame_sigma_m(&frame).ok(),
            None => None,
        }
        .unwrap_or(self.route.config().observation_sigma_m());
        let outcome =
            self.route
                .add_observation_with_sigma_m(observation.position(), input.time_s, sigma_m);
        self.state
            .evidence
            .count_frame(matches!(outcome, Ok(FilterOutcome::NewRun)));
        if let Ok(FilterOutcome::Accepted { run_len, .. }) = outcome {
            self.state
                .evidence
                .accept(observation.position().along_m, run_len);
        }
        // The waypoint is `L_wp (cos beta, sin beta)` from the observation: the segment takes
        // `L_wp` and `beta` as its length and angle (within 3e-7 rad and 3e-7 L_wp of those
        // of the offset, `PathSegment::try_with_direction`).
        let length_m = self.config.waypoint_distance_m();
        facts.detection = waypoint.and_then(|w| {
            PathSegment::try_with_direction(
                observation.position(),
                w.point,
                length_m,
                w.bearing_rad,
            )
            .ok()
        });
        // Only an observation that continues a run (a second one within d_obs) anchors the
        // local search: isolated false positives, frequent at a fast classifier rate, would
        // otherwise pin the search to where no cable is.
        if facts.detection.is_some() && self.route.current_run().0 >= 2 {
            facts.confirmed = Some(observation.position());
        }
        (facts, Some(outcome))
    }

    /// What the route map does once the command is made (end the run, or the final solve),
    /// and the step's report.
    fn report(
        &mut self,
        command: Command,
        seen: Option<(CableObservation, Option<Waypoint>)>,
        recorded: Option<Result<FilterOutcome, RouteError>>,
        action: RouteAction,
        pose: PoseCheck,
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
            pose,
            frame_refused: None,
        }
    }

    /// How far past the end of the interval in the survey direction the vehicle is, m
    /// (`None` before it).
    fn beyond_end_m(&self, position: CablePoint) -> Option<f64> {
        let beyond_m = match self.direction {
            SurveyDirection::Increasing => position.along_m - self.interval.end_m(),
            SurveyDirection::Decreasing => self.interval.start_m() - position.along_m,
        };
        (beyond_m >= 0.0).then_some(beyond_m)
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
                heading_rad: context.at.heading_to_world_rad(command.heading_rad),
                segment_start: position,
                target: command.target,
                cross_track_m: command.offset_m,
                speed: SpeedRequest::Cruise,
            },
            Phase::Follow { segment, .. } => match self.ilos.steer(&segment, position, dt_s) {
                Ok(out) => steer_command(&context.at, Mode::Follow, &segment, &out),
                // Not reached: the follow holds only for a finite time step.
                Err(_) => direct(&context.at, Mode::Follow, position, segment.end()),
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

/// A step error of the frame: a point too far for finite coordinates is non-finite input,
/// as in a straight frame.
fn frame_error(e: cable_frame::Error) -> TrackerError {
    match e {
        cable_frame::Error::NonFinite => TrackerError::NonFinite,
        other => TrackerError::Frame(other),
    }
}

/// The command along `segment` from a LOS output.
pub(super) fn steer_command(
    at: &TrackPose,
    mode: Mode,
    segment: &PathSegment,
    out: &LosOutput,
) -> Command {
    Command {
        mode,
        heading_rad: at.heading_to_world_rad(out.desired_rad),
        segment_start: segment.start(),
        target: segment.end(),
        cross_track_m: out.cross_track_m,
        speed: SpeedRequest::Cruise,
    }
}

/// Straight at `target` (only if LOS itself could not steer).
pub(super) fn direct(
    at: &TrackPose,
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
        heading_rad: at.heading_to_world_rad(heading),
        segment_start: position,
        target,
        cross_track_m: 0.0,
        speed: SpeedRequest::Cruise,
    }
}

/// A detection's waypoint and the following bearing `beta` it was placed along, rad.
#[derive(Clone, Copy, Debug)]
struct Waypoint {
    point: CablePoint,
    bearing_rad: f64,
}

/// Done's command: the heading kept, the target the vehicle itself.
fn hold(pose: &Pose2, position: CablePoint) -> Command {
    Command {
        mode: Mode::Done,
        heading_rad: wrap_angle_rad(pose.heading_rad()),
        segment_start: position,
        target: position,
        cross_track_m: 0.0,
        speed: SpeedRequest::Hold,
    }
}
