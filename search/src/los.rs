//! Line-of-Sight (LOS) path following along a straight segment, and its integral form (ILOS).
//!
//! Sources: T. I. Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*,
//! 2nd ed., Wiley 2021, ch. 12 "Guidance systems" (lookahead-based steering), the
//! Marine Systems Simulator (MSS) guidance functions `LOSchi` (LOS course) and `ILOSpsi`
//! (integral LOS heading, after E. Børhaug, A. Pavlov and K. Y. Pettersen, "Integral LOS
//! control for path following of underactuated marine surface vessels in the presence of
//! constant ocean currents", IEEE CDC 2008). The paper follows its look-ahead segment with
//! "a Line-of-sight (LOS) method [Fossen 2011]"; these are that method's equations,
//! re-derived here, not copied.
//!
//! # Frame and signs
//!
//! Everything is planar in a right-handed NED-like frame: the first axis "north" (here the
//! cable frame's `x_c`), the second "east" (`y_c`), angles measured from the first axis
//! towards the second. The cable frame is such a frame, so the same maths serves world
//! (NED) and cable coordinates; the tracker works in the cable frame and turns the result
//! into a world heading with `CableFrame::heading_to_world_rad`.
//!
//! For the segment from `p_k = (x_k, y_k)` to `p_{k+1}` the path-tangential angle is
//!
//! ```text
//! pi_p = atan2(y_{k+1} - y_k, x_{k+1} - x_k)
//! ```
//!
//! and the along-track and cross-track errors of the vehicle at `(x, y)` are
//!
//! ```text
//! s   =  (x - x_k) cos(pi_p) + (y - y_k) sin(pi_p)      (along the path from p_k)
//! y_e = -(x - x_k) sin(pi_p) + (y - y_k) cos(pi_p)      (cross-track, e below)
//! ```
//!
//! `e > 0` means the vehicle is to **starboard** (the right) of the path direction.
//!
//! # LOS (course), [`Los`]
//!
//! ```text
//! chi_d = pi_p - atan(e / Delta),      Delta > 0 the lookahead distance
//! ```
//!
//! aims at the point `Delta` ahead of the vehicle's projection on the path: a vehicle to
//! starboard (`e > 0`) turns to port. Used as a *course* (direction of velocity over
//! ground) command it drives `e` to zero whatever the current, because the current is part
//! of the course. Used as a *heading* command on a vehicle that only measures heading, a
//! constant cross current `V_c` (positive towards starboard of the path) leaves an offset.
//! With the kinematics `e' = U sin(psi - pi_p) + V_c` and `psi = chi_d`:
//!
//! ```text
//! e' = -U e / sqrt(Delta^2 + e^2) + V_c = 0   =>   e_ss = Delta V_c / sqrt(U^2 - V_c^2)
//! ```
//!
//! (for `|V_c| < U`; the vehicle cannot hold the path otherwise).
//!
//! # ILOS (heading), [`Ilos`]
//!
//! ```text
//! psi_d     = pi_p - atan((e + kappa e_int) / Delta)
//! d e_int/dt = Delta e / (Delta^2 + (e + kappa e_int)^2)
//! ```
//!
//! This is the MSS `ILOSpsi` / Børhaug form (checked against the MSS documentation). The
//! integral makes the vehicle crab into the current: at equilibrium `e = 0` and
//! `kappa e_int = Delta V_c / sqrt(U^2 - V_c^2)`, so the heading offsets by
//! `asin(V_c / U)`. Units: `Delta e / (Delta^2 + ...)` is dimensionless, so `e_int` is in
//! seconds, `kappa` in m/s, and `kappa e_int` is a length (the "virtual cross-track
//! offset" the integral adds). Linearised about `e = 0` with `psi = psi_d`:
//!
//! ```text
//! e'' + (U / Delta) e' + (U kappa / Delta^2) e = 0,   zeta = sqrt(U / kappa) / 2
//! ```
//!
//! so `kappa = U / 4` is critically damped, smaller is over-damped (slow), larger rings.
//!
//! The denominator already slows integration when `|e|` is large (Børhaug's built-in
//! anti-windup), but a long period off the path could still wind the integral up, so it is
//! also clamped: `|kappa e_int| <= Delta tan(crab_max)`, i.e. the integral can never ask
//! for more than `crab_max` of crab angle (1.2 rad, about 69 degrees, by default, enough
//! for a current of 93 % of the speed). The state is integrated with explicit Euler at the
//! caller's time step, after `psi_d` has been computed from the current state (as MSS does).
//!
//! # Scalars
//!
//! Positions, the track errors `s` and `e` and the integral `e_int` are `f64`: positions
//! are cable-frame coordinates that reach 1e5 m on a 100 km route, where `f32` resolves
//! only about 8 mm, and a segment may be as long. The steering angle and the integral's
//! rate are dimensionless functions of small relative quantities,
//!
//! ```text
//! atan((e + kappa e_int) / Delta),      Delta e / (Delta^2 + (e + kappa e_int)^2)
//! ```
//!
//! and are computed in `f32` from the `f64` errors ([`steering_rad`], [`integral_rate`]):
//! an FPU of single precision only (a Cortex-M4F) does each `f32` operation in one
//! instruction and each `f64` one in a library call of about 70. The ratio rounds to a
//! relative 6e-8 and `atanf` is accurate to about an ulp of its result, so the angle
//! differs from the `f64` one by less than 3e-7 rad (the test
//! `single_precision_steering_is_within_its_bound` finds at most 8.6e-8 rad over offsets
//! from 1e-6 m to 1e6 m and lookaheads from 0.1 m to 100 m), far below what a vehicle can
//! steer.

