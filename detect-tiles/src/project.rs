//! A body-frame observation into the cable frame, and the cable-following waypoint.
//!
//! The position goes through the paper's chain `t_CB' = H_CI H_IB t_BB'`
//! ([`CableFrame::project_detection`]) with `H_IB` the vehicle pose **at the moment the
//! image was taken**: the classifier's result arrives one processing period later, when the
//! vehicle has moved on, and projecting with the current pose would misplace the cable by
//! the distance travelled meanwhile.
//!
//! The bearing is the body bearing `alpha` turned into the cable frame,
//! `beta = theta_B + alpha - theta_C` (vehicle heading `theta_B`, cable frame heading
//! `theta_C`). A fitted line has no head or tail, so `beta` and `beta + pi` describe the
//! same cable; the one kept is the one whose direction has a non-negative component along
//! the survey direction on `x_c`: `cos(beta) >= 0` when surveying towards increasing `x_c`,
//! `cos(beta) <= 0` towards decreasing `x_c`. The waypoint then lies ahead along the
//! survey, as cable following needs.
//!
//! Precision: the conversion from the detector's `f32` to `f64` happens here; the
//! projection itself is `f64` (see `cable-frame`), so it adds no error beyond the `f32`
//! observation's (about `1e-7` m per metre of offset).

use cable_frame::{BodyOffset, CableFrame, CablePoint, Pose2, wrap_angle_rad};
use core::f64::consts::{FRAC_PI_2, PI};
use nalgebra::Point2;

use crate::error::Error;
use crate::fit::{BodyObservation, FitQuality};

/// The direction in which the survey runs along the cable frame's `x_c` axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum SurveyDirection {
    /// Towards increasing `x_c` (increasing prior node index).
    Increasing,
    /// Towards decreasing `x_c` (a follow-up survey run back along the route).
    Decreasing,
}

impl SurveyDirection {
    /// `+1` for [`SurveyDirection::Increasing`], `-1` for [`SurveyDirection::Decreasing`].
    #[must_use]
    pub fn sign(self) -> f64 {
        match self {
            Self::Increasing => 1.0,
            Self::Decreasing => -1.0,
        }
    }

    /// The angle of the survey direction relative to `+x_c`: `0` or `pi`.
    #[must_use]
    pub fn angle_rad(self) -> f64 {
        match self {
            Self::Increasing => 0.0,
            Self::Decreasing => PI,
        }
    }

    /// The opposite direction.
    #[must_use]
    pub fn reversed(self) -> Self {
        match self {
            Self::Increasing => Self::Decreasing,
            Self::Decreasing => Self::Increasing,
        }
    }
}

/// A cable observation in the cable frame: the paper's `(x_obs, y_obs, beta_obs)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CableObservation {
    position: CablePoint,
    bearing_rad: f64,
    direction: SurveyDirection,
    quality: FitQuality,
}

impl CableObservation {
    /// An observation from its parts, for when it does not come from tiles (a simulator, a
    /// test). The bearing is reduced modulo `pi` to the direction that points along
    /// `direction`, as [`BodyObservation::to_cable`] does.
    ///
    /// ```
    /// use cable_frame::CablePoint;
    /// use cable_detect_tiles::{CableObservation, FitQuality, SurveyDirection};
    /// let quality = FitQuality { tiles: 3, rms_residual_m: 0.0, eigen_ratio: 0.0 };
    /// // A line at 170 degrees is the same line as one at -10 degrees.
    /// let obs = CableObservation::try_new(
    ///     CablePoint::new(4.0, 1.0),
    ///     170f64.to_radians(),
    ///     SurveyDirection::Increasing,
    ///     quality,
    /// )?;
    /// assert!((obs.bearing_rad() + 10f64.to_radians()).abs() < 1e-12);
    /// # Ok::<(), cable_detect_tiles::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite coordinate or bearing.
    pub fn try_new(
        position: CablePoint,
        bearing_rad: f64,
        direction: SurveyDirection,
        quality: FitQuality,
    ) -> Result<Self, Error> {
        if !(position.is_finite() && bearing_rad.is_finite()) {
            return Err(Error::NonFinite);
        }
        Ok(Self {
            position,
            bearing_rad: along_survey_rad(bearing_rad, direction),
            direction,
            quality,
        })
    }

