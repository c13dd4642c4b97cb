//! The catenary-bounded zig-zag search of the paper ("Cable Search").
//!
//! When the cable is lost, the vehicle sweeps the envelope `centre(x_c) +/- sigma(x_c)`
//! about the estimated route with straight legs. Each leg starts at the vehicle's position
//! and runs to the envelope edge on one side, the sides alternate, and every leg advances
//! in the survey direction along `x_c`.
//!
//! # The zig angle `beta`
//!
//! `beta` is the angle between a leg and the `x_c` axis (the paper's `beta_i`, "relative to
//! the cable coordinate frame"), in `(0, pi/2)`: `0` would run along the route and never
//! reach the edge, `pi/2` would cross it without advancing. It grows linearly with the
//! envelope half width at the leg's start:
//!
//! ```text
//! beta(sigma) = beta_min + (beta_max - beta_min) (sigma - sigma_min) / (sigma_max - sigma_min)
//! ```
//!
//! clamped to `[beta_min, beta_max]`, and `beta_min` when `sigma_max == sigma_min` (or
//! when `sigma_max` is infinite). `sigma_min` and `sigma_max` are the envelope's limits,
//! handed to [`ZigZag::next_leg`] with the corridor (the envelope owns them). The default
//! is the paper's 30 to 50 degrees over `[3, 14.14] m`. Steeper legs where the envelope is wide keep the along-track advance
//! per leg bounded: in a straight envelope of constant width `2 sigma`, a leg from one edge
//! to the other covers a lateral `2 sigma` and therefore advances
//!
//! ```text
//! advance = 2 sigma / tan(beta)
//! ```
//!
//! along `x_c` (10.4 m for `sigma = 3 m`, `beta = 30 deg`; 23.7 m for `sigma = 14.14 m`,
//! `beta = 50 deg`); the leg length is `2 sigma / sin(beta)`. The paper uses the envelope
//! at each waypoint; this planner uses `sigma` at the leg's *start*, which is known when
//! the leg is planned, keeps a leg a single straight line at a single angle, and equals the
//! paper's choice wherever `sigma` is constant over a leg.
//!
//! # The leg end
//!
//! From the vehicle at `(x_v, y_v)`, towards side `s = +/-1` (of `y_c`) in survey direction
//! `d = +/-1`, the leg is the ray
//!
//! ```text
//! x(t) = x_v + d t,     y(t) = y_v + s tan(beta) t,       t >= 0 the along-track advance
//! ```
//!
//! and it ends where it first leaves the envelope, the smallest `t > 0` with
//!
//! ```text
//! h(t) = |y(t) - centre(x(t))| - sigma(x(t)) > 0 .
//! ```
//!
//! Because `centre` and `sigma` vary with `x_c`, `h` is found numerically: a march in steps
//! of `t_nom / 16`, where `t_nom = (sigma(x_v) - s (y_v - centre(x_v))) / tan(beta)` is the
//! advance at which a straight, constant envelope would be met, for at most
//! [`MAX_MARCH_STEPS`] steps, then a refinement of the bracketing step (Illinois false
//! position, safeguarded by halving) for at most [`MAX_BISECTIONS`] probes, until it is
//! narrower than 1e-9 m or its inside end lies within 1e-9 m of the edge (`-1e-9 m <= h <=
//! 0`). The returned end is
//! always the *inside* end of the final bracket, a point where `h <= 0` was evaluated, so
//! the waypoint lies inside the envelope by construction. The march can step over an
//! excursion of the edge shorter than one step; that only makes the leg longer, never puts
//! the waypoint outside. Should the march run out (an envelope widening faster than the
//! leg climbs), the leg ends at the last inside point ([`LegEnd::MarchLimit`]). The leg is
//! clamped to the corridor's along range, the end of the survey ([`LegEnd::SurveyEnd`]).
//!
//! # Sides, and a start outside the envelope
//!
//! The first leg heads across the estimated route (towards the side opposite the
//! vehicle's current offset), where the cable is most likely to be; after that the sides
//! alternate. From exactly on the route (an offset of exactly zero, which only a noise-free
//! navigation solution gives, e.g. a simulated start on the prior) neither side is more
//! likely, and the first leg takes the configured tie side
//! ([`ZigZagConfig::with_tie_side`]). A fixed rule there would make every noise-free run
//! start to the same side, towards the cable or away from it depending only on which side
//! the world put it: a simulator should draw the tie side per run (`cable-survey` draws it
//! from the run's seed). A vehicle outside the envelope (but not far enough out for the return to
//! route to take over) heads back towards the inside first: its leg targets the far side,
//! enters the envelope and ends at the far edge. If the ray does not re-enter before the
//! march limit or the end of the range, the leg ends at the last marched point moved
//! laterally into the envelope ([`LegEnd::Clamped`]). On a route that veers towards the
//! leg's side faster than the leg climbs (a route slope above `tan(beta)` relative to
//! `x_c`, far beyond what the cable frame is fitted for), a leg can leave through the
//! opposite edge; it still ends inside, and a next leg that would start on its own
//! target edge takes the other side instead of stalling.
//!
//! Planning is O(number of corridor samples), at most `MAX_MARCH_STEPS + MAX_BISECTIONS`
//! samples, with no allocation.