use cable_frame::{CablePoint, wrap_angle_rad};

use crate::clamp::clamp_f64;
use crate::error::Error;

/// Shortest segment accepted, m: below it the path direction is numerically meaningless.
pub const MIN_SEGMENT_M: f64 = 1e-6;

/// A straight path segment from `start` (`p_k`) to `end` (`p_{k+1}`), with its
/// path-tangential angle `pi_p` precomputed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathSegment {
    start: CablePoint,
    end: CablePoint,
    length_m: f64,
    angle_rad: f64,
    cos: f64,
    sin: f64,
}

impl PathSegment {
    /// The segment from `start` to `end`.
    ///
    /// ```
    /// use cable_frame::CablePoint;
    /// use cable_search::PathSegment;
    /// let seg = PathSegment::try_new(CablePoint::new(0.0, 0.0), CablePoint::new(0.0, 10.0))?;
    /// assert!((seg.path_angle_rad() - core::f64::consts::FRAC_PI_2).abs() < 1e-15);
    /// assert_eq!(seg.length_m(), 10.0);
    /// # Ok::<(), cable_search::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite coordinate (or a length that overflows),
    /// [`Error::DegenerateSegment`] when the points are closer than [`MIN_SEGMENT_M`].
    pub fn try_new(start: CablePoint, end: CablePoint) -> Result<Self, Error> {
        if !(start.is_finite() && end.is_finite()) {
            return Err(Error::NonFinite);
        }
        let dx = end.along_m - start.along_m;
        let dy = end.normal_m - start.normal_m;
        let length_m = libm::hypot(dx, dy);
        if !length_m.is_finite() {
            return Err(Error::NonFinite);
        }
        // `atan2` is within [-pi, pi], which the wrap leaves as it is.
        Self::try_with_direction(start, end, length_m, libm::atan2(dy, dx))
    }

