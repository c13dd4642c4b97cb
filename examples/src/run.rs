//! The closed loop: vehicle, camera, classifier latency and an [`Autopilot`], and the trial
//! that runs the tracker (initial and follow-up surveys) and the lawnmower in the same world.
//!
//! Timing per control step `dt`: an image is taken every capture period from the TRUE pose
//! (it marks the inspected cable points and fixes what its tiles show, with the ESTIMATED
//! pose recorded beside it); the classifier, when free, takes the latest image and delivers
//! its tiles one processing period later, with the estimated pose at which the image was
//! taken; the autopilot steps on the current estimated pose (and the result, if one
//! arrived); the vehicle then moves for `dt`.
//!
//! The scenario's `[faults]` ([`crate::faults`]) act on what the pilot is handed: the
//! estimated pose (also the one recorded with an image), the delivered results and the time.
//! A step the pilot refuses with an error does not end the survey: the vehicle keeps its last
//! command (its current heading before the first one) and the refusal is counted.

use cable_frame::SurveyInterval;
use cable_search::SpeedRequest;
use nalgebra::Point2;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::autopilot::{Autopilot, Frame, PilotInput, PilotOutput, RouteRow};
use crate::camera::CameraModel;
use crate::detector::{self, DerivedRates};
use crate::faults::{FaultCounts, Faults};
use crate::frame::SurveyFrame;
use crate::metrics::Coverage;
use crate::scenario::{Direction, Scenario};
use crate::step_times::StepSample;
use crate::vehicle::Vehicle;
use crate::world::World;

/// Everything a run needs that does not change between seeds.
#[derive(Clone, Debug)]
pub struct Setup {
    /// The scenario.
    pub scenario: Scenario,
    /// The world.
    pub world: World,
    /// The camera.
    pub camera: CameraModel,
    /// Per-tile rates.
    pub rates: DerivedRates,
    /// The frame the survey is flown in: the cable frame fitted to a straight prior, the
    /// route frame of a polyline prior.
    pub frame: SurveyFrame,
    /// The survey interval (the prior's span along `x_c`, or its KP range).
    pub interval: SurveyInterval,
    /// Fresh coverage (nothing inspected).
    pub coverage: Coverage,
    /// The true cable's vertices in the survey frame, `(x_c, y_c)` sorted by `x_c`.
    pub truth_cable: Vec<(f64, f64)>,
    /// The prior's points in the survey frame, `(x_c, y_c)` sorted by `x_c`.
    pub prior_cable: Vec<(f64, f64)>,
    /// Time every tracker step ([`crate::step_times`]); false from [`Setup::new`].
    pub time_steps: bool,
}

impl Setup {
    /// Builds the world of a scenario.
    ///
    /// # Errors
    /// A message for a camera, prior or cable drag that the libraries reject.
    pub fn new(scenario: Scenario) -> Result<Self, String> {
        let c = &scenario.camera;
        let camera = CameraModel::new(c.hfov_deg, c.vfov_deg, scenario.vehicle.altitude_m)
            .map_err(|e| format!("camera: {e}"))?;
        let rates = detector::derive_rates(&scenario, &camera);
        // A drag the cable cannot make is refused here too, for a scenario built in code.
        crate::world::drag_shapes(&scenario.cable)?;
        let world = World::new(&scenario, &rates.substrate)?;
        let frame = SurveyFrame::of_world(&world)?;
        let interval = frame.prior_interval(&world.prior)?;
        let coverage = Coverage::new(&world, scenario.metrics.inspection_points);
        let in_frame = |pts: &[Point2<f64>]| {
            let mut v: Vec<(f64, f64)> = pts
                .iter()
                .map(|p| {
                    let c = frame.world_to_cable(p);
                    (c.along_m, c.normal_m)
                })
                .collect();
            v.sort_by(|a, b| a.0.total_cmp(&b.0));
            v
        };
        let truth_cable = in_frame(&world.cable.vertices);
        let prior_cable = in_frame(&world.prior);
        Ok(Self {
            scenario,
            world,
            camera,
            rates,
            frame,
            interval,
            coverage,
            truth_cable,
            prior_cable,
            time_steps: false,
        })
    }

    /// The time limit of one survey, seconds.
    pub fn time_limit_s(&self) -> f64 {
        self.scenario.sim.max_time_factor * self.interval.length_m()
            / self.scenario.vehicle.surge_m_s
    }
}

/// One logged trajectory sample.
#[derive(Clone, Copy, Debug)]
pub struct TrajRow {
    /// Time, s.
    pub time_s: f64,
    /// True position.
    pub truth: Point2<f64>,
    /// Estimated position, as handed to the pilot (with any injected navigation fault).
    pub estimate: Point2<f64>,
    /// True heading, rad.
    pub heading_rad: f64,
    /// Pilot mode.
    pub mode: &'static str,
}

/// One observation the pilot made.
#[derive(Clone, Copy, Debug)]
pub struct ObsRow {
    /// Time, s.
    pub time_s: f64,
    /// World position (projected with the estimated pose).
    pub position: Point2<f64>,
    /// Whether visible cable was truly in the image's tiles.
    pub true_cable_in_image: bool,
    /// The route was re-solved at this step.
    pub route_updated: bool,
}

