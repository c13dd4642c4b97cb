//! The route frame: KP (kilometre post, arc length along the prior polyline) and DCC
//! (distance cross-course), continuous across alter-course points.
//!
//! Operators hold a cable route as a polyline of alter-course points `V_0 .. V_m-1` and
//! report positions as KP and DCC. [`RouteFrame`] is that frame: `along_m` is KP, the arc
//! length from `V_0`, and `normal_m` is DCC, positive to starboard of the route direction
//! (the leg's unit tangent `t_k` turned +90 degrees towards east in NED,
//! `n_k = (-t_k.y, t_k.x)`), the same convention as [`CableFrame`](crate::CableFrame)'s `y_c`.
//!
//! # The mapping, region by region
//!
//! Leg `k` runs from `V_k` to `V_k+1` with length `L_k`, and `K_k` is the KP of `V_k`
//! (`K_0 = 0`, `K_k+1 = K_k + L_k`). At an interior vertex the route turns by
//! `phi_j = wrap(heading_j - heading_j-1)`, positive to starboard; the *inner* side of the
//! bend is the DCC sign of `phi_j`, the *outer* side the other. For a point `p`, leg `k`
//! gives the along and cross coordinates
//!
//! ```text
//! s_k = (p - V_k) . t_k,     d_k = (p - V_k) . n_k
//! ```
//!
//! 1. **Along a leg** the region of leg `k` at cross offset `d` is `a_k(d) <= s <= b_k(d)`,
//!    bounded at each end by the vertex's normal on the outer side and by its bisector on
//!    the inner side, with `KP = K_k + F(s_k)` and `DCC = d_k`:
//!
//!    ```text
//!    c_j(d) = |d| tan(|phi_j| / 2)  if d phi_j > 0 (inner side), else 0
//!    a = c_k(d),   b = L_k - c_k+1(d),   m0 = 2a,   m1 = 2b - L_k
//!    F(s)   = 2 (s - a)             for a  <= s < m0
//!           = s                     for m0 <= s <= m1
//!           = L_k - 2 (b - s)       for m1 <  s <= b
//!    F(s)   = L_k (s - a) / (b - a) when m0 > m1 (the two zones would overlap)
//!    ```
//!
//!    Away from the bends (`m0 <= s <= m1`), on the prior itself, and wherever `d` lies on
//!    the outer side of both of the leg's bends, this is the nearest-point projection onto
//!    the leg, `KP = K_k + s_k`. On
//!    the inner side, within one cut-back `c` before the bisector, KP runs at twice the rate
//!    of `s`, so that the bisector maps to the vertex's KP from both legs: the
//!    nearest-point projection alone jumps by `2 |d| tan(|phi| / 2)` there, this does not.
//!    The DCC is continuous too, since a point of the bisector is equally far from both
//!    legs. `F` is continuous in `s` and in `d` (at `m0 = m1` both forms have slope 2).
//! 2. **In the outer wedge** of an interior vertex, between the two legs' normals at `V_j`
//!    (`s_j-1 >= L_j-1` and `s_j <= 0`), every point maps to the vertex's KP:
//!    `KP = K_j`, `DCC = +/-|p - V_j|` (the sign of the outer side). Its local tangent
//!    turns with the radius `p - V_j`, from `t_j-1` to `t_j`.
//! 3. **Beyond the ends** the first and last legs extend straight: `KP = s_0 < 0` behind
//!    `V_0` and `KP = K_m-1 + s - L` past the last point.
//! 4. **Where regions overlap** (a point near two distant parts of the route, e.g. across
//!    a hairpin, or far outside a bend, where several legs' regions reach), the candidate
//!    with the smallest `|DCC|` wins, the earlier leg on a tie. This is the ambiguity of
//!    any route frame: the map jumps on the line equidistant from the two parts. A
//!    [`KpHint`] resolves it the way a tracker can, from its last KP: only legs whose KP
//!    range meets `[kp - w, kp + w]` are candidates.
//! 5. **Where no region holds the point** (inside a bend, beyond the reach below, where a
//!    short leg's two bisectors cross), the point maps to its nearest point on the legs
//!    searched, `DCC` its signed distance. This region is outside the one-to-one range and
//!    the map is not guaranteed continuous there.
//!
//! # Where the map is one-to-one
//!
//! Leg `k`'s region is a proper band at offset `d` while `a_k(d) < b_k(d)`, i.e. while
//! `|d| (tan(|phi_k|/2) + tan(|phi_k+1|/2)) < L_k` counting only the vertices whose inner
//! side is `d`'s side. [`RouteFrame::inner_reach_m`] is that bound for the two legs at a
//! vertex and [`RouteFrame::one_to_one_reach_m`] its minimum over the route (within half
//! of it, `F` is the three-piece form and KP is 2-Lipschitz in `s`). For `|DCC|` below the
//! reach, outside the outer wedges' interiors, and where no other part of the route is
//! nearer (or the hint excludes it), world -> route -> world is the identity. The inverse
//! [`RouteFrame::to_world`], `p = V_k + s t_k + d n_k` with `s = F^-1(KP - K_k)`, is a
//! right inverse (route -> world -> route is the identity) for every `|DCC|` below the
//! reach under the same proviso; a point inside an outer wedge comes back on the wedge's
//! first edge (the normal of leg `j-1` at `V_j`), since the whole wedge shares one KP.
//! Beyond the reach the inverse still returns a point, but not one that maps back.
//!
//! # Straight priors
//!
//! On one leg, or collinear points, every turn is zero (or rounding-small) and the map is
//! the rotation and translation of [`CableFrame`](crate::CableFrame): the cable frame's
//! origin is the prior's centroid and the route frame's is `V_0`, so
//! `route = cable - frame.world_to_cable(V_0)` component by component (up to rounding,
//! tested to 1e-9 m for coordinates up to 1e5 m), and headings relative to the route equal
//! those relative to `x_c`.
//!
//! # Storage, precision and cost
//!
//! The frame keeps, per alter-course point, a [`RouteVertex`] (position, KP, the following
//! leg's tangent and length, the turn) in storage the caller provides (`&mut
//! [RouteVertex]`): a 100-point route fits a microcontroller's static array, a 100,000-point
//! route a host's `Vec`, and neither the frame (a slice and an origin, `Copy`) nor its users
//! carry a capacity parameter. The alternative, a const-generic capacity inside the frame,
//! would put 100,000 vertices on the stack of whoever builds it.
//!
//! Everything is `f64`, with positions stored relative to `V_0`, so world coordinates may be
//! UTM-sized: on a 100 km route at a 5.6e6 m northing, round trips world -> route -> world
//! stay within 1e-9 m, the resolution of the world coordinates themselves (tested to
//! 1e-8 m). A lookup without a hint tests every leg, O(m); with a hint it binary-searches
//! the legs and tests only the `w` legs in the window, O(log m + w). The inverse is
//! O(log m).

