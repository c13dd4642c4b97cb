//! The lawnmower baseline: the paper's comparison survey, which ignores detections and
//! covers the whole prior band with parallel tracks.
//!
//! The band is `centre +/- half_width` in `y_c` (the prior route's uncertainty,
//! `sigma_max`) over the survey interval in `x_c`. Each track is a line of constant `y_c`
//! over the whole interval, and the camera sees `swath / 2` to either side of it, so the
//! tracks are spaced one swath apart (no overlap, no gap) and
//!
//! ```text
//! n = max(1, ceil(2 half_width / swath))
//! ```
//!
//! tracks cover the `2 half_width` wide band: `n swath >= 2 half_width`. The tracks are
//! centred on the band,
//!
//! ```text
//! y_j = centre + (j - (n - 1) / 2) swath,     j = 0 .. n-1  (from -y_c to +y_c)
//! ```
//!
//! so every point of the band lies within `swath / 2` of a track (the outermost tracks'
//! outer halves overhang the band by `(n swath - 2 half_width) / 2`). A zero half width is
//! a single track on the centre line. The tracks are flown boustrophedon: track 0 in the
//! survey direction, track 1 back, and so on, joined by turn legs of one swath, which makes
//! the nominal path length `n L + (n - 1) swath` for an interval of length `L`.
//!
//! Waypoints: track `j` contributes waypoints `2j` (its start) and `2j + 1` (its end);
//! [`LawnmowerFollower`] steers along the legs between consecutive waypoints with LOS.

use cable_detect_tiles::SurveyDirection;
use cable_frame::{CablePoint, CablePose, SurveyInterval};

use crate::error::Error;
use crate::los::{Los, PathSegment};

/// Most tracks a lawnmower may have (a guard against absurd inputs such as a 1 km band
/// with a 1 nm swath, whose waypoint indices would overflow).
pub const MAX_TRACKS: usize = 1 << 20;

/// A boustrophedon lawnmower plan over the prior band.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lawnmower {
    interval: SurveyInterval,
    half_width_m: f64,
    swath_m: f64,
    direction: SurveyDirection,
    centre_m: f64,
    tracks: usize,
}

impl Lawnmower {
    /// A plan covering `[-half_width_m, +half_width_m]` about `y_c = 0` (see
    /// [`Lawnmower::with_centre_m`]) with tracks `swath_m` apart, the first flown in
    /// `direction`.
    ///
    /// ```
    /// use cable_frame::SurveyInterval;
    /// use cable_detect_tiles::SurveyDirection;
    /// use cable_search::Lawnmower;
    /// let interval = SurveyInterval::try_new(0.0, 120.0).map_err(|_| cable_search::Error::NonFinite)?;
    /// let plan = Lawnmower::try_new(interval, 14.14, 2.3, SurveyDirection::Increasing)?
    ///     .with_centre_m(7.5)?;
    /// assert_eq!(plan.track_count(), 13); // ceil(28.28 / 2.3)
    /// assert_eq!(plan.len(), 26);
    /// # Ok::<(), cable_search::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::InvalidHalfWidth`] for a negative half width,
    /// [`Error::InvalidSwath`] unless `swath_m > 0`, [`Error::TooManyTracks`] beyond
    /// [`MAX_TRACKS`].
    pub fn try_new(
        interval: SurveyInterval,
        half_width_m: f64,
        swath_m: f64,
        direction: SurveyDirection,
    ) -> Result<Self, Error> {
        if !(half_width_m.is_finite() && swath_m.is_finite()) {
            return Err(Error::NonFinite);
        }
        if half_width_m < 0.0 {
            return Err(Error::InvalidHalfWidth);
        }
        if swath_m <= 0.0 {
            return Err(Error::InvalidSwath);
        }
        let needed = libm::ceil(2.0 * half_width_m / swath_m);
        // `2 hw / swath` overflows to infinity for absurd ratios; that is caught here too.
        if needed.is_nan() || needed > MAX_TRACKS as f64 {
            return Err(Error::TooManyTracks);
        }
        // `needed` is a non-negative integer no larger than MAX_TRACKS: the cast is exact.
        let tracks = (needed as usize).max(1);
        Ok(Self {
            interval,
            half_width_m,
            swath_m,
            direction,
            centre_m: 0.0,
            tracks,
        })
    }

    /// The same plan centred on `y_c = centre_m` (the prior centre line).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN / infinity.
    pub fn with_centre_m(self, centre_m: f64) -> Result<Self, Error> {
        if !centre_m.is_finite() {
            return Err(Error::NonFinite);
        }
        Ok(Self { centre_m, ..self })
    }

    /// Number of tracks `n`.
    #[must_use]
    pub fn track_count(&self) -> usize {
        self.tracks
    }

    /// Number of waypoints, `2 n`.
    #[must_use]
    pub fn len(&self) -> usize {
        2 * self.tracks
    }

    /// Always false: a plan has at least one track.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The band's centre `y_c`, m.
    #[must_use]
    pub fn centre_m(&self) -> f64 {
        self.centre_m
    }

    /// The band's half width, m.
    #[must_use]
    pub fn half_width_m(&self) -> f64 {
        self.half_width_m
    }

    /// The track spacing (camera swath), m.
    #[must_use]
    pub fn swath_m(&self) -> f64 {
        self.swath_m
    }

    /// The survey interval.
    #[must_use]
    pub fn interval(&self) -> SurveyInterval {
        self.interval
    }

    /// The direction of the first track.
    #[must_use]
    pub fn direction(&self) -> SurveyDirection {
        self.direction
    }

