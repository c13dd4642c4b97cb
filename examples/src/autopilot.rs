//! The one interface the simulation loop drives: an [`Autopilot`] turns the estimated pose
//! (and, now and then, a classifier result) into a commanded heading and speed. The tracker
//! and the lawnmower both implement it, so they fly the same vehicle through the same world.

use cable_detect_tiles::TileGrid;
use cable_frame::Pose2;
use cable_search::{FrameRefusal, SpeedRequest};
use nalgebra::Point2;

use crate::camera::N;
use crate::step_times::StepSample;

/// A classifier result: the tiles of an image and the ESTIMATED pose at which the image was
/// taken (the result arrives one processing period later).
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    /// Estimated pose when the image was taken.
    pub pose_at_image: Pose2,
    /// Simulation time when the image was taken, s.
    pub time_s: f64,
    /// Tiles marked as cable.
    pub tiles: TileGrid<N>,
    /// The navigation's position covariance at the image time, m^2 (world north-east), when
    /// the scenario has the navigation report it (`[navigation] report_covariance`).
    pub nav_covariance_m2: Option<[[f64; 2]; 2]>,
}

/// One control step's input.
#[derive(Clone, Copy, Debug)]
pub struct PilotInput<'a> {
    /// Time, seconds.
    pub time_s: f64,
    /// Current estimated pose.
    pub pose: Pose2,
    /// A classifier result that arrived at this step.
    pub frame: Option<&'a Frame>,
    /// The navigation estimate was reset at this step (a known step change of the
    /// navigation error): the tracker trusts the step's pose however far it jumped.
    pub nav_reset: bool,
}

/// One control step's output.
#[derive(Clone, Copy, Debug)]
pub struct PilotOutput {
    /// Desired world heading, radians from north.
    pub heading_rad: f64,
    /// The survey is finished.
    pub done: bool,
    /// A short mode label for logs ("search", "follow", ...).
    pub mode: &'static str,
    /// A cable observation made at this step, world coordinates (from the estimated pose).
    pub observation: Option<Point2<f64>>,
    /// The route estimate was re-solved at this step.
    pub route_updated: bool,
    /// The speed asked for: the vehicle flies it (`Vehicle::step`).
    pub speed: SpeedRequest,
    /// Why the pilot ignored this step's classifier result, if it did (the loop counts it
    /// as a refusal).
    pub frame_refused: Option<FrameRefusal>,
}

/// One node of a route estimate, cable frame.
#[derive(Clone, Copy, Debug)]
pub struct RouteRow {
    /// `x_c`, metres.
    pub along_m: f64,
    /// Prior `y_c`, metres.
    pub prior_m: f64,
    /// Estimated `y_c`, metres.
    pub estimate_m: f64,
    /// Envelope `sigma`, metres.
    pub sigma_m: f64,
}

/// Something that can fly a survey.
pub trait Autopilot {
    /// One control step.
    ///
    /// # Errors
    /// A message when the pilot rejects its input; the loop counts the refusal and goes on
    /// with the last command.
    fn step(&mut self, input: &PilotInput<'_>) -> Result<PilotOutput, String>;

    /// The current route estimate, if the pilot keeps one.
    fn route(&self) -> Option<Vec<RouteRow>> {
        None
    }

    /// The wall times of the steps since the last call, if the pilot times them.
    fn take_step_times(&mut self) -> Option<Vec<StepSample>> {
        None
    }

    /// Turns round for a follow-up survey.
    ///
    /// # Errors
    /// When the pilot has no follow-up survey.
    fn start_follow_up(&mut self) -> Result<(), String> {
        Err("this pilot has no follow-up survey".to_string())
    }
}

/// Line-of-sight steering along a straight world line from `a` to `b`, done once past `b`:
/// the simplest possible pilot, used by the tests of the loop and of the metrics.
#[derive(Clone, Copy, Debug)]
pub struct LinePilot {
    a: Point2<f64>,
    b: Point2<f64>,
    lookahead_m: f64,
}

impl LinePilot {
    /// A pilot from `a` to `b` with a LOS lookahead distance.
    pub fn new(a: Point2<f64>, b: Point2<f64>, lookahead_m: f64) -> Self {
        Self { a, b, lookahead_m }
    }
}

impl Autopilot for LinePilot {
    fn step(&mut self, input: &PilotInput<'_>) -> Result<PilotOutput, String> {
        let d = self.b - self.a;
        let len = d.norm();
        if len.is_nan() || len <= 0.0 {
            return Err("LinePilot: a and b coincide".into());
        }
        let u = d / len;
        let r = input.pose.position() - self.a;
        let along = r.dot(&u);
        let cross = -r.x * u.y + r.y * u.x;
        let path = u.y.atan2(u.x);
        Ok(PilotOutput {
            heading_rad: path - (cross / self.lookahead_m).atan(),
            done: along >= len,
            mode: "line",
            observation: None,
            route_updated: false,
            speed: SpeedRequest::Cruise,
            frame_refused: None,
        })
    }
}