mod map;

use nalgebra::{Point2, Vector2};

use crate::angle::wrap_angle_rad;
use crate::error::Error;

/// One alter-course point of a [`RouteFrame`], as the frame keeps it in caller storage.
///
/// Create storage with `[RouteVertex::default(); N]` (or a `Vec` on a host) and let
/// [`RouteFrame::build`] fill it; the fields are private so that only a validated frame
/// writes them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RouteVertex {
    /// Position relative to the route's first point, metres (north, east).
    position: Vector2<f64>,
    /// KP of this point, metres.
    kp_m: f64,
    /// Unit tangent of the following leg (of the last leg at the last point).
    tangent: Vector2<f64>,
    /// Length of the following leg (zero at the last point), metres.
    length_m: f64,
    /// Heading of the following leg (of the last leg at the last point), radians.
    heading_rad: f64,
    /// Alter course at this point, positive to starboard; zero at both ends.
    turn_rad: f64,
    /// `tan(|turn| / 2)`, the bisector's cut-back per metre of inner offset.
    tan_half_turn: f64,
}

/// Where to look for a point along the route: the legs whose KP range meets
/// `[kp_m - half_width_m, kp_m + half_width_m]`.
///
/// A tracker passes its last KP and a window a little wider than the distance it can have
/// travelled since, so that a point across a hairpin or a loop is not taken for the nearer
/// leg.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KpHint {
    kp_m: f64,
    half_width_m: f64,
}

impl KpHint {
    /// A search window of `half_width_m` either side of `kp_m`.
    ///
    /// ```
    /// use cable_frame::KpHint;
    /// let hint = KpHint::try_new(1_250.0, 50.0)?;
    /// assert_eq!(hint.kp_m(), 1_250.0);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinite input, [`Error::NegativeLength`] for a
    /// negative half width.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn try_new(kp_m: f64, half_width_m: f64) -> Result<Self, Error> {
        if !(kp_m.is_finite() && half_width_m.is_finite()) {
            return Err(Error::NonFinite);
        }
        if half_width_m < 0.0 {
            return Err(Error::NegativeLength);
        }
        Ok(Self { kp_m, half_width_m })
    }

    /// The KP the window is centred on, metres.
    #[must_use]
    pub fn kp_m(&self) -> f64 {
        self.kp_m
    }

    /// Half the window's width, metres.
    #[must_use]
    pub fn half_width_m(&self) -> f64 {
        self.half_width_m
    }
}