use cable_catenary::SigmaLimits;
use cable_detect_tiles::SurveyDirection;
use cable_frame::CablePoint;
use core::f64::consts::FRAC_PI_2;

use crate::clamp::{clamp_f64, max_f64, min_f64};
use crate::corridor::{Corridor, checked_range, sample};
use crate::error::Error;
use crate::los::PathSegment;

/// Maximum number of march steps when looking for the envelope edge.
pub const MAX_MARCH_STEPS: usize = 1024;
/// Maximum number of probes refining the bracketing step.
pub const MAX_BISECTIONS: usize = 64;
/// March steps per nominal leg advance `t_nom`.
const STEPS_PER_NOMINAL: f64 = 16.0;
/// Smallest march step, m: keeps a zero-width envelope from stalling the march.
const MIN_STEP_M: f64 = 1e-3;
/// Bisection stops once the bracket is narrower than this, m, or once its inside end is
/// this close to the edge, `h >= -BISECTION_TOLERANCE_M` (lateral, m).
const BISECTION_TOLERANCE_M: f64 = 1e-9;
/// A leg that advances less than this, m, is degenerate (the vehicle is already on the
/// target edge): the other side is taken instead.
pub const MIN_LEG_ADVANCE_M: f64 = 1e-6;

/// A side of the estimated route, by the sign of `y_c - centre`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Side {
    /// Towards `+y_c`.
    Positive,
    /// Towards `-y_c`.
    Negative,
}

impl Side {
    /// `+1` or `-1`.
    #[must_use]
    pub fn sign(self) -> f64 {
        match self {
            Self::Positive => 1.0,
            Self::Negative => -1.0,
        }
    }

    /// The other side.
    #[must_use]
    pub fn opposite(self) -> Self {
        match self {
            Self::Positive => Self::Negative,
            Self::Negative => Self::Positive,
        }
    }
}

/// Why a leg ends where it does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LegEnd {
    /// On the envelope edge (within the bisection tolerance, on the inside).
    Edge,
    /// At the end of the corridor's along range in the survey direction.
    SurveyEnd,
    /// At the last inside point of the march ([`MAX_MARCH_STEPS`] ran out).
    MarchLimit,
    /// The leg started outside and never re-entered: its end was moved laterally inside.
    Clamped,
}

/// One zig-zag leg, in the cable frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leg {
    /// Where the leg starts (the vehicle when it was planned).
    pub start: CablePoint,
    /// The waypoint at the leg's end, inside the envelope.
    pub end: CablePoint,
    /// The side the leg heads for.
    pub side: Side,
    /// The zig angle `beta` of the leg relative to `x_c`, rad.
    pub beta_rad: f64,
    /// `sigma` at the leg's start, m, from which `beta` was taken.
    pub sigma_m: f64,
    /// Why the leg ends there.
    pub end_kind: LegEnd,
}

