//! The forward map world -> (KP, DCC), its inverse, headings and resampling.
//!
//! The equations are in the [parent module](super); this file keeps their order: legs and
//! wedges as candidate regions, the smallest `|DCC|` among them, the nearest point when no
//! region holds the point.

use core::ops::Range;

use nalgebra::{Point2, Vector2};

use super::{KpHint, RouteFrame, RouteVertex};
use crate::angle::wrap_angle_rad;
use crate::error::Error;
use crate::frame::{CablePoint, CablePose};
use crate::pose::{BodyOffset, Pose2};
use crate::resample::SurveyInterval;
use crate::track_frame::TrackPose;

/// The starboard normal `n = t` turned +90 degrees (NED: north turns to east).
fn normal(tangent: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-tangent.y, tangent.x)
}

/// `c_j(d)`: how far the bisector at `vertex` cuts into a leg at cross offset `d`; zero on
/// the outer side and at a point without a turn.
fn cut_back_m(vertex: &RouteVertex, d: f64) -> f64 {
    if d * vertex.turn_rad > 0.0 {
        d.abs() * vertex.tan_half_turn
    } else {
        0.0
    }
}

/// A point located in the route frame, with the route's local tangent there and the
/// map's KP rates in the tangent's basis (`dKP = kp_rate ds + kp_per_dcc dd`; `dDCC = dd`).
#[derive(Clone, Copy)]
struct Located {
    point: CablePoint,
    tangent: Vector2<f64>,
    kp_rate: f64,
    kp_per_dcc: f64,
}

impl Located {
    /// A point where the map is a rotation and translation about `tangent`.
    fn rigid(point: CablePoint, tangent: Vector2<f64>) -> Self {
        Self {
            point,
            tangent,
            kp_rate: 1.0,
            kp_per_dcc: 0.0,
        }
    }
}

/// `dc_j/dd`: how fast the bisector's cut-back at `vertex` grows with the cross offset `d`.
fn cut_back_rate(vertex: &RouteVertex, d: f64) -> f64 {
    if d * vertex.turn_rad > 0.0 {
        d.signum() * vertex.tan_half_turn
    } else {
        0.0
    }
}

/// `(dF/ds, dF/dd)` of [`stretch`] at leg position `s` and cross offset `d`, with the
/// cut-backs `a = c_k(d)`, `b = L - c_k+1(d)` and their rates `da/dd`, `db/dd`.
fn stretch_rates(a: f64, b: f64, rates: (f64, f64), length: f64, s: f64) -> (f64, f64) {
    let (da, db) = rates;
    let (m0, m1) = (2.0 * a, 2.0 * b - length);
    if m0 > m1 {
        let span = b - a;
        let along = length / span;
        (along, along * (-da - (s - a) * (db - da) / span))
    } else if s < m0 {
        (2.0, -2.0 * da)
    } else if s > m1 {
        (2.0, -2.0 * db)
    } else {
        (1.0, 0.0)
    }
}

