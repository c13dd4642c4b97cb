//! The lawnmower baseline as an [`Autopilot`]: `cable_search::LawnmowerFollower` over the prior
//! band `prior +/- sigma_max`, tracks one camera swath apart.
//!
//! `cable_search::Lawnmower` lays its tracks at constant `y_c`. A long prior is not straight in
//! the cable frame (the 100 km scenario meanders by tens of metres), so the follower is fed
//! the pose in a *prior-straightened* frame, `y' = y_c - y_prior(x_c)` and the heading less
//! the prior's local direction, and its command is turned back the same way: the tracks
//! then run at constant offsets from the prior, as a survey planner would lay them. For a
//! straight prior (the field trial) this changes nothing.
//!
//! On a polyline prior the frame is the prior's route frame (KP, DCC), where the prior is
//! DCC 0: the lanes are at constant DCC, planned along the route's legs and turned into
//! world headings through the route's local tangent.

use cable_detect_tiles::SurveyDirection;
use cable_frame::{CablePoint, SurveyInterval};
use cable_search::{Lawnmower, LawnmowerFollower, Los};

use crate::autopilot::{Autopilot, PilotInput, PilotOutput};
use crate::frame::SurveyFrame;

/// LOS lookahead of the lawnmower's track following, metres (about one vehicle length
/// and a half: stiff enough to hold a track to a fraction of the swath).
pub const LAWNMOWER_LOS_LOOKAHEAD_M: f64 = 3.0;

/// The lawnmower pilot.
#[derive(Clone, Debug)]
pub struct LawnmowerPilot {
    frame: SurveyFrame,
    follower: LawnmowerFollower,
    prior: Vec<CablePoint>,
}

impl LawnmowerPilot {
    /// A plan over `interval`, `prior +/- half_width_m`, tracks `swath_m` apart; `prior`
    /// in the cable frame with increasing `x_c`.
    ///
    /// # Errors
    /// search's error for an impossible plan.
    pub fn new(
        frame: SurveyFrame,
        interval: SurveyInterval,
        prior: Vec<CablePoint>,
        half_width_m: f64,
        swath_m: f64,
        direction: SurveyDirection,
    ) -> Result<Self, cable_search::Error> {
        let plan =
            Lawnmower::try_new(interval, half_width_m, swath_m, direction)?.with_centre_m(0.0)?;
        let los = Los::try_new(LAWNMOWER_LOS_LOOKAHEAD_M)?;
        Ok(Self {
            frame,
            follower: LawnmowerFollower::new(plan, los),
            prior,
        })
    }

    /// The prior's `y_c` and direction (rad from `x_c`) at `x_c`.
    fn prior_at(&self, x: f64) -> (f64, f64) {
        let i = self.prior.partition_point(|p| p.along_m < x);
        let (a, b) = match (
            i.checked_sub(1).and_then(|j| self.prior.get(j)),
            self.prior.get(i),
        ) {
            (Some(a), Some(b)) => (*a, *b),
            (None, Some(b)) => match self.prior.get(i + 1) {
                Some(c) => (*b, *c),
                None => return (b.normal_m, 0.0),
            },
            (Some(a), None) => match i.checked_sub(2).and_then(|j| self.prior.get(j)) {
                Some(z) => (*z, *a),
                None => return (a.normal_m, 0.0),
            },
            (None, None) => return (0.0, 0.0),
        };
        let dx = b.along_m - a.along_m;
        if dx.is_nan() || dx <= 0.0 {
            return (a.normal_m, 0.0);
        }
        let slope = (b.normal_m - a.normal_m) / dx;
        (a.normal_m + slope * (x - a.along_m), slope.atan())
    }

    /// The first waypoint (world frame cable coordinates), where the vehicle starts.
    pub fn start(&self) -> Option<CablePoint> {
        let w = self.follower.plan().waypoint(0)?;
        Some(CablePoint::new(
            w.along_m,
            w.normal_m + self.prior_at(w.along_m).0,
        ))
    }

    /// The nominal path length of the plan, metres.
    pub fn path_length_m(&self) -> f64 {
        self.follower.plan().path_length_m()
    }
}

impl Autopilot for LawnmowerPilot {
    fn step(&mut self, input: &PilotInput<'_>) -> Result<PilotOutput, String> {
        let mut pose = self.frame.pose_to_cable(&input.pose);
        let (y0, dir) = self.prior_at(pose.position.along_m);
        pose.position.normal_m -= y0;
        pose.heading_rad = cable_frame::wrap_angle_rad(pose.heading_rad - dir);
        let cmd = self
            .follower
            .step(pose)
            .map_err(|e| format!("lawnmower: {e}"))?;
        Ok(PilotOutput {
            heading_rad: self
                .frame
                .heading_to_world_rad(pose.position.along_m, cmd.heading_rad_cable + dir),
            done: cmd.done,
            mode: "lawnmower",
            observation: None,
            route_updated: false,
            speed: cable_search::SpeedRequest::Cruise,
            frame_refused: None,
        })
    }
}