    /// `(x_obs, y_obs)`: where the cable was seen, in the cable frame.
    #[must_use]
    pub fn position(&self) -> CablePoint {
        self.position
    }

    /// `beta_obs`: the cable's direction relative to `+x_c`, in `[-pi, pi]`, positive
    /// towards `+y_c`, chosen to point along the survey direction.
    #[must_use]
    pub fn bearing_rad(&self) -> f64 {
        self.bearing_rad
    }

    /// The bearing relative to the survey direction, in `(-pi/2, pi/2]` (up to rounding at
    /// the ends): `beta_obs` for an increasing survey, `beta_obs - pi` (wrapped) for a
    /// decreasing one.
    #[must_use]
    pub fn deviation_from_survey_rad(&self) -> f64 {
        wrap_angle_rad(self.bearing_rad - self.direction.angle_rad())
    }

    /// The survey direction the bearing was resolved towards.
    #[must_use]
    pub fn direction(&self) -> SurveyDirection {
        self.direction
    }

    /// The line-fit quality of the detection.
    #[must_use]
    pub fn quality(&self) -> FitQuality {
        self.quality
    }

    /// The cable-following waypoint `L_wp` ahead along the observed cable:
    ///
    /// ```text
    /// x_wp = x_obs + L_wp cos(beta_obs)
    /// y_wp = y_obs + L_wp sin(beta_obs)
    /// ```
    ///
    /// ```
    /// use cable_frame::CablePoint;
    /// use cable_detect_tiles::{CableObservation, FitQuality, SurveyDirection};
    /// let quality = FitQuality { tiles: 3, rms_residual_m: 0.0, eigen_ratio: 0.0 };
    /// let obs = CableObservation::try_new(
    ///     CablePoint::new(4.0, 1.0), 0.0, SurveyDirection::Increasing, quality,
    /// )?;
    /// let wp = obs.waypoint(6.0)?;
    /// assert_eq!((wp.along_m, wp.normal_m), (10.0, 1.0));
    /// # Ok::<(), cable_detect_tiles::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite `look_ahead_m`,
    /// [`Error::NonPositiveLookAhead`] for one at or below zero.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn waypoint(&self, look_ahead_m: f64) -> Result<CablePoint, Error> {
        waypoint(self.position, self.bearing_rad, look_ahead_m)
    }
}

impl BodyObservation {
    /// Projects the observation into the cable frame with the vehicle pose at which the
    /// image was taken, resolving the line's direction towards the survey direction.
    ///
    /// ```
    /// use cable_frame::{CableFrame, Pose2};
    /// use cable_detect_tiles::{Camera, Detection, DetectorConfig, SurveyDirection, TileGrid};
    /// use nalgebra::Point2;
    /// let camera = Camera::try_new(1.0, 1.0, 2.0)?;
    /// let config = DetectorConfig::for_camera::<3>(&camera);
    /// let grid = TileGrid::<3>::from_tiles(&[(0, 1), (1, 1), (2, 1)])?;
    /// let Detection::Line(obs) = config.detect(&camera, &grid) else { panic!() };
    /// // Frame along north; the vehicle heads south, on the route.
    /// let frame = CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), 0.0)?;
    /// let pose = Pose2::try_new(5.0, 0.0, core::f64::consts::PI)?;
    /// let cable = obs.to_cable(&frame, &pose, SurveyDirection::Increasing);
    /// // The cable runs along x_c; resolved towards increasing x_c even though the
    /// // vehicle faces the other way.
    /// assert!(cable.bearing_rad().abs() < 1e-6);
    /// assert!((cable.position().along_m - 5.0).abs() < 1e-6);
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    #[must_use]
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn to_cable(
        &self,
        frame: &CableFrame,
        pose_at_image: &Pose2,
        direction: SurveyDirection,
    ) -> CableObservation {
        let forward_m = f64::from(self.position.forward_m);
        let starboard_m = f64::from(self.position.starboard_m);
        let position = match BodyOffset::try_new(forward_m, starboard_m) {
            Ok(offset) => frame.project_detection(pose_at_image, &offset),
            // Unreachable: a BodyObservation holds only finite values. The same product
            // without the check keeps this function total without a panic path.
            Err(_) => {
                let c = frame.h_ci() * pose_at_image.h_ib() * Point2::new(forward_m, starboard_m);
                CablePoint::new(c.x, c.y)
            }
        };
        let raw_rad = frame.body_bearing_to_cable_rad(pose_at_image, f64::from(self.bearing_rad));
        CableObservation {
            position,
            bearing_rad: along_survey_rad(raw_rad, direction),
            direction,
            quality: self.quality,
        }
    }
}

