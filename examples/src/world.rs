//! The simulated world: the true cable (with buried intervals), the prior route handed to
//! the vehicle, seabed substrates, linear features and the current.
//!
//! Everything is in the NED world frame (x north, y east). The scenario describes geometry
//! in *site coordinates* ([`Site`]): on a straight site, `along` the cable's nominal heading
//! from its start and `across` to the right of it; when the prior is a polyline (a route
//! file, or a `[cable]` polyline the prior is derived from), KP and DCC of the prior's route
//! frame (`cable_frame::RouteFrame`), so that a substrate band follows the route round its
//! bends. Positions in latitude and longitude go through the transverse Mercator built for
//! the route (`cable_frame::geodesy::RouteProjection`) into local metres from the site
//! origin.
//!
//! The true cable is a polyline sampled on an even grid of its nominal line's arc length
//! (the site's `along` on a straight site), with the meander and drags as a lateral offset
//! in the nominal line's own route frame; burial is along the true cable's arc length. The
//! camera and the metrics look up the cable near a point through a uniform grid of cells
//! ([`crate::spatial::Grid`]), which serves a 120 m straight cable and a 100 km route that
//! doubles back alike.

use nalgebra::Point2;

use cable_catenary::{CableParams, closed_form};
use cable_frame::{CablePoint, KpHint, RouteFrame, RouteVertex};

use crate::scenario::{CableConfig, DragConfig, DragSide, MeanderConfig, Scenario};
use crate::site::{Layout, Site, SiteFrame};
use crate::site::{PRIOR_SIMPLIFY_M, leaked_route_frame, simplified, straight_site};
use crate::spatial::Grid;

/// Where a substrate applies.
#[derive(Clone, Debug)]
pub enum Region {
    /// Everywhere (the background).
    Everywhere,
    /// A rectangle in site coordinates.
    Band {
        /// `[from, to]` along.
        along: [f64; 2],
        /// `[from, to]` across.
        across: [f64; 2],
    },
    /// A polygon in site coordinates.
    Polygon(Vec<[f64; 2]>),
}

impl Region {
    fn contains(&self, along: f64, across: f64) -> bool {
        match self {
            Self::Everywhere => true,
            Self::Band {
                along: a,
                across: c,
            } => (a[0]..=a[1]).contains(&along) && (c[0]..=c[1]).contains(&across),
            Self::Polygon(p) => point_in_polygon(p, along, across),
        }
    }
}

