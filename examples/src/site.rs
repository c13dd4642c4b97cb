//! Site coordinates and the layout of a scenario's geometry.
//!
//! A scenario places substrates and features in *site coordinates*: on a straight site
//! ([`SiteFrame`]) `along` the cable's nominal heading from its start and `across` to the
//! right of it; when the prior is a polyline, KP and DCC of the prior's route frame
//! ([`Site::Route`]). [`Layout`] gathers the geometry before anything is sampled: the
//! projection of a geodetic scenario, the true cable's nominal line and the prior's file,
//! in world metres.

use nalgebra::Point2;

use cable_frame::geodesy::{Geodetic, RouteProjection};
use cable_frame::{CablePoint, RouteFrame, RouteVertex};

use crate::route_file::Route;
use crate::scenario::{CableConfig, Scenario};

/// Site coordinates <-> world (NED) coordinates.
#[derive(Clone, Copy, Debug)]
pub struct SiteFrame {
    origin: Point2<f64>,
    cos_h: f64,
    sin_h: f64,
}

impl SiteFrame {
    /// A site frame at `origin` with its `along` axis at `heading_rad` from north.
    pub fn new(origin: Point2<f64>, heading_rad: f64) -> Self {
        Self {
            origin,
            cos_h: heading_rad.cos(),
            sin_h: heading_rad.sin(),
        }
    }

    /// Site `(along, across)` to world.
    pub fn to_world(&self, along_m: f64, across_m: f64) -> Point2<f64> {
        // `across` is the along axis turned +90 degrees (towards east for a northbound line).
        Point2::new(
            self.origin.x + along_m * self.cos_h - across_m * self.sin_h,
            self.origin.y + along_m * self.sin_h + across_m * self.cos_h,
        )
    }

    /// World to site `(along, across)`.
    pub fn to_site(&self, p: &Point2<f64>) -> (f64, f64) {
        let dn = p.x - self.origin.x;
        let de = p.y - self.origin.y;
        (
            dn * self.cos_h + de * self.sin_h,
            -dn * self.sin_h + de * self.cos_h,
        )
    }
}

/// Site coordinates of a scenario: a straight site, or KP and DCC of the prior's route
/// frame.
#[derive(Clone, Copy, Debug)]
pub enum Site {
    /// `along` a nominal heading from the cable's start, `across` to the right of it.
    Straight(SiteFrame),
    /// KP and DCC of the prior's route frame.
    Route(RouteFrame<'static>),
}

impl Site {
    /// Site `(along, across)` to world. On a route, beyond the frame's one-to-one reach
    /// the point is the library's inverse, which does not map back (see
    /// `RouteFrame::to_world`); NaN for non-finite input.
    pub fn to_world(&self, along_m: f64, across_m: f64) -> Point2<f64> {
        match self {
            Self::Straight(f) => f.to_world(along_m, across_m),
            Self::Route(r) => r
                .to_world(&CablePoint::new(along_m, across_m))
                .unwrap_or(Point2::new(f64::NAN, f64::NAN)),
        }
    }

    /// World to site `(along, across)` (NaN for a non-finite point).
    pub fn to_site(&self, p: &Point2<f64>) -> (f64, f64) {
        match self {
            Self::Straight(f) => f.to_site(p),
            Self::Route(r) => r
                .to_route(p, None)
                .map_or((f64::NAN, f64::NAN), |c| (c.along_m, c.normal_m)),
        }
    }
}

/// A route frame over `points` with storage that lives as long as the program: a world is
/// built once per scenario and shared by every seed, and `RouteFrame` borrows its vertices,
/// so the few kilobytes of a prior's alter-course points are leaked rather than threading a
/// lifetime through every type that holds the world.
///
/// # Errors
/// The library's error, with `what` naming the polyline.
pub fn leaked_route_frame(
    points: &[Point2<f64>],
    what: &str,
) -> Result<RouteFrame<'static>, String> {
    let mut storage = vec![RouteVertex::default(); points.len()];
    RouteFrame::build(points, &mut storage).map_err(|e| format!("{what}: {e}"))?;
    let storage: &'static mut [RouteVertex] = Box::leak(storage.into_boxed_slice());
    RouteFrame::build(points, storage).map_err(|e| format!("{what}: {e}"))
}