    /// `y_j` of track `j`, m, or `None` past the last track.
    #[must_use]
    pub fn track_offset_m(&self, j: usize) -> Option<f64> {
        (j < self.tracks)
            .then(|| self.centre_m + (j as f64 - 0.5 * (self.tracks - 1) as f64) * self.swath_m)
    }

    /// Waypoint `i` (track `i / 2`, its start for even `i`, its end for odd `i`), or
    /// `None` for `i >= len()`.
    #[must_use]
    pub fn waypoint(&self, i: usize) -> Option<CablePoint> {
        let y = self.track_offset_m(i / 2)?;
        let (first, last) = match self.direction {
            SurveyDirection::Increasing => (self.interval.start_m(), self.interval.end_m()),
            SurveyDirection::Decreasing => (self.interval.end_m(), self.interval.start_m()),
        };
        // Even tracks run in the survey direction, odd ones back: the track's start is
        // `first` exactly when (track even) == (waypoint is a start).
        let forward_track = (i / 2).is_multiple_of(2);
        let is_start = i.is_multiple_of(2);
        let x = if forward_track == is_start {
            first
        } else {
            last
        };
        Some(CablePoint::new(x, y))
    }

    /// All waypoints in order.
    pub fn waypoints(&self) -> impl Iterator<Item = CablePoint> + '_ {
        (0..self.len()).filter_map(|i| self.waypoint(i))
    }

    /// The nominal polyline length `n L + (n - 1) swath`, m.
    #[must_use]
    pub fn path_length_m(&self) -> f64 {
        let n = self.tracks as f64;
        n * self.interval.length_m() + (n - 1.0) * self.swath_m
    }
}

/// What the follower asks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LawnmowerCommand {
    /// Desired course relative to `x_c`, rad (LOS along the current leg).
    pub heading_rad_cable: f64,
    /// True once the last leg has been completed.
    pub done: bool,
    /// The end of the current leg (the last waypoint once done).
    pub target: CablePoint,
    /// Cross-track error on the current leg, m (positive to starboard).
    pub cross_track_m: f64,
}

/// Follows a [`Lawnmower`] plan leg by leg with [`Los`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LawnmowerFollower {
    plan: Lawnmower,
    los: Los,
    leg: usize,
}

impl LawnmowerFollower {
    /// A follower at the first leg (waypoint 0 to waypoint 1).
    ///
    /// ```
    /// use cable_frame::{CablePoint, CablePose, SurveyInterval};
    /// use cable_detect_tiles::SurveyDirection;
    /// use cable_search::{Lawnmower, LawnmowerFollower, Los};
    /// let interval = SurveyInterval::try_new(0.0, 50.0).map_err(|_| cable_search::Error::NonFinite)?;
    /// let plan = Lawnmower::try_new(interval, 2.0, 2.0, SurveyDirection::Increasing)?;
    /// let mut follower = LawnmowerFollower::new(plan, Los::try_new(2.0)?);
    /// let pose = CablePose { position: CablePoint::new(0.0, -1.0), heading_rad: 0.0 };
    /// let cmd = follower.step(pose)?;
    /// assert!(!cmd.done && cmd.heading_rad_cable.abs() < 1e-12); // on track 0, along +x_c
    /// # Ok::<(), cable_search::Error>(())
    /// ```
    #[must_use]
    pub fn new(plan: Lawnmower, los: Los) -> Self {
        Self { plan, los, leg: 0 }
    }

    /// The plan.
    #[must_use]
    pub fn plan(&self) -> &Lawnmower {
        &self.plan
    }

    /// Index of the current leg (from waypoint `leg` to `leg + 1`).
    #[must_use]
    pub fn leg_index(&self) -> usize {
        self.leg
    }

    /// True once every leg has been flown.
    #[must_use]
    pub fn is_done(&self) -> bool {
        self.leg + 1 >= self.plan.len()
    }

    /// Steers along the current leg, first moving on past every leg whose end the
    /// vehicle's along-leg progress has passed (`s >= length`).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN / infinite pose; the follower is unchanged.
    pub fn step(&mut self, pose_in_cable: CablePose) -> Result<LawnmowerCommand, Error> {
        if !(pose_in_cable.position.is_finite() && pose_in_cable.heading_rad.is_finite()) {
            return Err(Error::NonFinite);
        }
        let position = pose_in_cable.position;
        let mut leg = self.leg;
        let mut last_output = None;
        // At most one pass over the legs: bounded, and each leg is checked once.
        while let (Some(a), Some(b)) = (self.plan.waypoint(leg), self.plan.waypoint(leg + 1)) {
            let segment = PathSegment::try_new(a, b)?;
            let out = self.los.steer(&segment, position)?;
            if out.remaining_m > 0.0 {
                self.leg = leg;
                return Ok(LawnmowerCommand {
                    heading_rad_cable: out.desired_rad,
                    done: false,
                    target: b,
                    cross_track_m: out.cross_track_m,
                });
            }
            last_output = Some((out, b));
            leg += 1;
        }
        self.leg = leg;
        let (heading, target, cross) = match last_output {
            Some((out, b)) => (out.path_angle_rad, b, out.cross_track_m),
            // Already done on an earlier call: hold the last leg's direction.
            None => {
                let prev = leg.saturating_sub(1);
                match (self.plan.waypoint(prev), self.plan.waypoint(leg)) {
                    (Some(a), Some(b)) => {
                        let segment = PathSegment::try_new(a, b)?;
                        let cross = segment.track_errors(position).cross_track_m;
                        (segment.path_angle_rad(), b, cross)
                    }
                    _ => (0.0, position, 0.0),
                }
            }
        };
        Ok(LawnmowerCommand {
            heading_rad_cable: heading,
            done: true,
            target,
            cross_track_m: cross,
        })
    }
}
