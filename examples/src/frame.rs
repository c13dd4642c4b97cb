//! The frame a survey is planned, flown and measured in: the straight cable frame fitted to
//! a near-straight prior (`cable_frame::CableFrame`, every straight scenario, as before), or
//! the route frame of a polyline prior (`cable_frame::RouteFrame`: KP along its arc length,
//! DCC across it). Both use [`CablePoint`] and [`CablePose`] with `along_m` = `x_c` or KP and
//! `normal_m` = `y_c` or DCC, so the lawnmower, the outputs and the metrics are written once
//! against this type.
//!
//! The route frame's maps return `Result` for non-finite input only; the simulator's
//! positions are finite (the loop stops on a non-finite vehicle state), so a failure gives
//! NaN coordinates, which the plots and metrics skip, rather than an error threaded through
//! every output row.

use cable_frame::{CableFrame, CablePoint, CablePose, Pose2, RouteFrame, SurveyInterval};
use nalgebra::Point2;

/// A survey's frame.
#[derive(Clone, Copy, Debug)]
pub enum SurveyFrame {
    /// The straight cable frame fitted to the prior.
    Cable(CableFrame),
    /// The prior's route frame.
    Route(RouteFrame<'static>),
}

const NAN_POINT: CablePoint = CablePoint {
    along_m: f64::NAN,
    normal_m: f64::NAN,
};

impl SurveyFrame {
    /// The frame of a world's prior: its route frame when it has one, else the cable frame
    /// fitted to it.
    ///
    /// # Errors
    /// The library's error for a prior it cannot fit.
    pub fn of_world(world: &crate::world::World) -> Result<Self, String> {
        match world.route {
            Some(route) => Ok(Self::Route(route)),
            None => CableFrame::fit(&world.prior)
                .map(Self::Cable)
                .map_err(|e| format!("prior: {e}")),
        }
    }

    /// The survey interval: the prior's span along `x_c`, or KP 0 to the route's length.
    ///
    /// # Errors
    /// The library's error for a prior without extent.
    pub fn prior_interval(&self, prior: &[Point2<f64>]) -> Result<SurveyInterval, String> {
        match self {
            Self::Cable(f) => f.prior_interval(prior),
            Self::Route(r) => r.prior_interval(),
        }
        .map_err(|e| format!("prior: {e}"))
    }

    /// A world point in the frame.
    pub fn world_to_cable(&self, p: &Point2<f64>) -> CablePoint {
        match self {
            Self::Cable(f) => f.world_to_cable(p),
            Self::Route(r) => r.to_route(p, None).unwrap_or(NAN_POINT),
        }
    }

    /// A frame point in the world.
    pub fn cable_to_world(&self, c: &CablePoint) -> Point2<f64> {
        match self {
            Self::Cable(f) => f.cable_to_world(c),
            Self::Route(r) => r.to_world(c).unwrap_or(Point2::new(f64::NAN, f64::NAN)),
        }
    }

    /// A world pose in the frame: the heading relative to `x_c`, or to the route's local
    /// tangent.
    pub fn pose_to_cable(&self, pose: &Pose2) -> CablePose {
        match self {
            Self::Cable(f) => f.pose_to_cable(pose),
            Self::Route(r) => r.pose_to_route(pose, None).unwrap_or(CablePose {
                position: NAN_POINT,
                heading_rad: f64::NAN,
            }),
        }
    }

    /// A heading relative to the frame at `along_m` (relative to `x_c`, or to the route's
    /// tangent at that KP) as a world heading.
    pub fn heading_to_world_rad(&self, along_m: f64, heading_rad: f64) -> f64 {
        match self {
            Self::Cable(f) => f.heading_to_world_rad(heading_rad),
            Self::Route(r) => r
                .heading_to_world_rad(along_m, heading_rad)
                .unwrap_or(f64::NAN),
        }
    }
}