/// `value` rounded to the nearest `f32`.
fn narrow(value: f64) -> f32 {
    value as f32
}

/// The cable-following waypoint (the paper's Eqs. 4 and 5): `look_ahead_m` (`L_wp`) from
/// `start` along the bearing `bearing_rad` in the cable frame,
///
/// ```text
/// x_wp = x_obs + L_wp cos(beta)
/// y_wp = y_obs + L_wp sin(beta)
/// ```
///
/// [`CableObservation::waypoint`] calls it with the observed bearing; a tracker that fuses
/// the observed bearing with the route's calls it with the fused one.
///
/// The offset `L_wp (cos beta, sin beta)` is computed in `f32` (the bearing wrapped into
/// `[-pi, pi]` first, then rounded), and added to `start` in `f64`: cable-frame positions
/// can be large, the offset is a few metres. The waypoint is then within `3e-7 L_wp` of the
/// `f64` one (the test `waypoint_in_single_precision_is_within_its_bound` finds at most
/// 9.2e-7 m for `L_wp = 6 m` over bearings of two turns either way, `1.5e-7 L_wp`).
///
/// ```
/// use cable_frame::CablePoint;
/// let wp = cable_detect_tiles::waypoint(CablePoint::new(4.0, 1.0), 0.0, 6.0)?;
/// assert_eq!((wp.along_m, wp.normal_m), (10.0, 1.0));
/// # Ok::<(), cable_detect_tiles::Error>(())
/// ```
///
/// # Errors
/// [`Error::NonFinite`] for a NaN or infinite `look_ahead_m`, or a waypoint that overflows;
/// [`Error::NonPositiveLookAhead`] for a look-ahead at or below zero.
#[cfg_attr(feature = "no-panic", no_panic::no_panic)]
pub fn waypoint(
    start: CablePoint,
    bearing_rad: f64,
    look_ahead_m: f64,
) -> Result<CablePoint, Error> {
    if !look_ahead_m.is_finite() {
        return Err(Error::NonFinite);
    }
    if look_ahead_m <= 0.0 {
        return Err(Error::NonPositiveLookAhead);
    }
    let (sin, cos) = libm::sincosf(narrow(wrap_angle_rad(bearing_rad)));
    let waypoint = CablePoint::new(
        start.along_m + look_ahead_m * f64::from(cos),
        start.normal_m + look_ahead_m * f64::from(sin),
    );
    // A huge look-ahead far from the origin could overflow.
    if waypoint.is_finite() {
        Ok(waypoint)
    } else {
        Err(Error::NonFinite)
    }
}

/// Of the line directions `beta` and `beta + pi`, the one with a non-negative component
/// along `direction`, as an angle from `+x_c` in `[-pi, pi]`.
fn along_survey_rad(bearing_rad: f64, direction: SurveyDirection) -> f64 {
    let survey_rad = direction.angle_rad();
    let mut deviation = wrap_angle_rad(bearing_rad - survey_rad);
    if deviation > FRAC_PI_2 {
        deviation -= PI;
    } else if deviation <= -FRAC_PI_2 {
        deviation += PI;
    }
    wrap_angle_rad(survey_rad + deviation)
}
