//! The tracker (`cable_search::Tracker`) as an [`Autopilot`]: the paper's method in the loop.
//!
//! The route map's storage is allocated here on the heap (Vec-backed slices, so a 100 km,
//! 10,001-node route never touches the stack) and lent to the tracker for both surveys.

use cable_catenary::{CableParams, SigmaLimits};
use cable_detect_tiles::Camera;
use cable_frame::{CablePoint, TrackFrame};
use cable_graph::route::{BETWEEN_ZERO, UNARY_ZERO};
use cable_graph::{FactorSlot, NodeScratch, NodeSlot, ObservationSlot, RouteSlices, RouteStorage};
use cable_search::{
    FrameResult, Mode, PoseCheck, RouteStorageLengths, Side, StepInput, Tracker, TrackerConfig,
    TrackerSettings,
};
use nalgebra::{Matrix2, Vector2};

use crate::autopilot::{Autopilot, PilotInput, PilotOutput, RouteRow};
use crate::camera::N;
use crate::frame::SurveyFrame;
use crate::run::{Setup, Streams, SurveyOutcome, fly, start_vehicle};
use crate::scenario::Scenario;
use crate::step_times::{self, StepSample};
use crate::trial::direction;

/// Envelope table capacity: 0.1 m steps; the trial catenary reaches `sigma_max` within
/// about 60 m, so 2048 entries (205 m) hold it with room to spare.
pub const ENVELOPE: usize = 2048;
/// Envelope table step, metres.
pub const ENVELOPE_STEP_M: f64 = 0.1;

/// The library's tracker settings of a scenario: the paper's (or the paper's method alone),
/// with the scenario's values. Nothing is checked here but what the libraries check when
/// the values are built into their types.
///
/// # Errors
/// A message with the library's error for a cable or for sigma limits it refuses.
pub fn settings(scenario: &Scenario, camera: Camera) -> Result<TrackerSettings, String> {
    let t = &scenario.tracker;
    let c = &scenario.cable;
    let mut settings = TrackerSettings::paper_trial(camera).with_improvements(t.improvement_set()?);
    settings.guidance.waypoint_distance_m = t.look_ahead_m;
    settings.guidance.zigzag.beta_min_rad = t.beta_min_deg.to_radians();
    settings.guidance.zigzag.beta_max_rad = t.beta_max_deg.to_radians();
    settings.guidance.ret.threshold_m = t.return_threshold_m;
    settings.limits = SigmaLimits::try_new(t.sigma_min_m, t.sigma_max_m)
        .map_err(|e| format!("tracker sigma limits: {e}"))?;
    settings.route.observation_sigma_m = t.observation_sigma_m;
    settings.route.d_obs_m = t.d_obs_m;
    settings.route.n_obs = t.n_obs;
    if let Some(span) = t.min_run_span_m {
        settings.route.min_run_span_m = span;
    }
    settings.cable = CableParams::try_new(
        c.wet_weight_n_per_m,
        c.mu_normal,
        c.mu_axial,
        c.lay_tension_n,
        c.mbl_n,
    )
    .map_err(|e| format!("cable parameters: {e}"))?;
    settings.envelope_step_m = ENVELOPE_STEP_M;
    Ok(settings)
}

/// The validated tracker configuration of a scenario ([`settings`], built).
///
/// # Errors
/// A message with the library's error, which names the field it refuses.
pub fn config(setup: &Setup) -> Result<TrackerConfig, String> {
    settings(&setup.scenario, setup.camera.camera)?
        .build()
        .map_err(|e| format!("tracker: {e}"))
}

/// The zig-zag's tie side of a run (the side a first leg takes from exactly on the route,
/// which only a noise-free navigation solution gives): drawn from the seed, by a hash of its
/// own so that no random stream moves, so that noise-free runs start to either side.
fn tie_side(seed: u64) -> Side {
    // SplitMix64's finaliser.
    let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    if (z ^ (z >> 31)) & 1 == 0 {
        Side::Positive
    } else {
        Side::Negative
    }
}