    /// The segment from `start` to `end` where `end` was made as `start + length_m (cos
    /// angle_rad, sin angle_rad)`: the length and the path angle are taken as given instead
    /// of recomputed (no `hypot`, no `atan2`), and the direction is `(end - start) /
    /// length_m`. How far they may be from those [`Self::try_new`] computes is up to the
    /// caller: for the tracker's follow segment, whose end is the waypoint `L_wp (cos beta,
    /// sin beta)` in `f32` from the observation, the angle is within
    /// [`DIRECTION_F32_TOLERANCE_RAD`] and the length within [`LENGTH_F32_TOLERANCE`]
    /// `L_wp` of them, tested (the `f32` offset's rounding).
    ///
    /// ```
    /// use cable_frame::CablePoint;
    /// use cable_search::PathSegment;
    /// let start = CablePoint::new(10.0, 2.0);
    /// let beta = 0.3_f64;
    /// let end = CablePoint::new(10.0 + 5.0 * beta.cos(), 2.0 + 5.0 * beta.sin());
    /// let seg = PathSegment::try_with_direction(start, end, 5.0, beta)?;
    /// let exact = PathSegment::try_new(start, end)?;
    /// assert!((seg.path_angle_rad() - exact.path_angle_rad()).abs() < 1e-12);
    /// assert!((seg.length_m() - exact.length_m()).abs() < 1e-12);
    /// # Ok::<(), cable_search::Error>(())
    /// ```
    ///
    /// # Errors
    /// Those of [`Self::try_new`] (on `length_m`), and [`Error::NonFinite`] for a NaN or
    /// infinite `angle_rad`.
    pub fn try_with_direction(
        start: CablePoint,
        end: CablePoint,
        length_m: f64,
        angle_rad: f64,
    ) -> Result<Self, Error> {
        if !(start.is_finite() && end.is_finite() && length_m.is_finite() && angle_rad.is_finite())
        {
            return Err(Error::NonFinite);
        }
        if length_m < MIN_SEGMENT_M {
            return Err(Error::DegenerateSegment);
        }
        Ok(Self {
            start,
            end,
            length_m,
            angle_rad: wrap_angle_rad(angle_rad),
            cos: (end.along_m - start.along_m) / length_m,
            sin: (end.normal_m - start.normal_m) / length_m,
        })
    }

    /// `p_k`.
    #[must_use]
    pub fn start(&self) -> CablePoint {
        self.start
    }

    /// `p_{k+1}`.
    #[must_use]
    pub fn end(&self) -> CablePoint {
        self.end
    }

    /// `|p_{k+1} - p_k|`, m.
    #[must_use]
    pub fn length_m(&self) -> f64 {
        self.length_m
    }

    /// The path-tangential angle `pi_p`, rad, in `[-pi, pi]`.
    #[must_use]
    pub fn path_angle_rad(&self) -> f64 {
        self.angle_rad
    }

    /// Along-track `s` and cross-track `e` of `position` (see the module docs), m.
    /// Non-finite positions give non-finite results; the steering calls check first.
    #[must_use]
    pub fn track_errors(&self, position: CablePoint) -> TrackErrors {
        let (dx, dy) = self.offset_m(position);
        TrackErrors {
            along_track_m: self.along_track_of_m(dx, dy),
            cross_track_m: -dx * self.sin + dy * self.cos,
        }
    }

    /// `position - p_k`, m.
    fn offset_m(&self, position: CablePoint) -> (f64, f64) {
        (
            position.along_m - self.start.along_m,
            position.normal_m - self.start.normal_m,
        )
    }

    /// `s = dx cos(pi_p) + dy sin(pi_p)` of the offset `(dx, dy)` from `p_k`, m.
    fn along_track_of_m(&self, dx: f64, dy: f64) -> f64 {
        dx * self.cos + dy * self.sin
    }

    /// `length - s`: the along-track distance from `position` still to go to `p_{k+1}`, m
    /// (negative once past it); the [`LosOutput::remaining_m`] of a steering call, without
    /// steering.
    ///
    /// ```
    /// use cable_frame::CablePoint;
    /// use cable_search::PathSegment;
    /// let path = PathSegment::try_new(CablePoint::new(0.0, 0.0), CablePoint::new(10.0, 0.0))?;
    /// assert_eq!(path.remaining_m(CablePoint::new(4.0, 3.0)), 6.0);
    /// # Ok::<(), cable_search::Error>(())
    /// ```
    #[must_use]
    pub fn remaining_m(&self, position: CablePoint) -> f64 {
        // Only the `s` of `track_errors` (the same bits), not its `e`.
        let (dx, dy) = self.offset_m(position);
        self.length_m - self.along_track_of_m(dx, dy)
    }
}

/// The vehicle's position relative to a [`PathSegment`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackErrors {
    /// `s`: distance along the path from `p_k`, m (negative before `p_k`).
    pub along_track_m: f64,
    /// `e`: cross-track error, m, positive to starboard of the path direction.
    pub cross_track_m: f64,
}

/// What one LOS / ILOS step returns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LosOutput {
    /// The desired course (LOS) or heading (ILOS), rad, in `[-pi, pi]`, in the frame of
    /// the segment (relative to `x_c` for cable-frame segments).
    pub desired_rad: f64,
    /// `pi_p`, rad.
    pub path_angle_rad: f64,
    /// `s`, m.
    pub along_track_m: f64,
    /// `e`, m, positive to starboard.
    pub cross_track_m: f64,
    /// `length - s`: along-track distance still to go to `p_{k+1}`, m (negative once
    /// past it).
    pub remaining_m: f64,
}