impl Leg {
    /// The direction from start to end relative to `x_c`, rad, in `[-pi, pi]`.
    #[must_use]
    pub fn heading_rad(&self) -> f64 {
        libm::atan2(
            self.end.normal_m - self.start.normal_m,
            self.end.along_m - self.start.along_m,
        )
    }

    /// The leg's length, m.
    #[must_use]
    pub fn length_m(&self) -> f64 {
        libm::hypot(
            self.end.normal_m - self.start.normal_m,
            self.end.along_m - self.start.along_m,
        )
    }

    /// The leg as a LOS path segment.
    ///
    /// # Errors
    /// [`Error::DegenerateSegment`] for a leg shorter than [`crate::los::MIN_SEGMENT_M`].
    pub fn segment(&self) -> Result<PathSegment, Error> {
        PathSegment::try_new(self.start, self.end)
    }
}

/// Validated zig-zag angles `beta_min`, `beta_max`. The `sigma` limits over which `beta`
/// scales are the envelope's, given when a leg is planned ([`ZigZag::next_leg`]): the
/// envelope owns them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZigZagConfig {
    beta_min_rad: f64,
    beta_max_rad: f64,
    tie_side: Side,
}

impl ZigZagConfig {
    /// The paper's field-trial setting: 30 to 50 degrees (over the trial envelope's `sigma`
    /// in `[3, 14.14] m`).
    ///
    /// ```
    /// use cable_catenary::SigmaLimits;
    /// use cable_search::ZigZagConfig;
    /// let c = ZigZagConfig::paper_trial();
    /// let limits = SigmaLimits::PAPER_TRIAL;
    /// assert!((c.beta_rad(3.0, limits).to_degrees() - 30.0).abs() < 1e-12);
    /// assert!((c.beta_rad(14.14, limits).to_degrees() - 50.0).abs() < 1e-12);
    /// ```
    #[must_use]
    pub const fn paper_trial() -> Self {
        Self {
            beta_min_rad: 30f64.to_radians(),
            beta_max_rad: 50f64.to_radians(),
            tie_side: Side::Positive,
        }
    }

    /// `beta` from `beta_min_rad` at the envelope's `sigma_min` to `beta_max_rad` at its
    /// `sigma_max`.
    ///
    /// ```
    /// use cable_catenary::SigmaLimits;
    /// use cable_search::ZigZagConfig;
    /// let limits = SigmaLimits::try_new(2.0, 10.0).map_err(|_| cable_search::Error::InvalidCorridor)?;
    /// let c = ZigZagConfig::try_new(0.5, 1.0)?;
    /// assert!((c.beta_rad(6.0, limits) - 0.75).abs() < 1e-15);
    /// assert!(ZigZagConfig::try_new(1.0, 0.5).is_err());
    /// # Ok::<(), cable_search::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::InvalidAngle`] unless both angles lie in
    /// `(0, pi/2)`, [`Error::AngleOrder`] when `beta_min_rad > beta_max_rad`.
    pub fn try_new(beta_min_rad: f64, beta_max_rad: f64) -> Result<Self, Error> {
        if !(beta_min_rad.is_finite() && beta_max_rad.is_finite()) {
            return Err(Error::NonFinite);
        }
        let open = |b: f64| b > 0.0 && b < FRAC_PI_2;
        if !(open(beta_min_rad) && open(beta_max_rad)) {
            return Err(Error::InvalidAngle);
        }
        if beta_min_rad > beta_max_rad {
            return Err(Error::AngleOrder);
        }
        Ok(Self {
            beta_min_rad,
            beta_max_rad,
            tie_side: Side::Positive,
        })
    }