/// The route frame over a prior polyline: KP along the arc length, DCC across it.
///
/// See the [module documentation](crate::route_frame) for the mapping in every region.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RouteFrame<'a> {
    /// The first prior point, in world coordinates.
    origin: Point2<f64>,
    /// At least two vertices with distinct positions, KP strictly increasing.
    vertices: &'a [RouteVertex],
}

impl<'a> RouteFrame<'a> {
    /// The largest alter course accepted at one point: 179 degrees. A leg that goes
    /// straight back (180 degrees) has no bisector; a larger turn over several points, a
    /// hairpin, is fine.
    pub const MAX_TURN_RAD: f64 = core::f64::consts::PI * (179.0 / 180.0);

    /// Builds the frame from prior alter-course points (world north, east, metres, in
    /// route order), writing one [`RouteVertex`] per distinct point into `storage`.
    ///
    /// Consecutive points that coincide (closer than `1e-12` times the largest coordinate,
    /// or `1e-12` m) are one point: only the first is kept. Time O(m), no allocation.
    ///
    /// ```
    /// use cable_frame::{CablePoint, RouteFrame, RouteVertex};
    /// use cable_frame::nalgebra::Point2;
    /// // North 100 m, then east 100 m: a 90 degree alter course to starboard.
    /// let prior = [Point2::new(0.0, 0.0), Point2::new(100.0, 0.0), Point2::new(100.0, 100.0)];
    /// let mut storage = [RouteVertex::default(); 8];
    /// let route = RouteFrame::build(&prior, &mut storage)?;
    /// assert_eq!(route.length_m(), 200.0);
    /// // 5 m to port of the second leg, 30 m after the alter course.
    /// let c = route.to_route(&Point2::new(105.0, 30.0), None)?;
    /// assert!((c.along_m - 130.0).abs() < 1e-9 && (c.normal_m + 5.0).abs() < 1e-9);
    /// assert!((route.to_world(&c)? - Point2::new(105.0, 30.0)).norm() < 1e-9);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::TooFewPoints`] for fewer than two points, [`Error::NonFinite`] for a NaN or
    /// infinite coordinate (or coordinates so large that their differences overflow),
    /// [`Error::CoincidentPoints`] when fewer than two distinct points remain,
    /// [`Error::Reversal`] for an alter course beyond [`RouteFrame::MAX_TURN_RAD`], and
    /// [`Error::CapacityExceeded`] when `storage` holds fewer entries than distinct points.
    /// On error `storage` is untouched.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn build(prior: &[Point2<f64>], storage: &'a mut [RouteVertex]) -> Result<Self, Error> {
        if prior.len() < 2 {
            return Err(Error::TooFewPoints);
        }
        if prior.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
            return Err(Error::NonFinite);
        }
        // Validate everything before the first write, so that a bad prior leaves storage
        // as it was.
        let count = scan(prior, None)?;
        if count < 2 {
            return Err(Error::CoincidentPoints);
        }
        if count > storage.len() {
            return Err(Error::CapacityExceeded {
                requested: count,
                capacity: storage.len(),
            });
        }
        let vertices = storage.get_mut(..count).ok_or(Error::CapacityExceeded {
            requested: count,
            capacity: 0,
        })?;
        scan(prior, Some(vertices))?;
        let origin = prior.first().copied().ok_or(Error::TooFewPoints)?;
        Ok(Self { origin, vertices })
    }

    /// The first prior point (KP 0, DCC 0) in world coordinates.
    #[must_use]
    pub fn origin(&self) -> Point2<f64> {
        self.origin
    }

    /// The route's length: the KP of its last point, metres.
    #[must_use]
    pub fn length_m(&self) -> f64 {
        self.vertices.last().map_or(0.0, |v| v.kp_m)
    }

    /// The number of distinct alter-course points (at least two).
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        self.vertices.len()
    }

    /// Alter-course point `index` in world coordinates, `None` beyond the last.
    #[must_use]
    pub fn vertex(&self, index: usize) -> Option<Point2<f64>> {
        self.vertices.get(index).map(|v| self.origin + v.position)
    }

    /// The KP of alter-course point `index`, metres, `None` beyond the last.
    #[must_use]
    pub fn vertex_kp_m(&self, index: usize) -> Option<f64> {
        self.vertices.get(index).map(|v| v.kp_m)
    }

    /// The alter course at point `index` (positive to starboard, zero at both ends), `None`
    /// beyond the last.
    #[must_use]
    pub fn turn_rad(&self, index: usize) -> Option<f64> {
        self.vertices.get(index).map(|v| v.turn_rad)
    }

    /// How far into the inner side of the bend at point `index` the map stays one-to-one,
    /// metres: `min_k L_k / (tan(|phi_k|/2) + tan(|phi_k+1|/2))` over its two legs, each
    /// tangent counted only when that leg end's inner side is this bend's inner side.
    /// Infinite at the ends and at a point without a turn; `None` beyond the last point.
    ///
    /// ```
    /// use cable_frame::{RouteFrame, RouteVertex};
    /// use cable_frame::nalgebra::Point2;
    /// let prior = [Point2::new(0.0, 0.0), Point2::new(100.0, 0.0), Point2::new(100.0, 40.0)];
    /// let mut storage = [RouteVertex::default(); 3];
    /// let route = RouteFrame::build(&prior, &mut storage)?;
    /// // A 90 degree bend: the bisector cuts back 1 m per metre of inner offset, and the
    /// // second leg is 40 m long.
    /// assert!((route.inner_reach_m(1).unwrap_or(0.0) - 40.0).abs() < 1e-9);
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    #[must_use]
    pub fn inner_reach_m(&self, index: usize) -> Option<f64> {
        let vertex = self.vertices.get(index)?;
        if vertex.turn_rad == 0.0 {
            return Some(f64::INFINITY);
        }
        let side = vertex.turn_rad;
        let leg_reach = |start: usize| match (
            self.vertices.get(start),
            start.checked_add(1).and_then(|e| self.vertices.get(e)),
        ) {
            (Some(a), Some(b)) => {
                let cut = |v: &RouteVertex| {
                    if v.turn_rad * side > 0.0 {
                        v.tan_half_turn
                    } else {
                        0.0
                    }
                };
                a.length_m / (cut(a) + cut(b))
            }
            _ => f64::INFINITY,
        };
        let before = index.checked_sub(1).map_or(f64::INFINITY, leg_reach);
        Some(before.min(leg_reach(index)))
    }

    /// The smallest [`RouteFrame::inner_reach_m`] over the route: for `|DCC|` below it the
    /// map is one-to-one near every alter-course point (infinite for a straight route).
    #[must_use]
    pub fn one_to_one_reach_m(&self) -> f64 {
        (0..self.vertices.len())
            .filter_map(|i| self.inner_reach_m(i))
            .fold(f64::INFINITY, f64::min)
    }
}

