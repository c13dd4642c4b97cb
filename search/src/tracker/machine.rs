//! The tracker's mode machine (see the [module docs](super)).

use cable_frame::{CableFrame, CablePoint, SurveyInterval};
use cable_graph::{RouteMap, RouteStorage};
use catenary::Envelope;
use detect_tiles::{CableObservation, Detection, SurveyDirection};

use super::bearing::{
    fused_bearing_rad, observed_bearing_sigma_rad, route_direction_rad, waypoint,
};
use super::config::TrackerConfig;
use super::corridor::RouteCorridor;
use super::error::TrackerError;
use super::local::LocalCorridor;
use super::types::{Command, Mode, StepInput, StepReport};
use crate::clamp::clamp_f64;
use crate::{Corridor, Ilos, LosOutput, PathSegment, ReturnToRoute, ZigZag};

/// Relative tolerance when checking that the survey interval lies within the route.
const INTERVAL_TOLERANCE: f64 = 1e-9;

/// The cable tracker: one allocation-free object that turns poses and classifier results
/// into guidance commands, and keeps the route map up to date.
///
/// `N` is the tile grid size, `E` the catenary envelope table's capacity.
#[derive(Debug)]
pub struct Tracker<'a, const N: usize, const E: usize> {
    config: TrackerConfig,
    frame: CableFrame,
    interval: SurveyInterval,
    direction: SurveyDirection,
    route: RouteMap<'a, E>,
    mode: Mode,
    /// The segment being followed: look-ahead (Follow), zig-zag leg or approach (Search).
    segment: Option<PathSegment>,
    ilos: Ilos,
    zigzag: ZigZag,
    ret: ReturnToRoute,
    last_time_s: f64,
    /// The last observation that steered (the local search's anchor), if still trusted.
    anchor: Option<CablePoint>,
    /// Classified frames without a line since the last line (while following).
    misses: u32,
    /// Acquisition legs still to complete in this survey (change 6 of the module docs).
    acquisition_left: u32,
    /// Whether the current segment is an acquisition leg (it counts once completed).
    acquisition_leg: bool,
}

/// The largest distance from the cable frame's origin, along or across, that a step accepts,
/// metres: a hundred thousand kilometres, beyond any route, and far below where the
/// guidance's squared distances overflow.
pub const MAX_RANGE_M: f64 = 1e8;

