//! [`TrackFrame`]: the coordinates a tracker works in, whatever the prior's shape.
//!
//! Everything downstream of the frame (route map, LOS, zig-zag, return, corridors, the
//! lawnmower) works in along/cross coordinates `(along_m, normal_m)` and never sees the
//! world. The frame is the one place where the world comes in (poses, detections) and goes
//! out (headings). Two frames implement it:
//!
//! - [`CableFrame`]: one straight axis fitted to a near-straight prior. Its tangent is the
//!   same everywhere, so a KP argument or a [`KpHint`] changes nothing; its methods are
//!   exactly the cable frame's own arithmetic (`H_CI`, `H_IC`, `heading - theta`) and never
//!   fail.
//! - [`RouteFrame`]: KP and DCC along a polyline prior. Headings are turned through the
//!   route's *local* tangent (at a KP, or at the vehicle's located point, which turns
//!   continuously round the outside of a bend), and a [`KpHint`] keeps a point near two
//!   parts of the route (across a hairpin) on the part the vehicle is following.
//!
//! The alternative, a tracker per straight leg handed over at each alter-course point,
//! leaves the legs' envelopes, route maps and zig-zags disjoint at exactly the points where
//! the cable is most likely to be lost; one frame keeps one route map along the whole route.
//!
//! The trait is not object-safe by design choice rather than need: a tracker holds its frame
//! by value as a type parameter, so a straight survey pays nothing for the route frame's
//! lookups.

use nalgebra::Point2;

use crate::angle::wrap_angle_rad;
use crate::error::Error;
use crate::frame::{CableFrame, CablePoint, CablePose};
use crate::pose::{BodyOffset, Pose2};
use crate::route_frame::{KpHint, RouteFrame};

/// A vehicle pose located in a [`TrackFrame`], with the frame's local tangent and rates
/// there: what turns a direction in the frame into a world heading.
///
/// With `s` and `d` the world displacement along and across the tangent, the frame moves
/// by `dalong = kp_rate ds + kp_per_dcc dd` and `dcross = dd`. A straight frame, and a
/// route frame away from its bends, has `kp_rate = 1` and `kp_per_dcc = 0`: the map is a
/// rotation. On the inner side of a bend, within one cut-back of its bisector, KP runs at
/// twice the rate (`kp_rate = 2`) and drifts with the offset (`kp_per_dcc = -2 tan(phi/2)`
/// towards the bend), so that a leg drawn in KP/DCC is flown as drawn there too
/// ([`TrackPose::heading_to_world_rad`]); turning headings by the tangent alone there put a
/// zig-zag leg across a 90 degree bend 1 m outside a 14 m envelope.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct TrackPose {
    /// Position (along, cross) and heading relative to the local tangent, in `[-pi, pi]`.
    pub pose: CablePose,
    /// World heading (from north towards east) of the frame's along direction at the
    /// vehicle, in `[-pi, pi]`.
    pub tangent_rad: f64,
    /// `d along / d s`: the along coordinate's rate per metre moved along the tangent
    /// (positive; 1 where the map is a rotation).
    pub kp_rate: f64,
    /// `d along / d d`: the along coordinate's rate per metre moved across the tangent (0
    /// where the map is a rotation).
    pub kp_per_dcc: f64,
}

impl TrackPose {
    /// A pose where the frame is a rotation about `tangent_rad` (`kp_rate = 1`,
    /// `kp_per_dcc = 0`).
    #[must_use]
    pub fn rigid(pose: CablePose, tangent_rad: f64) -> Self {
        Self {
            pose,
            tangent_rad,
            kp_rate: 1.0,
            kp_per_dcc: 0.0,
        }
    }