/// Walks `prior`, dropping coincident consecutive points, and returns the number of
/// distinct points; with `out`, writes them there (the caller has checked its length).
fn scan(prior: &[Point2<f64>], mut out: Option<&mut [RouteVertex]>) -> Result<usize, Error> {
    let Some(origin) = prior.first() else {
        return Err(Error::TooFewPoints);
    };
    let scale = prior
        .iter()
        .fold(1.0_f64, |m, p| m.max(p.x.abs()).max(p.y.abs()));
    let tolerance = 1e-12 * scale;
    // The last kept point: its index in `prior`, position and KP; and the previous leg's
    // heading (none at the first point).
    let mut last_index = 0_usize;
    let mut last = Vector2::zeros();
    let mut kp_m = 0.0_f64;
    let mut previous_heading: Option<f64> = None;
    let mut count = 1_usize;
    for (index, p) in prior.iter().enumerate().skip(1) {
        let position = p - origin;
        let leg = position - last;
        let length_m = leg.norm();
        if !(length_m.is_finite() && position.x.is_finite() && position.y.is_finite()) {
            return Err(Error::NonFinite);
        }
        if length_m <= tolerance {
            continue;
        }
        let heading_rad = libm::atan2(leg.y, leg.x);
        let turn_rad = previous_heading.map_or(0.0, |h| wrap_angle_rad(heading_rad - h));
        if turn_rad.abs() > RouteFrame::MAX_TURN_RAD {
            return Err(Error::Reversal { index: last_index });
        }
        if let Some(slot) = out.as_deref_mut().and_then(|o| o.get_mut(count - 1)) {
            *slot = RouteVertex {
                position: last,
                kp_m,
                tangent: leg / length_m,
                length_m,
                heading_rad,
                turn_rad,
                tan_half_turn: libm::tan(0.5 * turn_rad.abs()),
            };
        }
        kp_m += length_m;
        if !kp_m.is_finite() {
            return Err(Error::NonFinite);
        }
        last = position;
        last_index = index;
        previous_heading = Some(heading_rad);
        count += 1;
    }
    // The last point carries the last leg's direction, a zero length and no turn.
    if let (Some(heading_rad), Some(o)) = (previous_heading, out) {
        let tangent = Vector2::new(libm::cos(heading_rad), libm::sin(heading_rad));
        let previous_tangent = count
            .checked_sub(2)
            .and_then(|i| o.get(i))
            .map_or(tangent, |v| v.tangent);
        if let Some(slot) = o.get_mut(count - 1) {
            *slot = RouteVertex {
                position: last,
                kp_m,
                tangent: previous_tangent,
                length_m: 0.0,
                heading_rad,
                turn_rad: 0.0,
                tan_half_turn: 0.0,
            };
        }
    }
    Ok(count)
}