fn check_lookahead(lookahead_m: f64) -> Result<(), Error> {
    if lookahead_m.is_nan() || lookahead_m.is_infinite() {
        return Err(Error::NonFinite);
    }
    if lookahead_m <= 0.0 {
        return Err(Error::InvalidLookahead);
    }
    Ok(())
}

/// Stateless lookahead-based LOS steering, `chi_d = pi_p - atan(e / Delta)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Los {
    lookahead_m: f64,
}

impl Los {
    /// LOS with lookahead distance `Delta = lookahead_m`.
    ///
    /// ```
    /// use cable_frame::CablePoint;
    /// use cable_search::{Los, PathSegment};
    /// let los = Los::try_new(5.0)?;
    /// let seg = PathSegment::try_new(CablePoint::new(0.0, 0.0), CablePoint::new(100.0, 0.0))?;
    /// // 5 m to starboard of a path along x_c: steer 45 degrees to port (the angle is
    /// // computed in f32, module docs "Scalars").
    /// let out = los.steer(&seg, CablePoint::new(10.0, 5.0))?;
    /// let tolerance = cable_search::los::STEERING_F32_TOLERANCE_RAD;
    /// assert!((out.desired_rad + core::f64::consts::FRAC_PI_4).abs() < tolerance);
    /// assert_eq!(out.cross_track_m, 5.0);
    /// # Ok::<(), cable_search::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN / infinity, [`Error::InvalidLookahead`] unless
    /// `lookahead_m > 0`.
    pub fn try_new(lookahead_m: f64) -> Result<Self, Error> {
        check_lookahead(lookahead_m)?;
        Ok(Self { lookahead_m })
    }

    /// `Delta`, m.
    #[must_use]
    pub fn lookahead_m(&self) -> f64 {
        self.lookahead_m
    }

    /// The desired course for a vehicle at `position` following `path`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] when `position` is NaN or infinite.
    pub fn steer(&self, path: &PathSegment, position: CablePoint) -> Result<LosOutput, Error> {
        if !position.is_finite() {
            return Err(Error::NonFinite);
        }
        let errors = path.track_errors(position);
        Ok(output(path, errors, errors.cross_track_m, self.lookahead_m))
    }
}

/// Largest difference between the path angle of a follow segment made by
/// [`PathSegment::try_with_direction`] from a waypoint offset `L (cos beta, sin beta)` in
/// `f32` and the `atan2` of that offset ([`PathSegment::try_new`]), rad: `beta`'s rounding
/// to `f32` (half an ulp, at most 1.2e-7 rad below `pi`) and `sincosf`'s error (an ulp of
/// each, 6e-8 relative), with margin. The same budget as [`STEERING_F32_TOLERANCE_RAD`].
pub const DIRECTION_F32_TOLERANCE_RAD: f64 = 3e-7;

/// Largest relative difference between the length `L` of such a segment and the `hypot`
/// of its offset: `|(cos, sin)|` of `f32` values is 1 within a few `f32` ulps (6e-8 each),
/// with margin.
pub const LENGTH_F32_TOLERANCE: f64 = 3e-7;

/// Largest difference between [`steering_rad`] and the same angle in `f64`, rad: the
/// ratio's rounding to `f32` (a relative 2^-24, which moves `atan` by at most half that,
/// 3e-8 rad) plus `atanf`'s own error (about one ulp of a result below `pi/2`, 1.2e-7 rad),
/// with margin.
pub const STEERING_F32_TOLERANCE_RAD: f64 = 3e-7;

/// The steering correction `atan(offset / Delta)`, rad, in `(-pi/2, pi/2)` (module docs,
/// "Scalars": computed in `f32`, within [`STEERING_F32_TOLERANCE_RAD`] of the `f64` angle).
///
/// `atan` of a ratio, not `atan2`: the lookahead is positive, so the correction stays in
/// `(-pi/2, pi/2)` and the vehicle never turns its back on the path direction. An offset
/// beyond the `f32` range rounds to infinity, whose `atan` is `pi/2`, as the `f64` angle
/// of so large a ratio is; NaN stays NaN. The ratio itself is taken in `f64`: a lookahead
/// below the `f32` range would round to zero and make `0 / 0` of a zero offset (found by the
/// tracker's fuzz target with a lookahead of 3e-306 m).
#[must_use]
pub fn steering_rad(steer_offset_m: f64, delta_m: f64) -> f64 {
    atan_f32(steer_offset_m / delta_m)
}