    /// The world heading that moves the vehicle along the frame direction `heading_rad`
    /// (relative to the along direction), in `[-pi, pi]`: with `(cos h, sin h)` wanted in
    /// the frame, the move across is `dd = sin h` and along `ds = (cos h - kp_per_dcc sin h)
    /// / kp_rate`, so the heading is `tangent + atan2(dd, ds)`; where the frame is a
    /// rotation, exactly `wrap(h + tangent)`.
    #[must_use]
    pub fn heading_to_world_rad(&self, heading_rad: f64) -> f64 {
        if self.kp_rate == 1.0 && self.kp_per_dcc == 0.0 {
            return wrap_angle_rad(heading_rad + self.tangent_rad);
        }
        let (sin, cos) = (libm::sin(heading_rad), libm::cos(heading_rad));
        let along = (cos - self.kp_per_dcc * sin) / self.kp_rate;
        wrap_angle_rad(libm::atan2(sin, along) + self.tangent_rad)
    }
}

/// A frame a tracker works in: world poses and detections in, frame-relative headings out.
///
/// `along_m` grows in the route direction (increasing prior index) and `normal_m` is
/// positive to starboard of it (NED: the along direction turned +90 degrees). Every method
/// that takes a [`KpHint`] may ignore it (a straight frame has one candidate); a method
/// that takes `kp_m` uses the along direction at that along coordinate.
///
/// ```
/// use cable_frame::{CableFrame, Pose2, RouteFrame, RouteVertex, TrackFrame};
/// use cable_frame::nalgebra::Point2;
/// // North 100 m, then east 100 m.
/// let prior = [Point2::new(0.0, 0.0), Point2::new(100.0, 0.0), Point2::new(100.0, 100.0)];
/// let mut vertices = [RouteVertex::default(); 3];
/// let route = RouteFrame::build(&prior, &mut vertices)?;
/// let pose = Pose2::try_new(102.0, 50.0, core::f64::consts::FRAC_PI_2)?;
/// let at = route.track_pose(&pose, None)?;
/// // KP 150, 2 m to port of the eastbound leg, heading along it.
/// assert!((at.pose.position.along_m - 150.0).abs() < 1e-9);
/// assert!((at.pose.position.normal_m + 2.0).abs() < 1e-9);
/// assert!(at.pose.heading_rad.abs() < 1e-12);
/// // "Head 10 degrees to starboard of the route" at KP 150 is 100 degrees in the world.
/// let world = route.track_heading_to_world_rad(150.0, 10f64.to_radians())?;
/// assert!((world - 100f64.to_radians()).abs() < 1e-12);
/// # Ok::<(), cable_frame::Error>(())
/// ```
pub trait TrackFrame {
    /// What a user of the frame keeps of one located pose to centre the next lookup's
    /// [`KpHint`] on: for a route frame the KP and world position
    /// (`Option<(f64, Point2<f64>)>`, empty before the first); for a straight frame,
    /// where every point has one candidate, nothing (`()`, so that keeping it costs no
    /// memory).
    type Fix: Copy + core::fmt::Debug + Default;

    /// Whether the lookups read their [`KpHint`]: true for a route frame (the default),
    /// false for a straight frame, which ignores it, so that a caller can skip the work of
    /// making one (the same answers either way).
    const USES_HINT: bool = true;

    /// The fix to keep for a pose located at `kp_m` with world position `world`.
    fn fix(kp_m: f64, world: Point2<f64>) -> Self::Fix;

    /// The KP and world position a fix holds; `None` for an empty fix, or a frame that
    /// keeps none.
    fn fix_position(fix: &Self::Fix) -> Option<(f64, Point2<f64>)>;

    /// A world pose in the frame: position, heading relative to the local tangent, and
    /// that tangent's world heading.
    ///
    /// # Errors
    /// [`Error::NonFinite`] when the pose is too far from the frame for finite coordinates.
    fn track_pose(&self, pose: &Pose2, hint: Option<KpHint>) -> Result<TrackPose, Error>;

    /// A world point (north, east) in the frame.
    ///
    /// # Errors
    /// As [`TrackFrame::track_pose`].
    fn track_point(&self, world: &Point2<f64>, hint: Option<KpHint>) -> Result<CablePoint, Error>;

    /// A frame point in the world (north, east).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite point or a result that overflows.
    fn track_to_world(&self, point: &CablePoint) -> Result<Point2<f64>, Error>;

