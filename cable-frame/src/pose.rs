//! Vehicle poses and body-frame offsets in the NED convention.
//!
//! The world frame `F_I` has `x` north and `y` east; headings are measured from north
//! towards east. The body frame `F_B` has `x` forward and `y` to starboard. A pose is the
//! SE(2) transform `H_IB` from body to world:
//!
//! ```text
//! H_IB = [ R(theta)  t ]      R(theta) = [ cos theta  -sin theta ]
//!        [ 0         1 ]                 [ sin theta   cos theta ]
//! ```
//!
//! so that a forward offset at heading 90 degrees points east, as NED requires.

use nalgebra::{Isometry2, Point2, Vector2};

use crate::angle::wrap_angle_rad;
use crate::error::Error;

/// A validated 2-D pose: position north and east in metres, heading from north in radians.
///
/// A `Pose2` cannot hold NaN or infinity: [`Pose2::try_new`] rejects them. Precision is
/// that of `f64`: about 1e-10 m at a million metres from the origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose2 {
    h_ib: Isometry2<f64>,
    /// The heading given, wrapped into `[-pi, pi]`: what [`Self::heading_rad`] returns,
    /// kept so that reading it needs no `atan2` of the rotation.
    heading_rad: f64,
}

impl Pose2 {
    /// A pose at `(x_m, y_m)` (north, east) with heading `heading_rad` from north towards east.
    ///
    /// ```
    /// use cable_frame::{BodyOffset, Pose2};
    /// let pose = Pose2::try_new(10.0, 20.0, core::f64::consts::FRAC_PI_2)?;
    /// // One metre forward while heading east is one metre east.
    /// let p = pose.body_to_world(&BodyOffset::try_new(1.0, 0.0)?);
    /// assert!((p.x - 10.0).abs() < 1e-12 && (p.y - 21.0).abs() < 1e-12);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] when any argument is NaN or infinite.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn try_new(x_m: f64, y_m: f64, heading_rad: f64) -> Result<Self, Error> {
        if !(x_m.is_finite() && y_m.is_finite() && heading_rad.is_finite()) {
            return Err(Error::NonFinite);
        }
        Ok(Self {
            h_ib: Isometry2::new(Vector2::new(x_m, y_m), heading_rad),
            heading_rad: wrap_angle_rad(heading_rad),
        })
    }

    /// North coordinate in metres.
    #[must_use]
    pub fn x_m(&self) -> f64 {
        self.h_ib.translation.vector.x
    }

    /// East coordinate in metres.
    #[must_use]
    pub fn y_m(&self) -> f64 {
        self.h_ib.translation.vector.y
    }

    /// Position as a world point (north, east).
    #[must_use]
    pub fn position(&self) -> Point2<f64> {
        Point2::from(self.h_ib.translation.vector)
    }

    /// Heading in `[-pi, pi]`, from north towards east.
    #[must_use]
    pub fn heading_rad(&self) -> f64 {
        self.heading_rad
    }

    /// The body-to-world transform `H_IB`.
    #[must_use]
    pub fn h_ib(&self) -> &Isometry2<f64> {
        &self.h_ib
    }

    /// The world position of a point given in the body frame: `H_IB t_BB'`.
    #[must_use]
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn body_to_world(&self, offset: &BodyOffset) -> Point2<f64> {
        self.h_ib * Point2::from(offset.vector())
    }
}

/// A validated offset in the body frame: forward and starboard, in metres.
///
/// This is the paper's `t_BB'`, the position of an observed cable section relative to the
/// vehicle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyOffset {
    forward_m: f64,
    starboard_m: f64,
}

impl BodyOffset {
    /// An offset of `forward_m` ahead and `starboard_m` to starboard.
    ///
    /// ```
    /// use cable_frame::BodyOffset;
    /// let o = BodyOffset::try_new(0.5, -0.25)?;
    /// assert_eq!(o.forward_m(), 0.5);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] when either argument is NaN or infinite.
    pub fn try_new(forward_m: f64, starboard_m: f64) -> Result<Self, Error> {
        if !(forward_m.is_finite() && starboard_m.is_finite()) {
            return Err(Error::NonFinite);
        }
        Ok(Self {
            forward_m,
            starboard_m,
        })
    }

    /// The offset at range `r` and bearing `alpha` (from forward towards starboard):
    /// `t_BB' = (r cos alpha, r sin alpha)`.
    ///
    /// ```
    /// use cable_frame::BodyOffset;
    /// let o = BodyOffset::from_range_bearing(2.0, core::f64::consts::FRAC_PI_2)?;
    /// assert!(o.forward_m().abs() < 1e-12 && (o.starboard_m() - 2.0).abs() < 1e-12);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinite input, [`Error::NegativeLength`] for a
    /// negative range.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn from_range_bearing(range_m: f64, bearing_rad: f64) -> Result<Self, Error> {
        if !(range_m.is_finite() && bearing_rad.is_finite()) {
            return Err(Error::NonFinite);
        }
        if range_m < 0.0 {
            return Err(Error::NegativeLength);
        }
        let (sin, cos) = libm::sincos(bearing_rad);
        Self::try_new(range_m * cos, range_m * sin)
    }

    /// Forward component in metres.
    #[must_use]
    pub fn forward_m(&self) -> f64 {
        self.forward_m
    }

    /// Starboard component in metres.
    #[must_use]
    pub fn starboard_m(&self) -> f64 {
        self.starboard_m
    }

    /// The offset as a vector `(forward, starboard)`.
    #[must_use]
    pub fn vector(&self) -> Vector2<f64> {
        Vector2::new(self.forward_m, self.starboard_m)
    }
}