/// The geometry of a scenario before sampling: the local projection (for positions in
/// latitude and longitude), the true cable's nominal line and the prior file's points, in
/// world metres. Built when a scenario is validated and again for its world.
#[derive(Clone, Debug)]
pub struct Layout {
    /// The projection of a geodetic scenario, about the prior's route (the true cable's
    /// without a prior file).
    pub projection: Option<RouteProjection>,
    /// The nominal line of the true cable: two points for a straight site.
    pub nominal: Vec<Point2<f64>>,
    /// Whether the nominal line is a polyline (`[cable] rpl` or `vertices_ne_m`).
    pub polyline: bool,
    /// The prior from its own file (`[prior] rpl` or `geojson`), world.
    pub prior_file: Option<Vec<Point2<f64>>>,
}

impl Layout {
    /// The layout of a scenario whose keys have been checked
    /// (`Scenario::validate`).
    ///
    /// # Errors
    /// A message naming the key whose positions the libraries refuse.
    pub fn new(s: &Scenario) -> Result<Self, String> {
        let c = &s.cable;
        let routes = &s.routes;
        // One projection for everything geodetic: about the prior, which the vehicle's
        // navigation would be put through too.
        let (projection, projected_key) = match (&routes.prior, &routes.cable) {
            (Some(r), _) => (Some(projection_of(r, prior_key(s))?), prior_key(s)),
            (None, Some(r)) => (Some(projection_of(r, "cable.rpl")?), "cable.rpl"),
            (None, None) => (None, ""),
        };
        let origin = match (&projection, s.site.origin_lat_deg, s.site.origin_lon_deg) {
            (Some(proj), Some(lat), Some(lon)) => {
                Geodetic::from_degrees(lat, lon, 0.0)
                    .and_then(|g| proj.to_local(&g))
                    .map_err(|e| format!("site.origin_lat_deg, site.origin_lon_deg: {e}"))?
                    .coords
            }
            _ => nalgebra::Vector2::zeros(),
        };
        let local = |r: &Route, key: &str| -> Result<Vec<Point2<f64>>, String> {
            let proj = projection
                .as_ref()
                .ok_or_else(|| format!("{key}: no projection"))?;
            r.points
                .iter()
                .map(|p| p.geodetic().and_then(|g| proj.to_local(&g)))
                .map(|p| p.map(|p| p - origin))
                .collect::<Result<Vec<_>, _>>()
                .map_err(|e| format!("{key}: {e} (projected about {projected_key})"))
        };
        let (nominal, polyline) = match (&routes.cable, &c.vertices_ne_m) {
            (Some(r), _) => (local(r, "cable.rpl")?, true),
            (None, Some(v)) => (v.iter().map(|p| Point2::new(p[0], p[1])).collect(), true),
            (None, None) => {
                let site = straight_site(c);
                let length = c.length_m.unwrap_or(f64::NAN);
                (
                    vec![site.to_world(0.0, 0.0), site.to_world(length, 0.0)],
                    false,
                )
            }
        };
        if polyline {
            let key = if routes.cable.is_some() {
                "cable.rpl"
            } else {
                "cable.vertices_ne_m"
            };
            let mut storage = vec![RouteVertex::default(); nominal.len()];
            RouteFrame::build(&nominal, &mut storage).map_err(|e| format!("{key}: {e}"))?;
        }
        let prior_file = match &routes.prior {
            Some(r) => {
                let pts = local(r, prior_key(s))?;
                let mut storage = vec![RouteVertex::default(); pts.len()];
                RouteFrame::build(&pts, &mut storage)
                    .map_err(|e| format!("{}: {e}", prior_key(s)))?;
                Some(pts)
            }
            None => None,
        };
        Ok(Self {
            projection,
            nominal,
            polyline,
            prior_file,
        })
    }

    /// The nominal line's length, metres: `[cable] length_m` on a straight site (exactly),
    /// the polyline's length otherwise.
    pub fn nominal_length_m(&self, c: &CableConfig) -> f64 {
        if !self.polyline
            && let Some(length) = c.length_m
        {
            return length;
        }
        self.nominal
            .windows(2)
            .map(|w| match w {
                [a, b] => (b - a).norm(),
                _ => 0.0,
            })
            .sum()
    }