    /// A heading relative to the along direction at `kp_m` as a world heading, in
    /// `[-pi, pi]`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinite input.
    fn track_heading_to_world_rad(&self, kp_m: f64, heading_rad: f64) -> Result<f64, Error>;

    /// A world heading relative to the along direction at `kp_m`, in `[-pi, pi]`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinite input.
    fn world_heading_to_track_rad(&self, kp_m: f64, world_heading_rad: f64) -> Result<f64, Error>;

    /// The paper's detection projection: where a detection at body offset `offset` from a
    /// vehicle at `pose` (the pose when the image was taken) lies in the frame.
    ///
    /// # Errors
    /// As [`TrackFrame::track_pose`].
    fn track_detection(
        &self,
        pose: &Pose2,
        offset: &BodyOffset,
        hint: Option<KpHint>,
    ) -> Result<CablePoint, Error>;

    /// The bearing, relative to the along direction at `kp_m` (the detection's), of a line
    /// seen at `body_bearing_rad` (from forward towards starboard) by a vehicle at `pose`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinite input.
    fn track_body_bearing_rad(
        &self,
        kp_m: f64,
        pose: &Pose2,
        body_bearing_rad: f64,
    ) -> Result<f64, Error>;

    /// How far across the frame, for along coordinates within `window_m` of `kp_m`, every
    /// frame point is the image of a world point (the map is one-to-one), metres; infinite
    /// for a straight frame (the default). A planner keeps its targets well inside it: a
    /// target beyond it has no world point that maps back to it.
    fn cross_reach_m(&self, kp_m: f64, window_m: f64) -> f64 {
        let _ = (kp_m, window_m);
        f64::INFINITY
    }
}

/// The straight frame: today's arithmetic, the KP and the hint ignored, nothing fails but
/// a non-finite input.
impl TrackFrame for CableFrame {
    type Fix = ();

    const USES_HINT: bool = false;

    fn fix(_kp_m: f64, _world: Point2<f64>) -> Self::Fix {}

    fn fix_position(_fix: &Self::Fix) -> Option<(f64, Point2<f64>)> {
        None
    }

    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    fn track_pose(&self, pose: &Pose2, _hint: Option<KpHint>) -> Result<TrackPose, Error> {
        Ok(TrackPose::rigid(
            self.pose_to_cable(pose),
            self.heading_rad(),
        ))
    }

    fn track_point(&self, world: &Point2<f64>, _hint: Option<KpHint>) -> Result<CablePoint, Error> {
        Ok(self.world_to_cable(world))
    }

    fn track_to_world(&self, point: &CablePoint) -> Result<Point2<f64>, Error> {
        if !point.is_finite() {
            return Err(Error::NonFinite);
        }
        Ok(self.cable_to_world(point))
    }

    fn track_heading_to_world_rad(&self, _kp_m: f64, heading_rad: f64) -> Result<f64, Error> {
        if !heading_rad.is_finite() {
            return Err(Error::NonFinite);
        }
        Ok(self.heading_to_world_rad(heading_rad))
    }

    fn world_heading_to_track_rad(&self, _kp_m: f64, world_heading_rad: f64) -> Result<f64, Error> {
        if !world_heading_rad.is_finite() {
            return Err(Error::NonFinite);
        }
        Ok(self.heading_to_cable_rad(world_heading_rad))
    }

    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    fn track_detection(
        &self,
        pose: &Pose2,
        offset: &BodyOffset,
        _hint: Option<KpHint>,
    ) -> Result<CablePoint, Error> {
        Ok(self.project_detection(pose, offset))
    }

    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    fn track_body_bearing_rad(
        &self,
        _kp_m: f64,
        pose: &Pose2,
        body_bearing_rad: f64,
    ) -> Result<f64, Error> {
        Ok(self.body_bearing_to_cable_rad(pose, body_bearing_rad))
    }
}