/// Heap storage for a route map.
struct Buffers {
    nodes: Vec<NodeSlot>,
    estimate: Vec<Vector2<f64>>,
    covariance: Vec<Matrix2<f64>>,
    between: Vec<cable_graph::Between>,
    factors: Vec<FactorSlot>,
    unary: Vec<cable_graph::Unary>,
    workspace: Vec<NodeScratch>,
    observations: Vec<ObservationSlot>,
    bend: Vec<cable_graph::Bend>,
    bend_workspace: Vec<cable_graph::BendScratch>,
}

impl Buffers {
    /// Storage for `n` nodes, two observation factors per node (the initial and the
    /// follow-up survey, whose factors the route map keeps together with the
    /// `kept_evidence` improvement), and `observations` observations; with `bent`, room for
    /// the `curvature` improvement's bend factors (80 B more per node, none without it).
    fn new(n: usize, observations: usize, bent: bool) -> Self {
        let bend_nodes = if bent { n } else { 0 };
        let lengths = RouteStorageLengths::new(n, 2 * n, observations);
        Self {
            nodes: vec![NodeSlot::ZERO; lengths.nodes],
            estimate: vec![Vector2::zeros(); lengths.estimate],
            covariance: vec![Matrix2::zeros(); lengths.covariance],
            between: vec![BETWEEN_ZERO; lengths.between],
            factors: vec![FactorSlot::ZERO; lengths.factors],
            unary: vec![UNARY_ZERO; lengths.unary],
            workspace: vec![NodeScratch::ZERO; lengths.workspace],
            observations: vec![ObservationSlot::ZERO; lengths.observations],
            bend: vec![cable_graph::route::BEND_ZERO; RouteStorage::bend_len(bend_nodes)],
            bend_workspace: vec![cable_graph::BendScratch::ZERO; bend_nodes],
        }
    }

    fn storage(&mut self) -> Result<RouteStorage<'_>, String> {
        RouteStorage::try_new(RouteSlices {
            nodes: &mut self.nodes,
            estimate: &mut self.estimate,
            covariance: &mut self.covariance,
            between: &mut self.between,
            factors: &mut self.factors,
            unary: &mut self.unary,
            workspace: &mut self.workspace,
            observations: &mut self.observations,
        })
        .map(|s| s.with_bend(&mut self.bend, &mut self.bend_workspace))
        .map_err(|e| format!("route storage: {e}"))
    }
}

/// The tracker pilot, in the frame `F` of the survey: the cable frame of a straight prior or
/// the route frame of a polyline prior.
pub struct TrackerPilot<'a, F: TrackFrame> {
    tracker: Tracker<'a, N, ENVELOPE, F>,
    frame: F,
    /// The wall time of each step, when the setup asks for them.
    step_times: Option<Vec<StepSample>>,
}

impl<F: TrackFrame> Autopilot for TrackerPilot<'_, F> {
    fn step(&mut self, input: &PilotInput<'_>) -> Result<PilotOutput, String> {
        let step = StepInput {
            nav_reset: input.nav_reset,
            time_s: input.time_s,
            pose: input.pose,
            frame: input.frame.map(|f| FrameResult {
                nav_covariance_m2: f.nav_covariance_m2,
                image_time_s: Some(f.time_s),
                pose_at_image: f.pose_at_image,
                tiles: f.tiles,
            }),
        };
        let tracker = &mut self.tracker;
        let report = step_times::timed(self.step_times.as_mut(), || {
            let result = tracker.step(&step);
            let mode = tracker.mode();
            (result, mode)
        })
        .map_err(|e| format!("tracker: {e}"))?;
        // A pose the tracker does not trust is a refusal: it holds its last command, as the
        // loop does for an error.
        if let PoseCheck::Held { poses } = report.pose {
            return Err(format!(
                "tracker: pose not trusted (beyond the speed bound; {poses} consistent at the new place)"
            ));
        }
        Ok(PilotOutput {
            heading_rad: report.command.heading_rad,
            done: matches!(report.command.mode, Mode::Done),
            mode: report.command.mode.as_str(),
            observation: report
                .observation
                .and_then(|o| self.frame.track_to_world(&o.position()).ok()),
            route_updated: report.route_updated,
            speed: report.command.speed,
            frame_refused: report.frame_refused,
        })
    }

    fn route(&self) -> Option<Vec<RouteRow>> {
        Some(
            self.tracker
                .route()
                .nodes()
                .map(|n| RouteRow {
                    along_m: n.prior.along_m,
                    prior_m: n.prior.normal_m,
                    estimate_m: n.estimate.normal_m,
                    sigma_m: n.sigma_m,
                })
                .collect(),
        )
    }

    fn take_step_times(&mut self) -> Option<Vec<StepSample>> {
        self.step_times.as_mut().map(std::mem::take)
    }

    fn start_follow_up(&mut self) -> Result<(), String> {
        self.tracker
            .start_follow_up()
            .map_err(|e| format!("tracker follow-up: {e}"))
    }
}