/// What one survey did.
#[derive(Clone, Debug)]
pub struct SurveyOutcome {
    /// True distance over ground, m.
    pub distance_m: f64,
    /// Duration, s.
    pub duration_s: f64,
    /// Stopped by the time limit rather than by the pilot.
    pub timed_out: bool,
    /// Points inspected in this survey.
    pub coverage: Coverage,
    /// Images taken.
    pub images: usize,
    /// Classifier results delivered.
    pub frames: usize,
    /// Frames whose tiles truly held visible cable.
    pub frames_with_cable: usize,
    /// Trajectory samples.
    pub trajectory: Vec<TrajRow>,
    /// Observations.
    pub observations: Vec<ObsRow>,
    /// The route estimate at the end, if the pilot keeps one.
    pub route: Option<Vec<RouteRow>>,
    /// The error that stopped the survey (a vehicle state that became non-finite).
    pub error: Option<String>,
    /// Steps the pilot refused with an error or a held pose, and classifier results it
    /// ignored (the survey went on).
    pub refused: usize,
    /// The first refusal's message.
    pub first_refusal: Option<String>,
    /// Faults injected during this survey.
    pub faults: FaultCounts,
    /// Times of the steps whose navigation estimate was reset, s.
    pub nav_resets_s: Vec<f64>,
    /// The wall time of each of the pilot's steps, when the setup asks for them and the
    /// pilot keeps them.
    pub step_times: Option<Vec<StepSample>>,
}

impl SurveyOutcome {
    /// Inspection efficiency of this survey, `[0, 1]`.
    pub fn inspection(&self) -> f64 {
        self.coverage.inspection_efficiency()
    }
}

/// The vehicle's random streams.
pub struct Streams {
    /// Navigation noise.
    pub nav: ChaCha8Rng,
    /// Classifier draws.
    pub det: ChaCha8Rng,
    /// Fault draws and state.
    pub faults: Faults,
}

impl Streams {
    /// Streams `2k` and `2k + 1` of the ChaCha8 generator seeded with `seed`, and the
    /// faults' own stream ([`Faults::new`]).
    pub fn new(seed: u64, k: u64) -> Self {
        let mut nav = ChaCha8Rng::seed_from_u64(seed);
        nav.set_stream(2 * k);
        let mut det = ChaCha8Rng::seed_from_u64(seed);
        det.set_stream(2 * k + 1);
        Self {
            nav,
            det,
            faults: Faults::new(seed, k),
        }
    }
}