/// The route frame: KP and DCC, headings through the local tangent.
impl TrackFrame for RouteFrame<'_> {
    type Fix = Option<(f64, Point2<f64>)>;

    fn fix(kp_m: f64, world: Point2<f64>) -> Self::Fix {
        Some((kp_m, world))
    }

    fn fix_position(fix: &Self::Fix) -> Option<(f64, Point2<f64>)> {
        *fix
    }

    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    fn track_pose(&self, pose: &Pose2, hint: Option<KpHint>) -> Result<TrackPose, Error> {
        self.locate_pose(pose, hint)
    }

    fn track_point(&self, world: &Point2<f64>, hint: Option<KpHint>) -> Result<CablePoint, Error> {
        self.to_route(world, hint)
    }

    fn track_to_world(&self, point: &CablePoint) -> Result<Point2<f64>, Error> {
        self.to_world(point)
    }

    fn track_heading_to_world_rad(&self, kp_m: f64, heading_rad: f64) -> Result<f64, Error> {
        self.heading_to_world_rad(kp_m, heading_rad)
    }

    fn world_heading_to_track_rad(&self, kp_m: f64, world_heading_rad: f64) -> Result<f64, Error> {
        self.heading_to_route_rad(kp_m, world_heading_rad)
    }

    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    fn track_detection(
        &self,
        pose: &Pose2,
        offset: &BodyOffset,
        hint: Option<KpHint>,
    ) -> Result<CablePoint, Error> {
        self.project_detection(pose, offset, hint)
    }

    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    fn track_body_bearing_rad(
        &self,
        kp_m: f64,
        pose: &Pose2,
        body_bearing_rad: f64,
    ) -> Result<f64, Error> {
        self.heading_to_route_rad(kp_m, pose.heading_rad() + body_bearing_rad)
    }

    /// The smallest [`RouteFrame::inner_reach_m`] over the alter-course points of the legs
    /// that meet `[kp - w, kp + w]` (of the whole route for a non-finite window).
    fn cross_reach_m(&self, kp_m: f64, window_m: f64) -> f64 {
        self.inner_reach_within_m(KpHint::try_new(kp_m, window_m).ok())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::route_frame::RouteVertex;

    #[test]
    fn cable_frame_is_its_own_arithmetic() {
        let frame = CableFrame::try_from_origin_heading(Point2::new(3.0, -2.0), 0.7).unwrap();
        let pose = Pose2::try_new(10.0, 4.0, 1.3).unwrap();
        let at = frame.track_pose(&pose, None).unwrap();
        assert_eq!(at.pose, frame.pose_to_cable(&pose));
        assert_eq!(at.tangent_rad, frame.heading_rad());
        let offset = BodyOffset::try_new(0.5, -1.0).unwrap();
        assert_eq!(
            frame.track_detection(&pose, &offset, None).unwrap(),
            frame.project_detection(&pose, &offset)
        );
        assert_eq!(
            frame.track_heading_to_world_rad(99.0, 0.2).unwrap(),
            frame.heading_to_world_rad(0.2)
        );
        assert_eq!(
            frame.track_heading_to_world_rad(0.0, f64::NAN),
            Err(Error::NonFinite)
        );
    }

    #[test]
    fn route_frame_turns_headings_through_the_local_tangent() {
        let prior = [
            Point2::new(0.0, 0.0),
            Point2::new(100.0, 0.0),
            Point2::new(100.0, 100.0),
        ];
        let mut vertices = [RouteVertex::default(); 3];
        let route = RouteFrame::build(&prior, &mut vertices).unwrap();
        // In the outer wedge (north-west of the alter course), the tangent is square to the
        // radius from the vertex: 45 degrees half way round.
        let pose = Pose2::try_new(103.0, -3.0, 0.0).unwrap();
        let at = route.track_pose(&pose, None).unwrap();
        assert!((at.tangent_rad - core::f64::consts::FRAC_PI_4).abs() < 1e-12);
        assert!((at.pose.position.along_m - 100.0).abs() < 1e-12);
        let bearing = route
            .track_body_bearing_rad(150.0, &Pose2::try_new(100.0, 50.0, 0.0).unwrap(), 0.1)
            .unwrap();
        assert!((bearing - (0.1 - core::f64::consts::FRAC_PI_2)).abs() < 1e-12);
    }
}