impl RouteFrame<'_> {
    /// A world point (north, east) in the route frame: `along_m` = KP, `normal_m` = DCC.
    ///
    /// With `hint`, only the legs whose KP range meets the hint's window are searched
    /// (O(log m + w)); without, every leg (O(m)). See the [module documentation](crate::route_frame) for
    /// the mapping in each region and how ties are broken.
    ///
    /// ```
    /// use cable_frame::{KpHint, RouteFrame, RouteVertex};
    /// use cable_frame::nalgebra::Point2;
    /// // A hairpin: north 200 m, east 20 m, back south 200 m.
    /// let prior = [
    ///     Point2::new(0.0, 0.0), Point2::new(200.0, 0.0),
    ///     Point2::new(200.0, 20.0), Point2::new(0.0, 20.0),
    /// ];
    /// let mut storage = [RouteVertex::default(); 4];
    /// let route = RouteFrame::build(&prior, &mut storage)?;
    /// let p = Point2::new(100.0, 8.0);
    /// // Nearest is the first leg, 8 m to starboard ...
    /// let near = route.to_route(&p, None)?;
    /// assert!((near.along_m - 100.0).abs() < 1e-9 && (near.normal_m - 8.0).abs() < 1e-9);
    /// // ... but a vehicle following the return leg sees it 12 m to starboard of that.
    /// let back = route.to_route(&p, Some(KpHint::try_new(300.0, 50.0)?))?;
    /// assert!((back.along_m - 320.0).abs() < 1e-9 && (back.normal_m - 12.0).abs() < 1e-9);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite coordinate, or one so far from the route
    /// that its offset overflows.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn to_route(&self, world: &Point2<f64>, hint: Option<KpHint>) -> Result<CablePoint, Error> {
        self.locate(world, hint).map(|l| l.point)
    }

    /// A route-frame point (KP, DCC) in world coordinates: `V_k + s t_k + d n_k` on the leg
    /// that holds the KP, with `s` stretched between the leg's bisectors as the forward map
    /// does. A KP at a vertex takes the leg before it; beyond either end the end legs
    /// extend straight. O(log m).
    ///
    /// ```
    /// use cable_frame::{CablePoint, RouteFrame, RouteVertex};
    /// use cable_frame::nalgebra::Point2;
    /// let prior = [Point2::new(0.0, 0.0), Point2::new(0.0, 50.0), Point2::new(50.0, 100.0)];
    /// let mut storage = [RouteVertex::default(); 3];
    /// let route = RouteFrame::build(&prior, &mut storage)?;
    /// // 10 m along the first leg (due east), 2 m to starboard (south).
    /// let p = route.to_world(&CablePoint::new(10.0, 2.0))?;
    /// assert!((p - Point2::new(-2.0, 10.0)).norm() < 1e-9);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite coordinate, or a result that overflows.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn to_world(&self, route: &CablePoint) -> Result<Point2<f64>, Error> {
        self.unlocate(route).map(|(p, _)| p)
    }

    /// A vehicle pose in the route frame: its position located as by
    /// [`RouteFrame::to_route`], its heading relative to the route's local tangent there (the
    /// leg's, or in an outer wedge the direction square to the radius from the vertex). The
    /// tangent turns continuously through an outer wedge; across an inner bisector it steps
    /// from one leg's heading to the next, as the polyline does.
    ///
    /// # Errors
    /// As [`RouteFrame::to_route`].
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn pose_to_route(&self, pose: &Pose2, hint: Option<KpHint>) -> Result<CablePose, Error> {
        self.locate_pose(pose, hint).map(|at| at.pose)
    }

    /// As [`RouteFrame::pose_to_route`], with the world heading of the local tangent there
    /// and the map's KP rates (see [`TrackPose`]).
    pub(crate) fn locate_pose(
        &self,
        pose: &Pose2,
        hint: Option<KpHint>,
    ) -> Result<TrackPose, Error> {
        let located = self.locate(&pose.position(), hint)?;
        let tangent_rad = libm::atan2(located.tangent.y, located.tangent.x);
        let route = CablePose {
            position: located.point,
            heading_rad: wrap_angle_rad(pose.heading_rad() - tangent_rad),
        };
        Ok(TrackPose {
            pose: route,
            tangent_rad,
            kp_rate: located.kp_rate,
            kp_per_dcc: located.kp_per_dcc,
        })
    }

    /// A route-frame pose in the world: the inverse of [`RouteFrame::pose_to_route`], with
    /// the position from [`RouteFrame::to_world`] and the heading relative to that leg.
    ///
    /// # Errors
    /// As [`RouteFrame::to_world`], and [`Error::NonFinite`] for a non-finite heading.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn route_pose_to_world(&self, pose: &CablePose) -> Result<Pose2, Error> {
        let (p, vertex) = self.unlocate(&pose.position)?;
        Pose2::try_new(
            p.x,
            p.y,
            wrap_angle_rad(pose.heading_rad + vertex.heading_rad),
        )
    }

    /// The paper's observation projection into the route frame: the detection at body
    /// offset `offset` from a vehicle at `pose` (the pose when the image was taken),
    /// `H_IB t_BB'`, located as by [`RouteFrame::to_route`].
    ///
    /// ```
    /// use cable_frame::{BodyOffset, Pose2, RouteFrame, RouteVertex};
    /// use cable_frame::nalgebra::Point2;
    /// let prior = [Point2::new(0.0, 0.0), Point2::new(100.0, 0.0), Point2::new(200.0, 50.0)];
    /// let mut storage = [RouteVertex::default(); 3];
    /// let route = RouteFrame::build(&prior, &mut storage)?;
    /// // Heading north along the first leg at KP 40, a cable seen 3 m to starboard.
    /// let pose = Pose2::try_new(40.0, 0.0, 0.0)?;
    /// let seen = route.project_detection(&pose, &BodyOffset::try_new(0.0, 3.0)?, None)?;
    /// assert!((seen.along_m - 40.0).abs() < 1e-9 && (seen.normal_m - 3.0).abs() < 1e-9);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`RouteFrame::to_route`].
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn project_detection(
        &self,
        pose: &Pose2,
        offset: &BodyOffset,
        hint: Option<KpHint>,
    ) -> Result<CablePoint, Error> {
        self.to_route(&pose.body_to_world(offset), hint)
    }

    /// The prior's tangent heading (from north towards east) at KP `kp_m`: the heading of
    /// the leg that holds it (the leg before at a vertex, the end legs beyond the ends).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite KP.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn heading_at_rad(&self, kp_m: f64) -> Result<f64, Error> {
        if !kp_m.is_finite() {
            return Err(Error::NonFinite);
        }
        self.leg_at(kp_m)
            .map(|(vertex, _)| vertex.heading_rad)
            .ok_or(Error::TooFewPoints)
    }

    /// A world heading as an angle relative to the route's tangent at `kp_m`, in
    /// `[-pi, pi]`, positive towards starboard (+DCC).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinite input.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn heading_to_route_rad(&self, kp_m: f64, world_heading_rad: f64) -> Result<f64, Error> {
        if !world_heading_rad.is_finite() {
            return Err(Error::NonFinite);
        }
        Ok(wrap_angle_rad(
            world_heading_rad - self.heading_at_rad(kp_m)?,
        ))
    }

    /// An angle relative to the route's tangent at `kp_m` as a world heading from north, in
    /// `[-pi, pi]`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinite input.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn heading_to_world_rad(&self, kp_m: f64, route_heading_rad: f64) -> Result<f64, Error> {
        if !route_heading_rad.is_finite() {
            return Err(Error::NonFinite);
        }
        Ok(wrap_angle_rad(
            route_heading_rad + self.heading_at_rad(kp_m)?,
        ))
    }

    /// The survey interval from KP 0 to the route's length.
    ///
    /// # Errors
    /// None for a built frame (its length is positive and finite); the `Result` is that of
    /// [`SurveyInterval::try_new`].
    pub fn prior_interval(&self) -> Result<SurveyInterval, Error> {
        SurveyInterval::try_new(0.0, self.length_m())
    }

    /// Resamples the prior into `n` nodes evenly spaced in KP over `interval`, written to
    /// the first `n` entries of `out` as route-frame points `(KP_i, 0)` (the prior lies on
    /// DCC 0); returns that filled part. Node `i` is at
    /// `KP_i = start + i (end - start) / (n - 1)`, the last exactly at `end`. O(n).
    ///
    /// ```
    /// use cable_frame::{CablePoint, RouteFrame, RouteVertex};
    /// use cable_frame::nalgebra::Point2;
    /// let prior = [Point2::new(0.0, 0.0), Point2::new(60.0, 0.0), Point2::new(60.0, 60.0)];
    /// let mut storage = [RouteVertex::default(); 3];
    /// let route = RouteFrame::build(&prior, &mut storage)?;
    /// let mut nodes = [CablePoint::default(); 16];
    /// let nodes = route.resample_into(route.prior_interval()?, 13, &mut nodes)?;
    /// assert_eq!(nodes.len(), 13);
    /// assert!((nodes[1].along_m - 10.0).abs() < 1e-12 && nodes[1].normal_m == 0.0);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::TooFewNodes`] for `n < 2`, [`Error::CapacityExceeded`] for `n > out.len()`,
    /// [`Error::IntervalOutsidePrior`] unless `0 <= start` and `end <= length`. On error
    /// `out` is untouched.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn resample_into<'o>(
        &self,
        interval: SurveyInterval,
        n: usize,
        out: &'o mut [CablePoint],
    ) -> Result<&'o mut [CablePoint], Error> {
        let nodes = self.nodes_of(interval, n, out)?;
        for (i, node) in nodes.iter_mut().enumerate() {
            *node = CablePoint::new(node_kp_m(interval, n, i), 0.0);
        }
        Ok(nodes)
    }

    /// As [`RouteFrame::resample_into`], with the nodes' world positions on the prior.
    /// O(n log m).
    ///
    /// ```
    /// use cable_frame::{RouteFrame, RouteVertex};
    /// use cable_frame::nalgebra::Point2;
    /// let prior = [Point2::new(0.0, 0.0), Point2::new(60.0, 0.0), Point2::new(60.0, 60.0)];
    /// let mut storage = [RouteVertex::default(); 3];
    /// let route = RouteFrame::build(&prior, &mut storage)?;
    /// let mut nodes = [Point2::origin(); 5];
    /// let nodes = route.resample_world_into(route.prior_interval()?, 5, &mut nodes)?;
    /// assert!((nodes[3] - Point2::new(60.0, 30.0)).norm() < 1e-12);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`RouteFrame::resample_into`].
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn resample_world_into<'o>(
        &self,
        interval: SurveyInterval,
        n: usize,
        out: &'o mut [Point2<f64>],
    ) -> Result<&'o mut [Point2<f64>], Error> {
        let nodes = self.nodes_of(interval, n, out)?;
        for (i, node) in nodes.iter_mut().enumerate() {
            let kp_m = node_kp_m(interval, n, i);
            *node = match self.leg_at(kp_m) {
                Some((v, _)) => self.origin + v.position + (kp_m - v.kp_m) * v.tangent,
                None => self.origin,
            };
        }
        Ok(nodes)
    }

    /// Checks a resampling request and returns the part of `out` it fills.
    fn nodes_of<'o, T>(
        &self,
        interval: SurveyInterval,
        n: usize,
        out: &'o mut [T],
    ) -> Result<&'o mut [T], Error> {
        if n < 2 {
            return Err(Error::TooFewNodes);
        }
        let capacity = out.len();
        if interval.start_m() < 0.0 || interval.end_m() > self.length_m() {
            return Err(Error::IntervalOutsidePrior);
        }
        out.get_mut(..n).ok_or(Error::CapacityExceeded {
            requested: n,
            capacity,
        })
    }

    /// The leg that holds `kp_m` (the one before a vertex's KP; the first before 0, the
    /// last beyond the end): its start vertex and its end vertex.
    fn leg_at(&self, kp_m: f64) -> Option<(&RouteVertex, &RouteVertex)> {
        let legs = self.vertices.len().checked_sub(1)?;
        let end = self
            .vertices
            .partition_point(|v| v.kp_m < kp_m)
            .max(1)
            .min(legs);
        Some((self.vertices.get(end - 1)?, self.vertices.get(end)?))
    }

    /// The smallest [`RouteFrame::inner_reach_m`] over the ends of the legs the hint allows
    /// (over the whole route without one).
    pub(crate) fn inner_reach_within_m(&self, hint: Option<KpHint>) -> f64 {
        let legs = self.legs_for(hint);
        (legs.start..=legs.end)
            .filter_map(|i| self.inner_reach_m(i))
            .fold(f64::INFINITY, f64::min)
    }

    /// The legs to search for a hint: those whose KP range meets its window; all without.
    fn legs_for(&self, hint: Option<KpHint>) -> Range<usize> {
        let legs = self.vertices.len().saturating_sub(1);
        let Some(hint) = hint else {
            return 0..legs;
        };
        let low = hint.kp_m - hint.half_width_m;
        let high = hint.kp_m + hint.half_width_m;
        let first = self
            .vertices
            .partition_point(|v| v.kp_m < low)
            .saturating_sub(1)
            .min(legs.saturating_sub(1));
        let end = self
            .vertices
            .partition_point(|v| v.kp_m <= high)
            .min(legs)
            .max(first + 1);
        first..end
    }

    /// The forward map of the module documentation, over the legs the hint allows.
    fn locate(&self, world: &Point2<f64>, hint: Option<KpHint>) -> Result<Located, Error> {
        let r = world - self.origin;
        if !(r.x.is_finite() && r.y.is_finite()) {
            return Err(Error::NonFinite);
        }
        let legs = self.legs_for(hint);
        let last_leg = self.vertices.len().saturating_sub(2);
        let mut best: Option<(f64, Located)> = None;
        let mut offer = |distance: f64, located: Located| {
            if best.is_none_or(|(d, _)| distance < d) {
                best = Some((distance, located));
            }
        };
        for k in legs.clone() {
            let (Some(v0), Some(v1)) = (self.vertices.get(k), self.vertices.get(k + 1)) else {
                break;
            };
            let t = v0.tangent;
            let rel = r - v0.position;
            let s = rel.dot(&t);
            let d = rel.dot(&normal(t));
            let length = v0.length_m;
            // Regions 1 and 3: along the leg between its bisectors, or beyond an end.
            let kp = if k == 0 && s < 0.0 {
                Some(s)
            } else if k == last_leg && s > length {
                Some(v1.kp_m + (s - length))
            } else {
                let a = cut_back_m(v0, d);
                let b = length - cut_back_m(v1, d);
                (a <= s && s <= b && a < b).then(|| v0.kp_m + stretch(a, b, length, s))
            };
            if let Some(kp) = kp {
                let (kp_rate, kp_per_dcc) = if (k == 0 && s < 0.0) || (k == last_leg && s > length)
                {
                    (1.0, 0.0)
                } else {
                    let a = cut_back_m(v0, d);
                    let b = length - cut_back_m(v1, d);
                    let rates = (cut_back_rate(v0, d), -cut_back_rate(v1, d));
                    stretch_rates(a, b, rates, length, s)
                };
                offer(
                    d.abs(),
                    Located {
                        point: CablePoint::new(kp, d),
                        tangent: t,
                        kp_rate,
                        kp_per_dcc,
                    },
                );
            }
            // Region 2: the outer wedge at the leg's end, when the next leg is searched too.
            if k + 1 < legs.end && v1.turn_rad != 0.0 {
                let rel1 = r - v1.position;
                if rel1.dot(&t) >= 0.0 && rel1.dot(&v1.tangent) <= 0.0 {
                    let radius = rel1.norm();
                    let outer = -v1.turn_rad.signum();
                    let tangent = if radius > 0.0 {
                        let unit = rel1 / radius;
                        outer * Vector2::new(unit.y, -unit.x)
                    } else {
                        t
                    };
                    // KP does not change round the wedge; moving along its tangent keeps
                    // the point where it is in the frame, the rigid rule keeps DCC right.
                    offer(
                        radius,
                        Located::rigid(CablePoint::new(v1.kp_m, outer * radius), tangent),
                    );
                }
            }
        }
        if let Some((_, located)) = best {
            return Ok(located);
        }
        // Region 5: no region holds the point; its nearest point on the searched legs.
        let mut nearest: Option<(f64, Located)> = None;
        for k in legs {
            let Some(v0) = self.vertices.get(k) else {
                break;
            };
            let t = v0.tangent;
            let rel = r - v0.position;
            let s = rel.dot(&t).max(0.0).min(v0.length_m);
            let d = rel.dot(&normal(t));
            let distance = (rel - s * t).norm();
            if nearest.is_none_or(|(n, _)| distance < n) {
                let signed = if d < 0.0 { -distance } else { distance };
                nearest = Some((
                    distance,
                    Located::rigid(CablePoint::new(v0.kp_m + s, signed), t),
                ));
            }
        }
        nearest.map(|(_, l)| l).ok_or(Error::TooFewPoints)
    }

    /// The inverse map: the world point of a route-frame point, and the leg's start vertex.
    fn unlocate(&self, route: &CablePoint) -> Result<(Point2<f64>, RouteVertex), Error> {
        if !route.is_finite() {
            return Err(Error::NonFinite);
        }
        let (v0, v1) = self.leg_at(route.along_m).ok_or(Error::TooFewPoints)?;
        let length = v0.length_m;
        let along = route.along_m - v0.kp_m;
        let d = route.normal_m;
        let beyond_start = along < 0.0 && v0.kp_m == 0.0;
        let beyond_end = along > length && v1.length_m == 0.0;
        let s = if beyond_start || beyond_end {
            // Beyond either end of the route: the end legs extend straight.
            along
        } else {
            let a = cut_back_m(v0, d);
            let b = length - cut_back_m(v1, d);
            // Inside the route, a KP off its leg by rounding of the vertices' KPs.
            unstretch(a, b, length, along.max(0.0).min(length))
        };
        let p = self.origin + v0.position + s * v0.tangent + d * normal(v0.tangent);
        if !(p.x.is_finite() && p.y.is_finite()) {
            return Err(Error::NonFinite);
        }
        Ok((p, *v0))
    }
}