/// `atan(ratio)`, rad, in `[-pi/2, pi/2]`, computed in `f32`: the ratio rounded to `f32`
/// (infinite beyond its range, where `atan` is `pi/2` to within the tolerance), then
/// `atanf`. Within [`STEERING_F32_TOLERANCE_RAD`] of the `f64` `atan` (its docs give the
/// budget); NaN stays NaN.
#[must_use]
pub(crate) fn atan_f32(ratio: f64) -> f64 {
    f64::from(libm::atanf(narrow(ratio)))
}

/// The ILOS integral's rate `Delta e / (Delta^2 + offset^2)` (dimensionless), computed in
/// `f32` (module docs, "Scalars"): its relative error is a few `f32` ulps, about 1e-7 of a
/// rate of at most 1/2.
#[must_use]
pub fn integral_rate(cross_track_m: f64, steer_offset_m: f64, delta_m: f64) -> f64 {
    let (e, offset, delta) = (
        narrow(cross_track_m),
        narrow(steer_offset_m),
        narrow(delta_m),
    );
    f64::from(delta * e / (delta * delta + offset * offset))
}

/// `value` rounded to the nearest `f32` (infinite beyond its range).
fn narrow(value: f64) -> f32 {
    value as f32
}

fn output(path: &PathSegment, errors: TrackErrors, steer_offset_m: f64, delta_m: f64) -> LosOutput {
    let correction = steering_rad(steer_offset_m, delta_m);
    LosOutput {
        desired_rad: wrap_angle_rad(path.angle_rad - correction),
        path_angle_rad: path.angle_rad,
        along_track_m: errors.along_track_m,
        cross_track_m: errors.cross_track_m,
        remaining_m: path.length_m - errors.along_track_m,
    }
}

/// Validated ILOS parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IlosConfig {
    lookahead_m: f64,
    kappa_mps: f64,
    max_crab_rad: f64,
    /// `Delta tan(crab_max)`, kept so that the step needs no `tan`.
    max_integral_offset_m: f64,
}

impl IlosConfig {
    /// Default crab limit of the anti-windup clamp, rad (about 69 degrees).
    pub const DEFAULT_MAX_CRAB_RAD: f64 = 1.2;

    /// Plain LOS with a 1 m lookahead and a 45 degree crab limit (`tan 45° = 1`, so it
    /// needs no tangent): what `try_new(1.0, 0.0)` and `with_max_crab_rad(FRAC_PI_4)` give,
    /// in `const` contexts (an idle tracker's placeholder).
    pub(crate) const PLAIN_UNIT: Self = Self {
        lookahead_m: 1.0,
        kappa_mps: 0.0,
        max_crab_rad: core::f64::consts::FRAC_PI_4,
        max_integral_offset_m: 1.0,
    };

    /// ILOS with lookahead `Delta = lookahead_m` and integral gain `kappa = kappa_mps`
    /// (`kappa = 0` is plain LOS used as a heading law), crab limit
    /// [`Self::DEFAULT_MAX_CRAB_RAD`].
    ///
    /// ```
    /// use cable_search::IlosConfig;
    /// let config = IlosConfig::try_new(5.0, 0.05)?.with_max_crab_rad(0.8)?;
    /// assert_eq!(config.kappa_mps(), 0.05);
    /// assert!(IlosConfig::try_new(0.0, 0.05).is_err());
    /// # Ok::<(), cable_search::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::InvalidLookahead`] unless `lookahead_m > 0`,
    /// [`Error::InvalidGain`] when `kappa_mps < 0`.
    pub fn try_new(lookahead_m: f64, kappa_mps: f64) -> Result<Self, Error> {
        check_lookahead(lookahead_m)?;
        if !kappa_mps.is_finite() {
            return Err(Error::NonFinite);
        }
        if kappa_mps < 0.0 {
            return Err(Error::InvalidGain);
        }
        Ok(Self {
            lookahead_m,
            kappa_mps,
            max_crab_rad: Self::DEFAULT_MAX_CRAB_RAD,
            max_integral_offset_m: lookahead_m * libm::tan(Self::DEFAULT_MAX_CRAB_RAD),
        })
    }