    /// The same with another tie side: the side a first leg takes from exactly on the
    /// estimated route (module docs, "Sides"; [`Side::Positive`] unless set).
    ///
    /// ```
    /// use cable_catenary::SigmaLimits;
    /// use cable_detect_tiles::SurveyDirection;
    /// use cable_frame::CablePoint;
    /// use cable_search::{Side, UniformCorridor, ZigZag, ZigZagConfig};
    /// let corridor = UniformCorridor::try_new(0.0, 120.0, 0.0, 3.0)?;
    /// let config = ZigZagConfig::paper_trial().with_tie_side(Side::Negative);
    /// let on_route = CablePoint::new(0.0, 0.0);
    /// let leg = ZigZag::new(config).next_leg(&corridor, SigmaLimits::PAPER_TRIAL, on_route,
    ///     SurveyDirection::Increasing)?;
    /// assert_eq!(leg.side, Side::Negative);
    /// # Ok::<(), cable_search::Error>(())
    /// ```
    #[must_use]
    pub fn with_tie_side(self, tie_side: Side) -> Self {
        Self { tie_side, ..self }
    }

    /// The side a first leg takes from exactly on the estimated route.
    #[must_use]
    pub fn tie_side(&self) -> Side {
        self.tie_side
    }

    /// `beta_min`, rad.
    #[must_use]
    pub const fn beta_min_rad(&self) -> f64 {
        self.beta_min_rad
    }

    /// `beta_max`, rad.
    #[must_use]
    pub const fn beta_max_rad(&self) -> f64 {
        self.beta_max_rad
    }

    /// `beta(sigma)` (module docs) over the envelope's `limits`, rad, always in
    /// `[beta_min, beta_max]`. A NaN `sigma` gives `beta_min`.
    #[must_use]
    pub fn beta_rad(&self, sigma_m: f64, limits: SigmaLimits) -> f64 {
        let lo = limits.min_m();
        let span = limits.max_m() - lo;
        let fraction = if span > 0.0 {
            (sigma_m - lo) / span
        } else {
            0.0
        };
        // `!(x > 0)` also catches NaN (sigma NaN, or inf / inf).
        let fraction = if fraction > 0.0 {
            fraction.min(1.0)
        } else {
            0.0
        };
        self.beta_min_rad + (self.beta_max_rad - self.beta_min_rad) * fraction
    }
}

/// The zig-zag planner: configuration plus the side the next leg heads for and the last
/// leg planned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZigZag {
    config: ZigZagConfig,
    next_side: Option<Side>,
    last: Option<Leg>,
}

/// A point on the ray and its envelope test value `h`.
#[derive(Clone, Copy)]
struct Probe {
    t: f64,
    point: CablePoint,
    h: f64,
}

struct Ray {
    x_v: f64,
    y_v: f64,
    /// The survey direction: `x = x_v + d t` with `d = +/-1`.
    direction: SurveyDirection,
    slope: f64,
    t_max: f64,
    x_limit: f64,
}

impl Ray {
    fn probe(&self, corridor: &impl Corridor, t: f64) -> Result<Probe, Error> {
        let t = min_f64(t, self.t_max);
        // At the range end use the end exactly: `x_v + d t_max` may round past it.
        let x = if t >= self.t_max {
            self.x_limit
        } else {
            // `x_v + d t` with `d = +/-1`: `x_v + t` or `x_v - t`, the same bits without the
            // multiplication.
            match self.direction {
                SurveyDirection::Increasing => self.x_v + t,
                SurveyDirection::Decreasing => self.x_v - t,
            }
        };
        let y = self.y_v + self.slope * t;
        let (centre, sigma) = sample(corridor, x)?;
        Ok(Probe {
            t,
            point: CablePoint::new(x, y),
            h: libm::fabs(y - centre) - sigma,
        })
    }
}