    /// Whether the prior is a polyline, tracked in its route frame: from a file, or derived
    /// from a polyline cable.
    pub fn prior_is_polyline(&self) -> bool {
        self.prior_file.is_some() || self.polyline
    }
}

fn prior_key(s: &Scenario) -> &'static str {
    if s.prior.geojson.is_some() {
        "prior.geojson"
    } else {
        "prior.rpl"
    }
}

fn projection_of(r: &Route, key: &str) -> Result<RouteProjection, String> {
    r.projection().map_err(|e| format!("{key}: {e}"))
}

pub(crate) fn straight_site(c: &CableConfig) -> SiteFrame {
    let start = c.start_ne_m.unwrap_or([0.0, 0.0]);
    SiteFrame::new(
        Point2::new(start[0], start[1]),
        c.heading_deg.unwrap_or(0.0).to_radians(),
    )
}

/// How far a derived polyline prior may move when it is simplified, metres.
pub const PRIOR_SIMPLIFY_M: f64 = 1e-3;

/// `points` with every point dropped that lies within `tolerance_m` of the segment between
/// the points kept either side (Ramer-Douglas-Peucker, iterative): the same line to within
/// the tolerance, with a point only where it bends. The ends are kept.
pub fn simplified(points: &[Point2<f64>], tolerance_m: f64) -> Vec<Point2<f64>> {
    let n = points.len();
    if n < 3 {
        return points.to_vec();
    }
    let mut keep = vec![false; n];
    if let Some(k) = keep.first_mut() {
        *k = true;
    }
    if let Some(k) = keep.last_mut() {
        *k = true;
    }
    let mut stack = vec![(0_usize, n - 1)];
    while let Some((i, j)) = stack.pop() {
        let (Some(a), Some(b)) = (points.get(i), points.get(j)) else {
            continue;
        };
        let ab = b - a;
        let len = ab.norm();
        let distance = |p: &Point2<f64>| {
            if len > 0.0 {
                (ab.x * (p.y - a.y) - ab.y * (p.x - a.x)).abs() / len
            } else {
                (p - a).norm()
            }
        };
        let far = (i + 1..j)
            .filter_map(|k| points.get(k).map(|p| (k, distance(p))))
            .max_by(|x, y| x.1.total_cmp(&y.1));
        if let Some((k, d)) = far
            && d > tolerance_m
        {
            if let Some(f) = keep.get_mut(k) {
                *f = true;
            }
            stack.push((i, k));
            stack.push((k, j));
        }
    }
    points
        .iter()
        .zip(&keep)
        .filter(|(_, k)| **k)
        .map(|(p, _)| *p)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simplifying_keeps_the_bends_and_the_ends_only() {
        // An L sampled every metre, with a 0.1 mm wiggle: three points remain.
        let pts: Vec<Point2<f64>> = (0..=20)
            .map(|k| Point2::new(0.0, f64::from(k)))
            .chain((1..=20).map(|k| Point2::new(f64::from(k), 20.0 + 1e-4 * f64::from(k % 2))))
            .collect();
        let s = simplified(&pts, 1e-3);
        assert_eq!(s, vec![pts[0], pts[20], pts[40]]);
        // A bow of 5 mm is kept.
        let bow: Vec<Point2<f64>> = (0..=10)
            .map(|k| Point2::new(f64::from(k), 5e-3 * (f64::from(k) * 0.314).sin()))
            .collect();
        assert!(simplified(&bow, 1e-3).len() > 3);
        assert_eq!(simplified(&pts[..2], 1.0).len(), 2);
    }

    #[test]
    fn site_round_trip() {
        let f = SiteFrame::new(Point2::new(10.0, -5.0), 1.0);
        let w = f.to_world(3.0, -2.0);
        let (a, c) = f.to_site(&w);
        assert!((a - 3.0).abs() < 1e-12 && (c + 2.0).abs() < 1e-12);
        // Across is to the right of the heading: heading north, right is east.
        let g = SiteFrame::new(Point2::origin(), 0.0);
        assert!((g.to_world(0.0, 1.0).y - 1.0).abs() < 1e-12);
    }
}
