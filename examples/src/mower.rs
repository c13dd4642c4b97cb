//! The lawnmower baseline as an [`Autopilot`]: `search::LawnmowerFollower` over the prior
//! band `centre +/- sigma_max`, tracks one camera swath apart.

use cable_frame::{CableFrame, CablePoint, SurveyInterval};
use detect_tiles::SurveyDirection;
use search::{Lawnmower, LawnmowerFollower, Los};

use crate::autopilot::{Autopilot, PilotInput, PilotOutput};

/// LOS lookahead of the lawnmower's track following, metres (about one vehicle length
/// and a half: stiff enough to hold a track to a fraction of the swath).
pub const LAWNMOWER_LOS_LOOKAHEAD_M: f64 = 3.0;

/// The lawnmower pilot.
#[derive(Clone, Copy, Debug)]
pub struct LawnmowerPilot {
    frame: CableFrame,
    follower: LawnmowerFollower,
}

impl LawnmowerPilot {
    /// A plan over `interval`, `centre_m +/- half_width_m`, tracks `swath_m` apart.
    ///
    /// # Errors
    /// search's error for an impossible plan.
    pub fn new(
        frame: CableFrame,
        interval: SurveyInterval,
        centre_m: f64,
        half_width_m: f64,
        swath_m: f64,
        direction: SurveyDirection,
    ) -> Result<Self, search::Error> {
        let plan = Lawnmower::try_new(interval, half_width_m, swath_m, direction)?
            .with_centre_m(centre_m)?;
        let los = Los::try_new(LAWNMOWER_LOS_LOOKAHEAD_M)?;
        Ok(Self {
            frame,
            follower: LawnmowerFollower::new(plan, los),
        })
    }

    /// The first waypoint, where the vehicle starts.
    pub fn start(&self) -> Option<CablePoint> {
        self.follower.plan().waypoint(0)
    }
}

impl Autopilot for LawnmowerPilot {
    fn step(&mut self, input: &PilotInput<'_>) -> Result<PilotOutput, String> {
        let pose = self.frame.pose_to_cable(&input.pose);
        let cmd = self
            .follower
            .step(pose)
            .map_err(|e| format!("lawnmower: {e}"))?;
        Ok(PilotOutput {
            heading_rad: self.frame.heading_to_world_rad(cmd.heading_rad_cable),
            done: cmd.done,
            mode: "lawnmower",
            observation: None,
            route_updated: false,
        })
    }
}