impl ZigZag {
    /// A planner with no leg planned yet.
    ///
    /// ```
    /// use cable_frame::CablePoint;
    /// use cable_detect_tiles::SurveyDirection;
    /// use cable_catenary::SigmaLimits;
    /// use cable_search::{Corridor, UniformCorridor, ZigZag, ZigZagConfig};
    /// let corridor = UniformCorridor::try_new(0.0, 120.0, 0.0, 3.0)?;
    /// let mut zz = ZigZag::new(ZigZagConfig::paper_trial());
    /// let start = CablePoint::new(0.0, 0.0);
    /// let leg = zz.next_leg(&corridor, SigmaLimits::PAPER_TRIAL, start, SurveyDirection::Increasing)?;
    /// // From the centre to the +3 m edge at 30 degrees: 3 / tan(30 deg) along x_c.
    /// assert!((leg.end.along_m - 3.0 / 30f64.to_radians().tan()).abs() < 1e-6);
    /// assert!((leg.end.normal_m - 3.0).abs() < 1e-6);
    /// # Ok::<(), cable_search::Error>(())
    /// ```
    #[must_use]
    pub const fn new(config: ZigZagConfig) -> Self {
        Self {
            config,
            next_side: None,
            last: None,
        }
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &ZigZagConfig {
        &self.config
    }

    /// The last leg planned, if any.
    #[must_use]
    pub fn last_leg(&self) -> Option<&Leg> {
        self.last.as_ref()
    }

    /// The side the next leg will head for (when the vehicle is inside), if fixed yet.
    #[must_use]
    pub fn next_side(&self) -> Option<Side> {
        self.next_side
    }

    /// Forgets the sides and the last leg: the next leg is planned as a first one.
    pub fn reset(&mut self) {
        self.next_side = None;
        self.last = None;
    }

    /// Plans the next leg from `vehicle` (module docs) and remembers it; `beta` scales over
    /// `limits`, those of the envelope the corridor's half width comes from.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN / infinite position, [`Error::OutsideCorridor`] when
    /// `vehicle.along_m` lies outside the corridor's range, [`Error::CorridorEnd`] when
    /// there is no room left in `direction`, [`Error::InvalidCorridor`] when the corridor
    /// breaks its contract. The planner's state is unchanged on error.
    pub fn next_leg(
        &mut self,
        corridor: &impl Corridor,
        limits: SigmaLimits,
        vehicle: CablePoint,
        direction: SurveyDirection,
    ) -> Result<Leg, Error> {
        let config = self.config;
        self.plan_next(corridor, vehicle, direction, |sigma| {
            config.beta_rad(sigma, limits)
        })
    }

    /// Plans the next leg like [`Self::next_leg`], but at the fixed zig angle `beta_rad`
    /// instead of `beta(sigma)`: the sides, the ends and the state are those of any other
    /// leg. The tracker's acquisition sweep uses it to cross the envelope steeply at the
    /// start of a survey.
    ///
    /// ```
    /// use cable_frame::CablePoint;
    /// use cable_detect_tiles::SurveyDirection;
    /// use cable_search::{UniformCorridor, ZigZag, ZigZagConfig};
    /// let corridor = UniformCorridor::try_new(0.0, 120.0, 0.0, 14.0)?;
    /// let mut zz = ZigZag::new(ZigZagConfig::paper_trial());
    /// let steep = 80f64.to_radians();
    /// let leg = zz.next_leg_at_angle(&corridor, CablePoint::new(0.0, 0.0), SurveyDirection::Increasing, steep)?;
    /// // To the 14 m edge at 80 degrees: 14 / tan(80 deg) = 2.47 m along x_c.
    /// assert!((leg.end.along_m - 14.0 / steep.tan()).abs() < 1e-6);
    /// assert!(zz.next_leg_at_angle(&corridor, leg.end, SurveyDirection::Increasing, 1.6).is_err());
    /// # Ok::<(), cable_search::Error>(())
    /// ```
    ///
    /// # Errors
    /// Those of [`Self::next_leg`], and [`Error::InvalidAngle`] unless `beta_rad` lies in
    /// `(0, pi/2)`.
    pub fn next_leg_at_angle(
        &mut self,
        corridor: &impl Corridor,
        vehicle: CablePoint,
        direction: SurveyDirection,
        beta_rad: f64,
    ) -> Result<Leg, Error> {
        if !(beta_rad > 0.0 && beta_rad < FRAC_PI_2) {
            return Err(Error::InvalidAngle);
        }
        self.plan_next(corridor, vehicle, direction, |_| beta_rad)
    }

    fn plan_next(
        &mut self,
        corridor: &impl Corridor,
        vehicle: CablePoint,
        direction: SurveyDirection,
        beta_of_sigma: impl Fn(f64) -> f64,
    ) -> Result<Leg, Error> {
        if !vehicle.is_finite() {
            return Err(Error::NonFinite);
        }
        let (first, last) = checked_range(corridor)?;
        if !(vehicle.along_m >= first && vehicle.along_m <= last) {
            return Err(Error::OutsideCorridor);
        }
        let d = direction.sign();
        let (t_max, x_limit) = match direction {
            SurveyDirection::Increasing => (last - vehicle.along_m, last),
            SurveyDirection::Decreasing => (vehicle.along_m - first, first),
        };
        if t_max <= MIN_LEG_ADVANCE_M {
            return Err(Error::CorridorEnd);
        }
        let (centre, sigma) = sample(corridor, vehicle.along_m)?;
        let offset = vehicle.normal_m - centre;
        let inside = libm::fabs(offset) <= sigma;
        let away_from_offset = if offset > 0.0 {
            Side::Negative
        } else if offset < 0.0 {
            Side::Positive
        } else {
            self.config.tie_side
        };
        let side = if inside {
            self.next_side.unwrap_or(away_from_offset)
        } else {
            away_from_offset
        };
        let beta = beta_of_sigma(sigma);
        let plan = |side: Side| -> Result<Leg, Error> {
            let slope = side.sign() * libm::tan(beta);
            let ray = Ray {
                x_v: vehicle.along_m,
                y_v: vehicle.normal_m,
                direction,
                slope,
                t_max,
                x_limit,
            };
            let lateral_to_go = if inside {
                sigma - side.sign() * offset
            } else {
                libm::fabs(offset) + sigma
            };
            let t_nom = lateral_to_go / libm::fabs(slope);
            let step = max_f64(t_nom / STEPS_PER_NOMINAL, MIN_STEP_M);
            // The ray's first probe, `t = 0`, is the vehicle sampled above: `x_v + d 0 = x_v`
            // and `y_v + slope 0 = y_v` exactly, so its `h` is `|offset| - sigma`.
            let start = Probe {
                t: 0.0,
                point: vehicle,
                h: libm::fabs(offset) - sigma,
            };
            let (point, end_kind) = march(corridor, &ray, start, step, inside)?;
            Ok(Leg {
                start: vehicle,
                end: point,
                side,
                beta_rad: beta,
                sigma_m: sigma,
                end_kind,
            })
        };
        let mut leg = plan(side)?;
        if inside && d * (leg.end.along_m - vehicle.along_m) < MIN_LEG_ADVANCE_M {
            // Already on the target edge (e.g. after a return to the route): sweep the
            // other way instead of stalling with a zero-length leg.
            leg = plan(side.opposite())?;
        }
        self.next_side = Some(leg.side.opposite());
        self.last = Some(leg);
        Ok(leg)
    }
}

/// Marches along the ray from its probe at `t = 0`, `start`, to the first exit from the
/// envelope (after entering it first when starting outside) and bisects the bracketing step.
fn march(
    corridor: &impl Corridor,
    ray: &Ray,
    start: Probe,
    step: f64,
    inside: bool,
) -> Result<(CablePoint, LegEnd), Error> {
    let mut prev = start;
    let mut entered = inside;
    for _ in 0..MAX_MARCH_STEPS {
        let next = ray.probe(corridor, prev.t + step)?;
        if !entered {
            if next.h <= 0.0 {
                entered = true;
            } else if next.t >= ray.t_max {
                return Ok((clamp_inside(corridor, next.point)?, LegEnd::Clamped));
            }
            prev = next;
            continue;
        }
        if next.h > 0.0 {
            return Ok((bisect(corridor, ray, prev, next)?, LegEnd::Edge));
        }
        if next.t >= ray.t_max {
            return Ok((next.point, LegEnd::SurveyEnd));
        }
        prev = next;
    }
    if entered {
        Ok((prev.point, LegEnd::MarchLimit))
    } else {
        Ok((clamp_inside(corridor, prev.point)?, LegEnd::Clamped))
    }
}

/// Which end of the bracket the last refinement replaced.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Replaced {
    Neither,
    Inside,
    Outside,
}