/// Even-odd ray casting.
fn point_in_polygon(poly: &[[f64; 2]], x: f64, y: f64) -> bool {
    let mut inside = false;
    let mut prev = match poly.last() {
        Some(p) => *p,
        None => return false,
    };
    for &cur in poly {
        let ([xi, yi], [xj, yj]) = (cur, prev);
        if (yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi {
            inside = !inside;
        }
        prev = cur;
    }
    inside
}

/// A substrate with its per-tile classifier error rates.
#[derive(Clone, Debug)]
pub struct Substrate {
    /// Name.
    pub name: String,
    /// Per-tile false-positive rate.
    pub fp_per_tile: f64,
    /// Per-tile false-negative rate on tiles with visible cable.
    pub fn_per_tile: f64,
    /// Where it is.
    pub region: Region,
}

/// A line segment in world coordinates.
#[derive(Clone, Copy, Debug)]
pub struct Segment {
    /// Start.
    pub a: Point2<f64>,
    /// End.
    pub b: Point2<f64>,
}

/// A linear seabed feature.
#[derive(Clone, Debug)]
pub struct Feature {
    /// Name.
    pub name: String,
    /// Its segments, world.
    pub segments: Vec<Segment>,
    /// Per-tile detection probability where it crosses a tile.
    pub tile_detect_probability: f64,
    /// Bounding box (min, max), world.
    pub bbox: (Point2<f64>, Point2<f64>),
}

/// The true cable.
#[derive(Clone, Debug)]
pub struct TrueCable {
    /// Vertices, world.
    pub vertices: Vec<Point2<f64>>,
    /// Arc length at each vertex from the start.
    pub arc_m: Vec<f64>,
    /// Whether segment `i` (vertex `i` to `i + 1`) is exposed (not buried).
    pub visible: Vec<bool>,
    /// Buried intervals of arc length.
    pub buried: Vec<[f64; 2]>,
    /// The segments by grid cell.
    grid: Grid,
}

impl TrueCable {
    /// Total arc length, metres.
    pub fn length_m(&self) -> f64 {
        self.arc_m.last().copied().unwrap_or(0.0)
    }

    /// Whether the point at arc length `s` is buried.
    pub fn is_buried(&self, arc_m: f64) -> bool {
        self.buried.iter().any(|b| arc_m >= b[0] && arc_m <= b[1])
    }

    /// The point at arc length `s` (clamped to the cable).
    pub fn point_at_arc(&self, arc_m: f64) -> Point2<f64> {
        let i = self.arc_m.partition_point(|&s| s < arc_m);
        match (
            i.checked_sub(1)
                .and_then(|j| self.arc_m.get(j).zip(self.vertices.get(j))),
            self.arc_m.get(i).zip(self.vertices.get(i)),
        ) {
            (Some((&s0, p0)), Some((&s1, p1))) if s1 > s0 => {
                let t = (arc_m - s0) / (s1 - s0);
                p0 + (p1 - p0) * t
            }
            (_, Some((_, p))) => *p,
            (Some((_, p)), None) => *p,
            (None, None) => Point2::origin(),
        }
    }

    /// The segments that come within `radius_m` of `p` (and perhaps a few more), in
    /// increasing order.
    pub fn segments_near(&self, p: &Point2<f64>, radius_m: f64) -> Vec<usize> {
        self.grid.near(p, radius_m)
    }

    /// Segment `i`, world, with its visibility.
    pub fn segment(&self, i: usize) -> Option<(Segment, bool)> {
        Some((
            Segment {
                a: *self.vertices.get(i)?,
                b: *self.vertices.get(i + 1)?,
            },
            *self.visible.get(i)?,
        ))
    }

    /// This cable laid out straight: each vertex at its KP and DCC in `route` becomes
    /// `along` and `across` of `site`, and each buried interval runs between the vertices
    /// it ran between (the arc length changes a little at the bends: a cable `d` inside a
    /// bend of `phi` is `2 |d| tan(|phi| / 2)` shorter than the same offset straight).
    ///
    /// Each vertex is looked up near the previous one's KP (a [`KpHint`]), so that a cable
    /// that doubles back is not taken for its other leg.
    ///
    /// # Errors
    /// The library's error for a non-finite vertex.
    fn straightened(&self, route: &RouteFrame<'_>, site: &SiteFrame) -> Result<Self, String> {
        let mut last_kp: Option<f64> = None;
        let mut vertices = Vec::with_capacity(self.vertices.len());
        for (i, v) in self.vertices.iter().enumerate() {
            let step = match (
                i.checked_sub(1).and_then(|j| self.arc_m.get(j)),
                self.arc_m.get(i),
            ) {
                (Some(a), Some(b)) => b - a,
                _ => 0.0,
            };
            // A KP can run at up to twice the arc length's rate inside a bend.
            let hint = last_kp
                .map(|kp| KpHint::try_new(kp, 4.0 * step + 10.0))
                .transpose()
                .map_err(|e| format!("straightening the cable: {e}"))?;
            let c = route
                .to_route(v, hint)
                .map_err(|e| format!("straightening the cable: {e}"))?;
            last_kp = Some(c.along_m);
            vertices.push(site.to_world(c.along_m, c.normal_m));
        }
        let mut arc_m = Vec::with_capacity(vertices.len());
        let mut acc = 0.0;
        for (i, v) in vertices.iter().enumerate() {
            if let Some(p) = i.checked_sub(1).and_then(|j| vertices.get(j)) {
                acc += (v - p).norm();
            }
            arc_m.push(acc);
        }
        // The buried boundaries are vertices (`TrueCable::new` inserts them): carry each over
        // by its vertex.
        let remap = |s: f64| {
            let i = self.arc_m.partition_point(|&a| a < s);
            match (self.arc_m.get(i), arc_m.get(i)) {
                (Some(&old), Some(&new)) if (old - s).abs() < 1e-9 => new,
                // Before the start (or beyond the end): outside the cable either way.
                _ if s <= 0.0 => s,
                _ => s + arc_m.last().copied().unwrap_or(0.0) - self.length_m(),
            }
        };
        let buried = self
            .buried
            .iter()
            .map(|b| [remap(b[0]), remap(b[1])])
            .collect();
        let grid = Grid::of_segments(&vertices);
        Ok(Self {
            vertices,
            arc_m,
            visible: self.visible.clone(),
            buried,
            grid,
        })
    }

    /// The cable through sample points `pts` (in a plane that `to_world` maps affinely to
    /// the world, or the world itself), with exact vertices inserted at the buried
    /// boundaries so that each segment is wholly buried or wholly exposed.
    fn new(
        pts: &[(f64, f64)],
        buried: Vec<[f64; 2]>,
        to_world: impl Fn(f64, f64) -> Point2<f64>,
    ) -> Self {
        let mut arc = Vec::with_capacity(pts.len());
        let mut acc = 0.0;
        let mut prev: Option<(f64, f64)> = None;
        for &(a, y) in pts {
            if let Some((pa, py)) = prev {
                acc += ((a - pa).powi(2) + (y - py).powi(2)).sqrt();
            }
            arc.push(acc);
            prev = Some((a, y));
        }
        let mut cuts: Vec<f64> = buried
            .iter()
            .flatten()
            .copied()
            .filter(|&s| s > 0.0 && s < acc)
            .collect();
        cuts.sort_by(f64::total_cmp);
        let mut verts: Vec<(f64, f64, f64)> = Vec::with_capacity(pts.len() + cuts.len());
        let mut cut_iter = cuts.iter().peekable();
        for (i, (&(a, y), &s)) in pts.iter().zip(arc.iter()).enumerate() {
            if i > 0
                && let (Some(&(pa, py)), Some(&ps)) = (pts.get(i - 1), arc.get(i - 1))
            {
                while let Some(&&cs) = cut_iter.peek() {
                    if cs >= s {
                        break;
                    }
                    if cs > ps {
                        let t = (cs - ps) / (s - ps);
                        verts.push((pa + t * (a - pa), py + t * (y - py), cs));
                    }
                    cut_iter.next();
                }
            }
            verts.push((a, y, s));
        }
        verts.dedup_by(|b, a| (b.2 - a.2).abs() < 1e-12);
        let vertices: Vec<Point2<f64>> = verts.iter().map(|v| to_world(v.0, v.1)).collect();
        let arc_m: Vec<f64> = verts.iter().map(|v| v.2).collect();
        let visible: Vec<bool> = verts
            .windows(2)
            .map(|w| match w {
                [p, q] => {
                    let mid = 0.5 * (p.2 + q.2);
                    !buried.iter().any(|b| mid > b[0] && mid < b[1])
                }
                _ => true,
            })
            .collect();
        let grid = Grid::of_segments(&vertices);
        Self {
            vertices,
            arc_m,
            visible,
            buried,
            grid,
        }
    }
}

/// The world of one scenario.
#[derive(Clone, Debug)]
pub struct World {
    /// Site coordinates.
    pub site: Site,
    /// The prior's route frame, when the prior is a polyline (the site's frame then too).
    pub route: Option<RouteFrame<'static>>,
    /// True cable.
    pub cable: TrueCable,
    /// Prior route points, world, in order of increasing node index.
    pub prior: Vec<Point2<f64>>,
    /// Substrates; the first is the background, later ones override earlier ones.
    pub substrates: Vec<Substrate>,
    /// Linear features.
    pub features: Vec<Feature>,
    /// Mean current (north, east), m/s.
    current_mean: [f64; 2],
    current_variation: f64,
    current_period_s: f64,
    current_dir: [f64; 2],
}

/// `length / spacing` rounded up intervals of `[0, length]`, both ends included.
fn even_grid(length_m: f64, spacing_m: f64) -> Vec<f64> {
    let steps = (length_m / spacing_m).ceil().max(1.0) as usize;
    (0..=steps)
        .map(|k| (k as f64 * length_m / steps as f64).min(length_m))
        .collect()
}

fn meander(terms: &[MeanderConfig], along: f64) -> f64 {
    terms
        .iter()
        .map(|m| {
            m.amplitude_m
                * (std::f64::consts::TAU * along / m.wavelength_m + m.phase_deg.to_radians()).sin()
        })
        .sum()
}

/// One drag of the true cable, ready to evaluate: the lateral friction catenary of the
/// cable's parameters, mirrored about the load point.
#[derive(Clone, Copy, Debug)]
pub struct DragShape {
    params: CableParams,
    at_m: f64,
    offset_m: f64,
    sign: f64,
    /// Along-route distance from where the cable leaves its line to the load point, m.
    half_width_m: f64,
}

impl DragShape {
    /// The drag `d` of a cable with `params`.
    ///
    /// # Errors
    /// A message naming the field when the catenary of `params` cannot reach `offset_m`
    /// laterally (the profile ends, at a right angle or at the breaking load, first).
    pub fn new(params: CableParams, d: &DragConfig) -> Result<Self, String> {
        let (s_end, _) = closed_form::end_arc_length(&params);
        let reach = closed_form::at_arc_length(&params, s_end).y_m;
        if !(d.offset_m.is_finite() && d.offset_m > 0.0 && d.offset_m <= reach) {
            return Err(format!(
                "offset_m must be > 0 and at most {reach:.2} m, the largest lateral displacement of this cable's friction catenary"
            ));
        }
        // y(s) increases with the arc length s: bisect for the arc where it reaches the offset.
        let (mut lo, mut hi) = (0.0_f64, s_end);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if closed_form::at_arc_length(&params, mid).y_m < d.offset_m {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(Self {
            params,
            at_m: d.at_m,
            offset_m: d.offset_m,
            sign: match d.side {
                DragSide::Starboard => 1.0,
                DragSide::Port => -1.0,
            },
            half_width_m: closed_form::at_arc_length(&params, hi).x_m,
        })
    }

    /// Along-route distance from either point where the cable leaves its line to the load
    /// point, m (the drag spans twice this).
    pub fn half_width_m(&self) -> f64 {
        self.half_width_m
    }

    /// The lateral displacement (positive to the right of the cable) at site `along_m`:
    /// the catenary's `y(x)` at `x` = the distance from the nearer departure point, capped at
    /// the offset (flat at the peak), 0 beyond the departure points.
    pub fn displacement_m(&self, along_m: f64) -> f64 {
        let x = self.half_width_m - (along_m - self.at_m).abs();
        if x <= 0.0 {
            return 0.0;
        }
        let y = closed_form::lateral_offset_at_m(&self.params, x).unwrap_or(self.offset_m);
        self.sign * y.min(self.offset_m)
    }
}

/// The drags of a cable, ready to evaluate.
///
/// # Errors
/// A message naming the drag and the field that cannot be built.
pub fn drag_shapes(c: &CableConfig) -> Result<Vec<DragShape>, String> {
    if c.drag.is_empty() {
        return Ok(Vec::new());
    }
    let params = CableParams::try_new(
        c.wet_weight_n_per_m,
        c.mu_normal,
        c.mu_axial,
        c.lay_tension_n,
        c.mbl_n,
    )
    .map_err(|e| format!("cable parameters: {e}"))?;
    c.drag
        .iter()
        .enumerate()
        .map(|(i, d)| DragShape::new(params, d).map_err(|e| format!("cable.drag[{i}].{e}")))
        .collect()
}

impl World {
    /// Builds the world; `rates` are the per-tile `(fp, fn)` of each substrate (from
    /// `detector::derive_rates`).
    ///
    /// # Errors
    /// A message naming the key whose geometry the libraries refuse (a route file's
    /// projection, a polyline the route frame cannot be built over).
    pub fn new(s: &Scenario, rates: &[(f64, f64)]) -> Result<Self, String> {
        let c = &s.cable;
        let layout = Layout::new(s)?;
        // Drags are checked when the scenario is read and when a setup is built
        // (`Setup::new`); one refused there adds nothing here.
        let drags = drag_shapes(c).unwrap_or_default();
        let drag_at = |a: f64| drags.iter().map(|d| d.displacement_m(a)).sum::<f64>();
        let buried: Vec<[f64; 2]> = c.buried.iter().map(|b| [b.from_m, b.to_m]).collect();
        let p = &s.prior;
        let (cable, derived_prior, straight) = if layout.polyline {
            // The nominal line's route frame carries the meander and the drags as DCC along
            // its arc length; the samples are world points.
            let mut storage = vec![RouteVertex::default(); layout.nominal.len()];
            let nominal = RouteFrame::build(&layout.nominal, &mut storage)
                .map_err(|e| format!("cable: {e}"))?;
            let length = nominal.length_m();
            let at = |kp: f64, dcc: f64| {
                nominal
                    .to_world(&CablePoint::new(kp, dcc))
                    .map_err(|e| format!("cable: {e}"))
            };
            let grid = even_grid(length, c.sample_spacing_m);
            let pts = grid
                .iter()
                .map(|&a| at(a, meander(&c.meander, a) + drag_at(a)).map(|w| (w.x, w.y)))
                .collect::<Result<Vec<_>, _>>()?;
            let cable = TrueCable::new(&pts, buried, Point2::new);
            // The derived prior: the nominal line offset and distorted in its own frame,
            // rotated about its middle; sampled as the cable is, then simplified (its route
            // frame is searched on every site lookup, in time proportional to its points).
            let (rs, rc) = p.rotation_deg.to_radians().sin_cos();
            let mid = at(0.5 * length, 0.0)?;
            let prior = grid
                .iter()
                .map(|&a| {
                    let base = if p.meander_independent {
                        0.0
                    } else {
                        meander(&c.meander, a)
                    };
                    let w = at(a, base + p.lateral_offset_m + meander(&p.meander, a))?;
                    let (dn, de) = (w.x - mid.x, w.y - mid.y);
                    Ok(Point2::new(
                        mid.x + rc * dn - rs * de,
                        mid.y + rs * dn + rc * de,
                    ))
                })
                .collect::<Result<Vec<_>, String>>()?;
            (cable, simplified(&prior, PRIOR_SIMPLIFY_M), None)
        } else {
            let site = straight_site(c);
            let length = c.length_m.unwrap_or(f64::NAN);
            let grid = even_grid(length, c.sample_spacing_m);
            // The as-laid shape (the meander), which the prior follows unless it is
            // independent, and the true cable: the as-laid shape moved by the drags (summed
            // where they meet).
            let laid: Vec<(f64, f64)> = grid.iter().map(|&a| (a, meander(&c.meander, a))).collect();
            let site_pts: Vec<(f64, f64)> = if drags.is_empty() {
                laid.clone()
            } else {
                laid.iter().map(|&(a, y)| (a, y + drag_at(a))).collect()
            };
            let cable = TrueCable::new(&site_pts, buried, |a, y| site.to_world(a, y));
            // The prior: the as-laid line (or the nominal straight line when it is
            // independent) displaced laterally, distorted, rotated about the middle. Drags
            // are not in it.
            let (rs, rc) = p.rotation_deg.to_radians().sin_cos();
            let mid = 0.5 * length;
            let prior = laid
                .iter()
                .map(|&(a, y)| {
                    let base = if p.meander_independent { 0.0 } else { y };
                    let across = base + p.lateral_offset_m + meander(&p.meander, a);
                    // Rotation clockwise seen from above in site coordinates (along,
                    // across) is the NED rotation towards +across.
                    let (da, dc) = (a - mid, across);
                    site.to_world(mid + rc * da - rs * dc, rs * da + rc * dc)
                })
                .collect();
            (cable, prior, Some(site))
        };
        let mut cable = cable;
        let mut prior = layout.prior_file.clone().unwrap_or(derived_prior);
        // A polyline prior is tracked, and the site laid out, in its route frame.
        let (site, route) = match straight {
            Some(site) if layout.prior_file.is_none() => (Site::Straight(site), None),
            _ => {
                let route = leaked_route_frame(&prior, "prior")?;
                if s.site.straightened {
                    let site =
                        SiteFrame::new(route.origin(), route.heading_at_rad(0.0).unwrap_or(0.0));
                    cable = cable.straightened(&route, &site)?;
                    prior = vec![
                        site.to_world(0.0, 0.0),
                        site.to_world(route.length_m(), 0.0),
                    ];
                    (Site::Straight(site), None)
                } else {
                    (Site::Route(route), Some(route))
                }
            }
        };

        let substrates = s
            .substrate
            .iter()
            .zip(rates.iter())
            .map(|(sc, &(fp, fn_))| Substrate {
                name: sc.name.clone(),
                fp_per_tile: fp,
                fn_per_tile: fn_,
                region: if let Some(poly) = &sc.polygon {
                    Region::Polygon(poly.clone())
                } else if sc.along_m.is_some() || sc.across_m.is_some() {
                    Region::Band {
                        along: sc.along_m.unwrap_or([f64::NEG_INFINITY, f64::INFINITY]),
                        across: sc.across_m.unwrap_or([f64::NEG_INFINITY, f64::INFINITY]),
                    }
                } else {
                    Region::Everywhere
                },
            })
            .collect();

        let features = s
            .feature
            .iter()
            .map(|f| {
                let pts: Vec<Point2<f64>> =
                    f.points.iter().map(|p| site.to_world(p[0], p[1])).collect();
                let segments = pts.windows(2).filter_map(|w| match w {
                    [a, b] => Some(Segment { a: *a, b: *b }),
                    _ => None,
                });
                let min = pts
                    .iter()
                    .fold(Point2::new(f64::INFINITY, f64::INFINITY), |m, p| {
                        Point2::new(m.x.min(p.x), m.y.min(p.y))
                    });
                let max = pts
                    .iter()
                    .fold(Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY), |m, p| {
                        Point2::new(m.x.max(p.x), m.y.max(p.y))
                    });
                Feature {
                    name: f.name.clone(),
                    segments: segments.collect(),
                    tile_detect_probability: f.tile_detect_probability,
                    bbox: (min, max),
                }
            })
            .collect();

        let cur = &s.current;
        let (ds, dc) = cur.direction_deg.to_radians().sin_cos();
        Ok(World {
            site,
            route,
            cable,
            prior,
            substrates,
            features,
            current_mean: [cur.speed_m_s * dc, cur.speed_m_s * ds],
            current_variation: cur.variation_m_s,
            current_period_s: cur.variation_period_s,
            current_dir: [dc, ds],
        })
    }

    /// The current (north, east) at time `t`, m/s: the mean plus a slow sinusoidal change
    /// of its speed along the same direction.
    pub fn current_m_s(&self, time_s: f64) -> [f64; 2] {
        let extra = if self.current_period_s > 0.0 {
            self.current_variation * (std::f64::consts::TAU * time_s / self.current_period_s).sin()
        } else {
            0.0
        };
        [
            self.current_mean[0] + extra * self.current_dir[0],
            self.current_mean[1] + extra * self.current_dir[1],
        ]
    }

    /// Index of the substrate at a world point (the last listed one whose region holds it).
    pub fn substrate_at(&self, p: &Point2<f64>) -> usize {
        let (a, c) = self.site.to_site(p);
        self.substrates
            .iter()
            .rposition(|s| s.region.contains(a, c))
            .unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polygon_contains() {
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert!(point_in_polygon(&sq, 0.5, 0.5));
        assert!(!point_in_polygon(&sq, 1.5, 0.5));
    }
}