/// Flies one survey with `pilot` from the vehicle's current state, starting at `t0`, for
/// at most `limit_s`.
pub fn fly(
    setup: &Setup,
    vehicle: &mut Vehicle,
    pilot: &mut dyn Autopilot,
    streams: &mut Streams,
    t0_s: f64,
    limit_s: f64,
) -> SurveyOutcome {
    let sc = &setup.scenario;
    let dt = sc.sim.dt_s;
    let limit = limit_s;
    let log_period = sc.output.trajectory_period_s;
    let d0 = vehicle.distance_m;
    let mut out = SurveyOutcome {
        distance_m: 0.0,
        duration_s: 0.0,
        timed_out: false,
        coverage: setup.coverage.cleared(),
        images: 0,
        frames: 0,
        frames_with_cable: 0,
        trajectory: Vec::new(),
        observations: Vec::new(),
        route: None,
        error: None,
        refused: 0,
        first_refusal: None,
        faults: FaultCounts::default(),
        nav_resets_s: Vec::new(),
        step_times: None,
    };
    let faults = &sc.faults;
    streams.faults.start_survey();
    let counts_before = streams.faults.counts;
    let mut last_heading: Option<f64> = None;
    let mut last_speed = SpeedRequest::Cruise;
    let mut next_capture = t0_s;
    let mut next_log = t0_s;
    let mut latest: Option<(Frame, bool)> = None;
    let mut pending: Option<(f64, Frame, bool)> = None;
    let mut mode = "start";
    let mut step: u64 = 0;
    loop {
        let t = t0_s + step as f64 * dt;
        let nav_reset = streams.faults.navigation(faults, t);
        let estimated = vehicle
            .estimated_pose()
            .and_then(|e| streams.faults.pose(&e));
        let (truth, est) = match (vehicle.true_pose(), estimated) {
            (Ok(a), Ok(b)) => (a, b),
            _ => {
                out.error = Some("vehicle state became non-finite".into());
                break;
            }
        };
        if t + 1e-9 >= next_capture {
            out.coverage.mark_image(&setup.camera, &truth);
            let tiles_truth = setup.camera.truth(&setup.world, &truth);
            let tiles = detector::draw(&tiles_truth, &setup.world, &mut streams.det);
            let has_cable = tiles_truth.cable.iter().flatten().any(|v| *v);
            latest = Some((
                Frame {
                    pose_at_image: est,
                    time_s: t,
                    tiles,
                    nav_covariance_m2: sc.navigation.report_covariance.then(|| {
                        let v = sc.navigation.position_sigma_m * sc.navigation.position_sigma_m;
                        [[v, 0.0], [0.0, v]]
                    }),
                },
                has_cable,
            ));
            out.images += 1;
            next_capture += sc.camera.capture_period_s;
        }
        let mut delivered = None;
        if let Some((ready, frame, cable)) = pending
            && t + 1e-9 >= ready
        {
            delivered = Some((frame, cable));
            pending = None;
        }
        let delivered = streams.faults.deliver(faults, t, delivered);
        if pending.is_none()
            && let Some((frame, cable)) = latest.take()
        {
            pending = Some((t + sc.camera.processing_period_s, frame, cable));
        }
        if delivered.is_some() {
            out.frames += 1;
            if delivered.is_some_and(|d| d.1) {
                out.frames_with_cable += 1;
            }
        }
        if nav_reset {
            out.nav_resets_s.push(t);
        }
        let input = PilotInput {
            time_s: streams.faults.time(faults, t, dt),
            pose: est,
            frame: delivered.as_ref().map(|d| &d.0),
            nav_reset,
        };
        let cmd = match pilot.step(&input) {
            Ok(c) => {
                last_heading = Some(c.heading_rad);
                last_speed = c.speed;
                if let Some(r) = c.frame_refused {
                    // The pilot ignored the classifier result: a refusal of a fault.
                    out.refused += 1;
                    out.first_refusal
                        .get_or_insert_with(|| format!("tracker: frame ignored ({r:?})"));
                }
                c
            }
            Err(e) => {
                out.refused += 1;
                out.first_refusal.get_or_insert(e);
                PilotOutput {
                    heading_rad: last_heading.unwrap_or(est.heading_rad()),
                    done: false,
                    mode: "refused",
                    observation: None,
                    route_updated: false,
                    speed: last_speed,
                    frame_refused: None,
                }
            }
        };
        if let Some(p) = cmd.observation {
            out.observations.push(ObsRow {
                time_s: t,
                position: p,
                true_cable_in_image: delivered.is_some_and(|d| d.1),
                route_updated: cmd.route_updated,
            });
        }
        if t + 1e-9 >= next_log || cmd.mode != mode || cmd.done {
            out.trajectory.push(TrajRow {
                time_s: t,
                truth: truth.position(),
                estimate: est.position(),
                heading_rad: truth.heading_rad(),
                mode: cmd.mode,
            });
            if t + 1e-9 >= next_log {
                next_log += log_period;
            }
            mode = cmd.mode;
        }
        if cmd.done {
            break;
        }
        if t - t0_s >= limit {
            out.timed_out = true;
            break;
        }
        vehicle.step_at(
            cmd.heading_rad,
            cmd.speed,
            setup.world.current_m_s(t),
            dt,
            &mut streams.nav,
        );
        step += 1;
    }
    out.duration_s = step as f64 * dt;
    out.distance_m = vehicle.distance_m - d0;
    out.route = pilot.route();
    out.step_times = pilot.take_step_times();
    out.faults = streams.faults.counts.since(&counts_before);
    out
}

/// The vehicle at the start of the survey interval on the prior, heading along it.
pub fn start_vehicle(setup: &Setup, direction: Direction, streams: &mut Streams) -> Vehicle {
    let (x, heading_c) = match direction {
        Direction::Increasing => (setup.interval.start_m(), 0.0),
        Direction::Decreasing => (setup.interval.end_m(), std::f64::consts::PI),
    };
    let prior_y = prior_normal_at(setup, x);
    let p = setup
        .frame
        .cable_to_world(&cable_frame::CablePoint::new(x, prior_y));
    let heading = setup.frame.heading_to_world_rad(x, heading_c);
    Vehicle::new(
        setup.scenario.vehicle,
        setup.scenario.navigation,
        p.x,
        p.y,
        heading,
        &mut streams.nav,
    )
}

/// The prior's `y_c` at `x_c` (linear interpolation over the prior points).
pub fn prior_normal_at(setup: &Setup, along_m: f64) -> f64 {
    let pts: Vec<cable_frame::CablePoint> = setup
        .world
        .prior
        .iter()
        .map(|p| setup.frame.world_to_cable(p))
        .collect();
    let i = pts.partition_point(|p| p.along_m < along_m);
    match (i.checked_sub(1).and_then(|j| pts.get(j)), pts.get(i)) {
        (Some(a), Some(b)) if b.along_m > a.along_m => {
            a.normal_m + (b.normal_m - a.normal_m) * (along_m - a.along_m) / (b.along_m - a.along_m)
        }
        (_, Some(b)) => b.normal_m,
        (Some(a), None) => a.normal_m,
        (None, None) => 0.0,
    }
}

/// The surveys of one seed.
#[derive(Clone, Debug)]
pub struct Trial {
    /// The seed.
    pub seed: u64,
    /// Tracker initial survey.
    pub initial: Option<SurveyOutcome>,
    /// Tracker follow-up survey.
    pub follow_up: Option<SurveyOutcome>,
    /// Lawnmower.
    pub lawnmower: Option<SurveyOutcome>,
    /// Wall time, s.
    pub wall_s: f64,
}