/// Narrows `[inside, outside]` to the envelope edge and returns the inside end (module
/// docs, "The leg end").
///
/// Each refinement probes the Illinois false-position point of the bracket,
///
/// ```text
/// t = t_in + (t_out - t_in) (-h_in) / (h_out - h_in),     h_in <= 0 < h_out
/// ```
///
/// where the `h` of an end kept twice in a row is halved (so that both ends close in, not
/// only one). `h` is piecewise linear in `t` (the corridors interpolate linearly between
/// nodes), so once the bracket lies on one piece the point lands on the edge to rounding,
/// in a few probes where halving takes about 30. A point not strictly inside the bracket
/// (rounding) is replaced by the midpoint, and a probe exactly on the edge (`h = 0`,
/// inside) ends the search there.
///
/// The search also ends once the inside end is within [`BISECTION_TOLERANCE_M`] of the edge,
/// `-1e-9 m <= h_in <= 0`: the end is then within a nanometre of the edge across it, as a
/// bracket narrower than 1e-9 m would put it. Without that test an inside end that starts
/// within rounding of the edge (a march step that lands on it, as the first leg from a
/// straight envelope's centre does) made the false-position points creep towards the edge
/// by a few ulps, doubling each time, about 30 probes to close the bracket.
fn bisect(
    corridor: &impl Corridor,
    ray: &Ray,
    inside: Probe,
    outside: Probe,
) -> Result<CablePoint, Error> {
    let (mut lo, mut hi) = (inside, outside);
    let (mut h_lo, mut h_hi) = (inside.h, outside.h);
    let mut replaced = Replaced::Neither;
    for _ in 0..MAX_BISECTIONS {
        let width = hi.t - lo.t;
        if width <= BISECTION_TOLERANCE_M || lo.h >= -BISECTION_TOLERANCE_M {
            break;
        }
        let midpoint = 0.5 * (lo.t + hi.t);
        let secant = lo.t + width * (-h_lo / (h_hi - h_lo));
        let t = if secant > lo.t && secant < hi.t {
            secant
        } else {
            midpoint
        };
        let probe = ray.probe(corridor, t)?;
        if probe.h == 0.0 {
            return Ok(probe.point);
        }
        if probe.h < 0.0 {
            lo = probe;
            h_lo = probe.h;
            if replaced == Replaced::Inside {
                h_hi *= 0.5;
            }
            replaced = Replaced::Inside;
        } else {
            hi = probe;
            h_hi = probe.h;
            if replaced == Replaced::Outside {
                h_lo *= 0.5;
            }
            replaced = Replaced::Outside;
        }
    }
    Ok(lo.point)
}

/// Moves `point` laterally to the nearest point of the envelope at its `x_c`.
fn clamp_inside(corridor: &impl Corridor, point: CablePoint) -> Result<CablePoint, Error> {
    let (centre, sigma) = sample(corridor, point.along_m)?;
    let lateral = clamp_f64(point.normal_m - centre, -sigma, sigma);
    let mut y = centre + lateral;
    // `centre + lateral` may round a hair outside; pull it in by an ulp-scale margin.
    if libm::fabs(y - centre) > sigma {
        y = centre + lateral * (1.0 - f64::EPSILON);
    }
    Ok(CablePoint::new(point.along_m, y))
}
