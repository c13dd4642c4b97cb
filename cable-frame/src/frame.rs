//! The cable-relative frame `F_C`, fitted to a prior route by total least squares.
//!
//! The paper fits "a linear regression through nodes along the cable prior". Regressing
//! `y` on `x` fails for a route that runs due north (every `x` is the same) and is biased
//! for any steep route, so the frame is fitted as the principal axis of the prior points
//! instead (total least squares). With the centroid `c` and the scatter matrix
//!
//! ```text
//! S = sum_i (p_i - c)(p_i - c)^T = [ Sxx Sxy ]
//!                                   [ Sxy Syy ]
//! ```
//!
//! the along axis has the angle `theta = 1/2 atan2(2 Sxy, Sxx - Syy)` from north: the
//! eigenvector of `S`'s largest eigenvalue. Its sign is chosen so that `x_c` grows from the
//! first prior point towards the last (increasing node index). The normal axis `y_c` is the
//! along axis turned by +90 degrees, towards east for a route heading north (NED).
//!
//! The frame's origin is the centroid, so cable-frame coordinates stay small even when the
//! world coordinates are large (UTM northings of millions of metres): `f64` keeps them to
//! about 1e-10 m.

use nalgebra::{Isometry2, Point2, Vector2};

use crate::angle::wrap_angle_rad;
use crate::error::Error;
use crate::pose::{BodyOffset, Pose2};

/// A point in the cable frame: `x_c` along the fitted route, `y_c` normal to it, metres.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct CablePoint {
    /// Along-route coordinate `x_c`, metres.
    pub along_m: f64,
    /// Normal (lateral) coordinate `y_c`, metres, positive to the right of the along axis.
    pub normal_m: f64,
}

impl CablePoint {
    /// A cable-frame point.
    #[must_use]
    pub const fn new(along_m: f64, normal_m: f64) -> Self {
        Self { along_m, normal_m }
    }

    /// True when both coordinates are finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.along_m.is_finite() && self.normal_m.is_finite()
    }
}

/// A vehicle pose expressed in the cable frame.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct CablePose {
    /// Position in the cable frame.
    pub position: CablePoint,
    /// Heading relative to the `x_c` axis, in `[-pi, pi]`, positive towards `+y_c`.
    pub heading_rad: f64,
}

/// The cable frame: the SE(2) transform `H_IC` from cable to world coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CableFrame {
    h_ic: Isometry2<f64>,
    h_ci: Isometry2<f64>,
    /// The angle of `H_IC`'s rotation, rad, kept so that a heading conversion needs no
    /// `atan2` (the frame never changes once built).
    heading_rad: f64,
}