    /// The same configuration with the anti-windup crab limit `crab_max = max_crab_rad`.
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::InvalidAngle`] unless `0 < max_crab_rad < pi/2`.
    pub fn with_max_crab_rad(self, max_crab_rad: f64) -> Result<Self, Error> {
        if !max_crab_rad.is_finite() {
            return Err(Error::NonFinite);
        }
        if !(max_crab_rad > 0.0 && max_crab_rad < core::f64::consts::FRAC_PI_2) {
            return Err(Error::InvalidAngle);
        }
        Ok(Self {
            max_crab_rad,
            max_integral_offset_m: self.lookahead_m * libm::tan(max_crab_rad),
            ..self
        })
    }

    /// `Delta`, m.
    #[must_use]
    pub fn lookahead_m(&self) -> f64 {
        self.lookahead_m
    }

    /// `kappa`, m/s.
    #[must_use]
    pub fn kappa_mps(&self) -> f64 {
        self.kappa_mps
    }

    /// `crab_max`, rad.
    #[must_use]
    pub fn max_crab_rad(&self) -> f64 {
        self.max_crab_rad
    }

    /// The clamp on the integral's offset, `Delta tan(crab_max)`, m.
    #[must_use]
    pub fn max_integral_offset_m(&self) -> f64 {
        self.max_integral_offset_m
    }
}

/// Integral LOS heading guidance; its state is the integral `e_int`, s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ilos {
    config: IlosConfig,
    integral_s: f64,
}

impl Ilos {
    /// ILOS with a zero integral.
    ///
    /// ```
    /// use cable_frame::CablePoint;
    /// use cable_search::{Ilos, IlosConfig, PathSegment};
    /// let mut ilos = Ilos::new(IlosConfig::try_new(5.0, 0.05)?);
    /// let seg = PathSegment::try_new(CablePoint::new(0.0, 0.0), CablePoint::new(100.0, 0.0))?;
    /// let out = ilos.steer(&seg, CablePoint::new(10.0, 1.0), 0.1)?;
    /// assert!(out.desired_rad < 0.0); // to starboard: turn to port
    /// assert!(ilos.integral_s() > 0.0);
    /// # Ok::<(), cable_search::Error>(())
    /// ```
    #[must_use]
    pub const fn new(config: IlosConfig) -> Self {
        Self {
            config,
            integral_s: 0.0,
        }
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &IlosConfig {
        &self.config
    }

    /// `e_int`, s.
    #[must_use]
    pub fn integral_s(&self) -> f64 {
        self.integral_s
    }

    /// `kappa e_int`, the integral's virtual cross-track offset, m.
    #[must_use]
    pub fn integral_offset_m(&self) -> f64 {
        self.config.kappa_mps * self.integral_s
    }

    /// Clears the integral (a new path, or after a mode change).
    pub fn reset(&mut self) {
        self.integral_s = 0.0;
    }

    /// The desired heading for a vehicle at `position` following `path`, then advances
    /// the integral by `dt_s` (explicit Euler, clamped; see the module docs).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN / infinite position or time step,
    /// [`Error::InvalidTimeStep`] for `dt_s < 0`. The integral is unchanged on error.
    pub fn steer(
        &mut self,
        path: &PathSegment,
        position: CablePoint,
        dt_s: f64,
    ) -> Result<LosOutput, Error> {
        if !(position.is_finite() && dt_s.is_finite()) {
            return Err(Error::NonFinite);
        }
        if dt_s < 0.0 {
            return Err(Error::InvalidTimeStep);
        }
        let errors = path.track_errors(position);
        let e = errors.cross_track_m;
        let delta = self.config.lookahead_m;
        let kappa = self.config.kappa_mps;
        let offset = e + kappa * self.integral_s;
        let out = output(path, errors, offset, delta);
        if kappa > 0.0 {
            let rate = integral_rate(e, offset, delta);
            let limit_s = self.config.max_integral_offset_m() / kappa;
            let next = clamp_f64(self.integral_s + dt_s * rate, -limit_s, limit_s);
            // A non-finite result can only come from overflow of absurd inputs; keep the
            // old state rather than poison it.
            if next.is_finite() {
                self.integral_s = next;
            }
        }
        Ok(out)
    }
}