impl<'a, const N: usize, const E: usize> Tracker<'a, N, E> {
    /// A tracker for a survey of `interval` (along `x_c`, within the prior's nodes) in
    /// `direction`, over the route map built from `prior` (cable-frame nodes of `frame`,
    /// evenly spaced) in `storage`. It starts in [`Mode::Search`].
    ///
    /// ```
    /// use cable_frame::{CableFrame, CablePoint, Pose2, SurveyInterval};
    /// use cable_graph::RouteBuffers;
    /// use detect_tiles::{Camera, SurveyDirection};
    /// use nalgebra::Point2;
    /// use search::{Mode, StepInput, Tracker, TrackerConfig};
    /// let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0)?;
    /// let frame = CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), 0.0)?;
    /// let prior: Vec<CablePoint> = (0..100).map(|i| CablePoint::new(1.2 * i as f64, 7.5)).collect();
    /// let mut buffers = Box::new(RouteBuffers::<100, 256>::new());
    /// let mut tracker = Tracker::<3, 2048>::try_new(
    ///     TrackerConfig::paper_trial(camera),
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
    /// [`TrackerError::Guidance`] for LOS settings the guidance refuses,
    /// [`TrackerError::Catenary`] for the envelope, [`TrackerError::Route`] for the route
    /// map (prior, storage), [`TrackerError::IntervalOutsideRoute`].
    pub fn try_new(
        config: TrackerConfig,
        frame: CableFrame,
        interval: SurveyInterval,
        direction: SurveyDirection,
        prior: &[CablePoint],
        storage: RouteStorage<'a>,
    ) -> Result<Self, TrackerError> {
        let ilos = Ilos::new(config.ilos()?);
        let envelope =
            Envelope::<E>::try_new(config.cable(), config.limits(), config.envelope_step_m())?;
        let route = RouteMap::try_new(config.route(), envelope, prior, storage)?;
        let span = route.interval();
        let scale = INTERVAL_TOLERANCE
            * libm::fmax(
                1.0,
                libm::fmax(libm::fabs(span.start_m()), libm::fabs(span.end_m())),
            );
        if interval.start_m() < span.start_m() - scale || interval.end_m() > span.end_m() + scale {
            return Err(TrackerError::IntervalOutsideRoute);
        }
        Ok(Self {
            config,
            frame,
            interval,
            direction,
            route,
            mode: Mode::Search,
            segment: None,
            ilos,
            zigzag: ZigZag::new(config.zigzag()),
            ret: ReturnToRoute::new(config.ret()),
            last_time_s: f64::NEG_INFINITY,
            anchor: None,
            misses: 0,
            acquisition_left: config.acquisition().1,
            acquisition_leg: false,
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
        let seen = self.observe(input)?;
        let dt_s = if self.last_time_s.is_finite() {
            input.time_s - self.last_time_s
        } else {
            0.0
        };
        // Validated: nothing below fails.
        self.last_time_s = input.time_s;
        if seen.is_some() {
            self.misses = 0;
        } else if input.frame.is_some() {
            self.misses = self.misses.saturating_add(1);
        }
        let mut report = StepReport {
            command: self.hold(&input.pose, vehicle.position),
            observation: seen.map(|(o, _)| o),
            route_updated: false,
            filter: None,
            route_error: None,
        };
        if self.mode == Mode::Done {
            return Ok(report);
        }
        let position = vehicle.position;

        if let Some((observation, waypoint)) = seen {
            match self
                .route
                .add_observation(observation.position(), input.time_s)
            {
                Ok(outcome) => {
                    report.route_updated = outcome.is_accepted();
                    report.filter = Some(outcome);
                }
                Err(e) => report.route_error = Some(e),
            }
            if let Ok(segment) = PathSegment::try_new(observation.position(), waypoint) {
                self.enter(Mode::Follow);
                self.segment = Some(segment);
                self.acquisition_leg = false;
                // Only an observation that continues a run (a second one within d_obs)
                // anchors the local search: isolated false positives, frequent at a fast
                // classifier rate, would otherwise pin the search to where no cable is.
                if self.route.current_run().0 >= 2 {
                    self.anchor = Some(observation.position());
                }
            }
        }

        if self.passed_end(position) {
            match self.route.solve() {
                Ok(_) => report.route_updated = true,
                Err(e) => report.route_error = Some(e),
            }
            self.route.end_run();
            self.mode = Mode::Done;
            self.segment = None;
            report.command = self.hold(&input.pose, position);
            return Ok(report);
        }

        let corridor =
            RouteCorridor::new(&self.route, self.interval.start_m(), self.interval.end_m());
        // Outside the corridor's along range there is no route to return to: no return.
        if let Ok(Some(back)) = self.ret.update(&corridor, position) {
            if self.mode == Mode::Follow {
                self.route.end_run();
            }
            self.enter(Mode::Return);
            self.segment = None;
            self.acquisition_leg = false;
            // Far beyond where the cable can be: the last observation was not the cable.
            self.anchor = None;
            report.command = Command {
                mode: Mode::Return,
                heading_rad: self.frame.heading_to_world_rad(back.heading_rad),
                segment_start: position,
                target: back.target,
                cross_track_m: back.offset_m,
            };
            return Ok(report);
        }
        if self.mode == Mode::Return {
            // Back inside the envelope: search again, first leg across the route.
            self.enter(Mode::Search);
            self.segment = None;
        }

        if self.mode == Mode::Follow {
            if let Some(segment) = self.segment
                && let Ok(out) = self.ilos.steer(&segment, position, dt_s)
                && out.remaining_m >= 0.0
                && self.misses < self.config.follow_miss_frames()
            {
                report.command = self.steer_command(Mode::Follow, &segment, &out);
                return Ok(report);
            }
            // The look-ahead segment is used up without a new detection: tracking is lost.
            // Accepted observations were solved for as they came; the run just ends.
            self.route.end_run();
            self.enter(Mode::Search);
            self.segment = None;
        }

        report.command = self.search(position, dt_s);
        Ok(report)
    }

    /// Starts a follow-up survey in the opposite direction from the updated route and
    /// envelope ([`RouteMap::start_follow_up`]), in [`Mode::Search`] from wherever the vehicle
    /// is. Only from [`Mode::Done`].
    ///
    /// # Errors
    /// [`TrackerError::NotDone`] in any other mode (nothing changes),
    /// [`TrackerError::Route`] if the route map cannot recompute its marginals (not expected).
    pub fn start_follow_up(&mut self) -> Result<(), TrackerError> {
        if self.mode != Mode::Done {
            return Err(TrackerError::NotDone);
        }
        self.route.start_follow_up()?;
        self.direction = self.direction.reversed();
        self.mode = Mode::Search;
        self.segment = None;
        self.zigzag.reset();
        self.ret.reset();
        self.ilos.reset();
        self.anchor = None;
        self.acquisition_left = if self.route.accepted_count() == 0 {
            self.config.acquisition().1
        } else {
            0
        };
        self.acquisition_leg = false;
        Ok(())
    }

    /// The current mode.
    #[must_use]
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The route map.
    #[must_use]
    pub fn route(&self) -> &RouteMap<'a, E> {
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

    /// The segment being followed, if any.
    #[must_use]
    pub fn segment(&self) -> Option<PathSegment> {
        self.segment
    }

    /// The frame result as a cable-frame observation and its look-ahead waypoint, if it is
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
        // The observed bearing fused with the route's direction (module `bearing`).
        let corridor =
            RouteCorridor::new(&self.route, self.interval.start_m(), self.interval.end_m());
        let at = observation.position().along_m;
        let beta = fused_bearing_rad(
            observation.bearing_rad(),
            observed_bearing_sigma_rad(&self.config.camera(), &result.tiles, &body),
            route_direction_rad(&corridor, at, self.direction),
            self.config.route_bearing_sigma_rad(),
        );
        // x_wp = x_obs + L_wp cos(beta), y_wp = y_obs + L_wp sin(beta).
        let waypoint = waypoint(observation.position(), beta, self.config.look_ahead_m())
            .ok_or(TrackerError::NonFinite)?;
        Ok(Some((observation, waypoint)))
    }

    /// Zig-zag inside the envelope: follow the current leg, plan the next when it is used
    /// up. Outside the corridor's along range (before its start, or in the last micrometre
    /// of it) no leg can be planned; the vehicle then heads for the route `L_wp` ahead.
    fn search(&mut self, position: CablePoint, dt_s: f64) -> Command {
        let current = self.segment.and_then(|segment| {
            let out = self.ilos.steer(&segment, position, dt_s).ok()?;
            (out.remaining_m >= 0.0).then_some((segment, out))
        });
        let (segment, out) = match current {
            Some(active) => active,
            None => {
                if self.acquisition_leg {
                    // Completed, not interrupted by a detection or a return: it counts.
                    self.acquisition_left = self.acquisition_left.saturating_sub(1);
                }
                let planned = self.plan_leg(position);
                self.segment = planned;
                let steered = planned.and_then(|segment| {
                    let out = self.ilos.steer(&segment, position, dt_s).ok()?;
                    Some((segment, out))
                });
                match steered {
                    Some(active) => active,
                    // Only for positions so large that no segment can be formed about them.
                    None => {
                        let d = self.direction.sign();
                        let ahead = CablePoint::new(position.along_m + d, position.normal_m);
                        return self.direct(position, ahead);
                    }
                }
            }
        };
        self.steer_command(Mode::Search, &segment, &out)
    }

    fn plan_leg(&mut self, position: CablePoint) -> Option<PathSegment> {
        self.acquisition_leg = false;
        let corridor =
            RouteCorridor::new(&self.route, self.interval.start_m(), self.interval.end_m());
        let (first, last) = corridor.along_range();
        // A vehicle just outside the range (a survey starts at its first node, navigation
        // noise puts it a little before; a follow-up starts past the end) zig-zags at once:
        // the leg is planned from the nearest point of the range and flown from the vehicle.
        let from = CablePoint::new(clamp_f64(position.along_m, first, last), position.normal_m);
        let trust = self.config.local_search_m();
        let local = self
            .anchor
            .filter(|_| trust > 0.0)
            .and_then(|a| LocalCorridor::new(&corridor, self.route.envelope(), a, trust))
            .filter(|l| l.applies_at(from.along_m));
        if let Some(l) = &local
            && let Ok(leg) = self.zigzag.next_leg(l, from, self.direction)
            && let Ok(segment) = PathSegment::try_new(position, leg.end)
        {
            return Some(segment);
        }
        // Past the trusted distance: the tentative centre is dropped for good.
        self.anchor = None;
        // Acquisition: nothing seen yet, so the cable the vehicle passes before finding it
        // is lost to this pass; the first legs cross the envelope steeply.
        if let Some(beta) = self.config.acquisition().0
            && self.acquisition_left > 0
            && self.route.accepted_count() == 0
            && let Ok(leg) = self
                .zigzag
                .next_leg_at_angle(&corridor, from, self.direction, beta)
            && let Ok(segment) = PathSegment::try_new(position, leg.end)
        {
            self.acquisition_leg = true;
            return Some(segment);
        }
        if let Ok(leg) = self.zigzag.next_leg(&corridor, from, self.direction)
            && let Ok(segment) = PathSegment::try_new(position, leg.end)
        {
            return Some(segment);
        }
        let d = self.direction.sign();
        let along = clamp_f64(
            position.along_m + d * self.config.look_ahead_m(),
            first,
            last,
        );
        let normal = corridor.centre_m(along).unwrap_or(position.normal_m);
        let target = CablePoint::new(along, normal);
        PathSegment::try_new(position, target)
            .or_else(|_| {
                let ahead = CablePoint::new(
                    position.along_m + d * self.config.look_ahead_m(),
                    position.normal_m,
                );
                PathSegment::try_new(position, ahead)
            })
            .ok()
    }

    fn steer_command(&self, mode: Mode, segment: &PathSegment, out: &LosOutput) -> Command {
        Command {
            mode,
            heading_rad: self.frame.heading_to_world_rad(out.desired_rad),
            segment_start: segment.start(),
            target: segment.end(),
            cross_track_m: out.cross_track_m,
        }
    }

    /// Straight at `target` (only if LOS itself could not steer).
    fn direct(&self, position: CablePoint, target: CablePoint) -> Command {
        let heading = libm::atan2(
            target.normal_m - position.normal_m,
            target.along_m - position.along_m,
        );
        Command {
            mode: self.mode,
            heading_rad: self.frame.heading_to_world_rad(heading),
            segment_start: position,
            target,
            cross_track_m: 0.0,
        }
    }

    fn hold(&self, pose: &cable_frame::Pose2, position: CablePoint) -> Command {
        Command {
            mode: Mode::Done,
            heading_rad: cable_frame::wrap_angle_rad(pose.heading_rad()),
            segment_start: position,
            target: position,
            cross_track_m: 0.0,
        }
    }

    fn passed_end(&self, position: CablePoint) -> bool {
        match self.direction {
            SurveyDirection::Increasing => position.along_m >= self.interval.end_m(),
            SurveyDirection::Decreasing => position.along_m <= self.interval.start_m(),
        }
    }

    /// Switches mode; a change of mode restarts the ILOS integral and, into Search, the
    /// zig-zag sides.
    fn enter(&mut self, mode: Mode) {
        if self.mode != mode {
            self.ilos.reset();
            if mode == Mode::Search {
                self.zigzag.reset();
            }
        }
        self.mode = mode;
    }
}