/// `KP_i` of node `i` of `n` over `interval`; the last node exactly at its end, the others
/// capped by it (rounding can carry `start + i spacing` past the end).
fn node_kp_m(interval: SurveyInterval, n: usize, i: usize) -> f64 {
    if i + 1 == n {
        interval.end_m()
    } else {
        (interval.start_m() + i as f64 * interval.spacing_m(n)).min(interval.end_m())
    }
}

/// `F`: the KP along a leg of length `length` (from its start) of a point at leg position
/// `s` between the bisector cut-backs `a` (start) and `b` (end), `a < b`. Identity in the
/// middle; slope 2 over the zone of one cut-back's length before each bisector, so that a
/// bisector maps to its vertex's KP; one linear stretch when the two zones would overlap.
fn stretch(a: f64, b: f64, length: f64, s: f64) -> f64 {
    let (m0, m1) = (2.0 * a, 2.0 * b - length);
    if m0 > m1 {
        length * ((s - a) / (b - a))
    } else if s < m0 {
        2.0 * (s - a)
    } else if s > m1 {
        length - 2.0 * (b - s)
    } else {
        s
    }
}

/// `F^-1`: the leg position whose KP along the leg is `q`, for `0 <= q <= length`.
fn unstretch(a: f64, b: f64, length: f64, q: f64) -> f64 {
    let (m0, m1) = (2.0 * a, 2.0 * b - length);
    if m0 > m1 {
        a + q * ((b - a) / length)
    } else if q < m0 {
        a + 0.5 * q
    } else if q > m1 {
        b - 0.5 * (length - q)
    } else {
        q
    }
}