/// Flies the initial survey and, if the scenario asks, the follow-up, in the survey's frame
/// (one generic loop for both frames).
///
/// # Errors
/// A message when the tracker cannot be built.
pub fn fly_tracker(
    setup: &Setup,
    seed: u64,
) -> Result<(SurveyOutcome, Option<SurveyOutcome>), String> {
    let n = setup.scenario.prior.nodes;
    let mut prior_buf = vec![CablePoint::default(); n];
    let resampled = match setup.frame {
        SurveyFrame::Cable(f) => {
            f.resample_into(&setup.world.prior, setup.interval, n, &mut prior_buf)
        }
        SurveyFrame::Route(r) => r.resample_into(setup.interval, n, &mut prior_buf),
    };
    let prior = resampled.map_err(|e| format!("prior resampling: {e}"))?;
    match setup.frame {
        SurveyFrame::Cable(f) => fly_in_frame(setup, seed, f, prior),
        SurveyFrame::Route(r) => fly_in_frame(setup, seed, r, prior),
    }
}

/// [`fly_tracker`] in `frame`, from the route nodes `prior` (in that frame).
fn fly_in_frame<F: TrackFrame + Copy>(
    setup: &Setup,
    seed: u64,
    frame: F,
    prior: &[CablePoint],
) -> Result<(SurveyOutcome, Option<SurveyOutcome>), String> {
    let sc = &setup.scenario;
    let mut settings = settings(sc, setup.camera.camera)?;
    settings.guidance.zigzag.tie_side = tie_side(seed);
    let cfg = settings.build().map_err(|e| format!("tracker: {e}"))?;
    let n = prior.len();
    // Observations: at most one per classifier result; bounded by the time limits of both
    // surveys.
    let limit_s = setup.time_limit_s();
    let max_obs = (2.0 * limit_s / sc.camera.processing_period_s).ceil() as usize + 16;
    let mut buffers = Buffers::new(n, max_obs.min(4_000_000), cfg.route().is_bent());
    let storage = buffers.storage()?;
    let dir = direction(sc.survey.direction);
    let tracker = Tracker::try_new(cfg, frame, setup.interval, dir, prior, storage)
        .map_err(|e| format!("tracker: {e}"))?;
    let mut pilot = TrackerPilot {
        tracker,
        frame,
        step_times: setup.time_steps.then(Vec::new),
    };
    let mut streams = Streams::new(seed, 0);
    let mut vehicle = start_vehicle(setup, sc.survey.direction, &mut streams);
    let initial = fly(setup, &mut vehicle, &mut pilot, &mut streams, 0.0, limit_s);
    let follow_up = if sc.survey.follow_up && initial.error.is_none() && !initial.timed_out {
        pilot.start_follow_up()?;
        Some(fly(
            setup,
            &mut vehicle,
            &mut pilot,
            &mut streams,
            initial.duration_s,
            limit_s,
        ))
    } else {
        None
    };
    Ok((initial, follow_up))
}