impl CableFrame {
    /// Fits the frame to a prior route given as world points (north, east), in the order
    /// of increasing node index.
    ///
    /// Time O(m) for m points, no allocation.
    ///
    /// ```
    /// use cable_frame::CableFrame;
    /// use nalgebra::Point2;
    /// // A route running due east.
    /// let prior = [Point2::new(5.0, 0.0), Point2::new(5.0, 10.0), Point2::new(5.0, 20.0)];
    /// let frame = CableFrame::fit(&prior)?;
    /// assert!((frame.heading_rad() - core::f64::consts::FRAC_PI_2).abs() < 1e-12);
    /// let c = frame.world_to_cable(&Point2::new(6.0, 20.0));
    /// assert!((c.along_m - 10.0).abs() < 1e-12 && (c.normal_m + 1.0).abs() < 1e-12);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::TooFewPoints`] for fewer than two points, [`Error::NonFinite`] for a NaN
    /// or infinite coordinate, [`Error::CoincidentPoints`] when all points are one point,
    /// [`Error::DoublesBack`] when the points do not advance strictly along the fitted axis.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn fit(prior: &[Point2<f64>]) -> Result<Self, Error> {
        if prior.len() < 2 {
            return Err(Error::TooFewPoints);
        }
        if prior.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
            return Err(Error::NonFinite);
        }
        let count = prior.len() as f64;
        let sum = prior.iter().fold(Vector2::zeros(), |acc, p| acc + p.coords);
        let centroid = sum / count;
        let (sxx, sxy, syy) = prior.iter().fold((0.0, 0.0, 0.0), |(xx, xy, yy), p| {
            let d = p.coords - centroid;
            (xx + d.x * d.x, xy + d.x * d.y, yy + d.y * d.y)
        });
        // Coincidence is judged relative to the coordinates' magnitude: the points may be
        // far from the world origin, where rounding alone spreads them a little.
        let scale = prior
            .iter()
            .fold(0.0_f64, |m, p| m.max(p.x.abs()).max(p.y.abs()))
            .max(1.0);
        let spread = sxx + syy;
        if !spread.is_finite() {
            return Err(Error::NonFinite);
        }
        if spread <= count * (1e-12 * scale) * (1e-12 * scale) {
            return Err(Error::CoincidentPoints);
        }
        let mut theta = 0.5 * libm::atan2(2.0 * sxy, sxx - syy);
        let axis = Vector2::new(libm::cos(theta), libm::sin(theta));
        let (first, last) = match (prior.first(), prior.last()) {
            (Some(f), Some(l)) => (f, l),
            _ => return Err(Error::TooFewPoints),
        };
        if (last.coords - first.coords).dot(&axis) < 0.0 {
            theta += core::f64::consts::PI;
        }
        let frame = Self::from_h_ic(Isometry2::new(centroid, wrap_angle_rad(theta)));
        frame.check_advances(prior)?;
        Ok(frame)
    }

    /// Checks that `prior` advances strictly along `x_c` in this frame.
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::DoublesBack`].
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn check_advances(&self, prior: &[Point2<f64>]) -> Result<(), Error> {
        let mut previous = f64::NEG_INFINITY;
        for (index, p) in prior.iter().enumerate() {
            let along = self.world_to_cable(p).along_m;
            if !along.is_finite() {
                return Err(Error::NonFinite);
            }
            if along <= previous {
                return Err(Error::DoublesBack { index });
            }
            previous = along;
        }
        Ok(())
    }

    /// The world frame itself: origin at the world origin, `x_c` north, `y_c` east (what
    /// [`Self::try_from_origin_heading`] gives for the origin and heading 0), for `const`
    /// contexts.
    ///
    /// ```
    /// use cable_frame::CableFrame;
    /// use nalgebra::Point2;
    /// let built = CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), 0.0)?;
    /// assert_eq!(CableFrame::IDENTITY, built);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    pub const IDENTITY: Self = {
        let identity = Isometry2::from_parts(
            nalgebra::Translation2::new(0.0, 0.0),
            nalgebra::UnitComplex::new_unchecked(nalgebra::Complex::new(1.0, 0.0)),
        );
        Self {
            h_ic: identity,
            h_ci: identity,
            // The angle of the rotation (1, 0).
            heading_rad: 0.0,
        }
    };

    /// A frame with the given origin (north, east) and along-axis heading, for when the
    /// frame is known rather than fitted (a follow-up survey, a test).
    ///
    /// ```
    /// use cable_frame::CableFrame;
    /// use nalgebra::Point2;
    /// let frame = CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), 0.0)?;
    /// assert_eq!(frame.world_to_cable(&Point2::new(3.0, 4.0)).normal_m, 4.0);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinite input.
    pub fn try_from_origin_heading(origin: Point2<f64>, heading_rad: f64) -> Result<Self, Error> {
        let pose = Pose2::try_new(origin.x, origin.y, heading_rad)?;
        Ok(Self::from_h_ic(*pose.h_ib()))
    }

    /// The frame of the cable-to-world transform `h_ic`, its inverse and its angle.
    fn from_h_ic(h_ic: Isometry2<f64>) -> Self {
        Self {
            h_ic,
            h_ci: h_ic.inverse(),
            heading_rad: h_ic.rotation.angle(),
        }
    }

    /// The cable-to-world transform `H_IC`.
    #[must_use]
    pub fn h_ic(&self) -> &Isometry2<f64> {
        &self.h_ic
    }

    /// The world-to-cable transform `H_CI = H_IC^-1 = [R^T, -R^T t; 0, 1]`.
    #[must_use]
    pub fn h_ci(&self) -> &Isometry2<f64> {
        &self.h_ci
    }

    /// The frame origin in the world (the prior's centroid when fitted).
    #[must_use]
    pub fn origin(&self) -> Point2<f64> {
        Point2::from(self.h_ic.translation.vector)
    }

    /// Heading of the `x_c` axis from north towards east, in `[-pi, pi]`.
    #[must_use]
    pub fn heading_rad(&self) -> f64 {
        self.heading_rad
    }

    /// Unit vector of the `x_c` axis in world coordinates.
    #[must_use]
    pub fn along_axis(&self) -> Vector2<f64> {
        self.h_ic.rotation * Vector2::x()
    }

    /// Unit vector of the `y_c` axis in world coordinates (`x_c` turned +90 degrees).
    #[must_use]
    pub fn normal_axis(&self) -> Vector2<f64> {
        self.h_ic.rotation * Vector2::y()
    }

    /// World point to cable frame: `t_C = H_CI t_I`.
    #[must_use]
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn world_to_cable(&self, world: &Point2<f64>) -> CablePoint {
        let c = self.h_ci * world;
        CablePoint::new(c.x, c.y)
    }

    /// Cable-frame point to world: `t_I = H_IC t_C`.
    #[must_use]
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn cable_to_world(&self, cable: &CablePoint) -> Point2<f64> {
        self.h_ic * Point2::new(cable.along_m, cable.normal_m)
    }

    /// A vehicle pose in the cable frame: position `H_CI t_IB`, heading relative to `x_c`.
    #[must_use]
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn pose_to_cable(&self, pose: &Pose2) -> CablePose {
        CablePose {
            position: self.world_to_cable(&pose.position()),
            heading_rad: self.heading_to_cable_rad(pose.heading_rad()),
        }
    }

    /// The paper's observation projection `t_CB' = H_CI H_IB t_BB'`: where a detection seen
    /// at body offset `offset` from a vehicle at `pose` lies in the cable frame.
    ///
    /// ```
    /// use cable_frame::{BodyOffset, CableFrame, Pose2};
    /// use nalgebra::Point2;
    /// let frame = CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), 0.0)?;
    /// // Heading east, a cable 2 m to starboard lies 2 m south: x_c = -2.
    /// let pose = Pose2::try_new(0.0, 0.0, core::f64::consts::FRAC_PI_2)?;
    /// let c = frame.project_detection(&pose, &BodyOffset::try_new(0.0, 2.0)?);
    /// assert!((c.along_m + 2.0).abs() < 1e-12 && c.normal_m.abs() < 1e-12);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    #[must_use]
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn project_detection(&self, pose: &Pose2, offset: &BodyOffset) -> CablePoint {
        let c = self.h_ci * pose.h_ib() * Point2::from(offset.vector());
        CablePoint::new(c.x, c.y)
    }

    /// A world heading (from north) as an angle relative to `x_c`, in `[-pi, pi]`.
    #[must_use]
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn heading_to_cable_rad(&self, world_heading_rad: f64) -> f64 {
        wrap_angle_rad(world_heading_rad - self.heading_rad())
    }

    /// An angle relative to `x_c` as a world heading from north, in `[-pi, pi]`.
    #[must_use]
    pub fn heading_to_world_rad(&self, cable_heading_rad: f64) -> f64 {
        wrap_angle_rad(cable_heading_rad + self.heading_rad())
    }

    /// The bearing relative to `x_c` of a line seen at `body_bearing_rad` (from forward
    /// towards starboard) by a vehicle at `pose`.
    #[must_use]
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn body_bearing_to_cable_rad(&self, pose: &Pose2, body_bearing_rad: f64) -> f64 {
        self.heading_to_cable_rad(pose.heading_rad() + body_bearing_rad)
    }
}
