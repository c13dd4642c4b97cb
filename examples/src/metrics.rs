//! The paper's survey metrics.
//!
//! - Inspection efficiency: the true cable is sampled at `N` points evenly spaced by arc
//!   length (both ends included; the paper: `N = 100`). A point is inspected when it falls
//!   inside the footprint of an image taken from the TRUE pose. Buried points are excluded
//!   from numerator and denominator:
//!   `eta_inspection = inspected visible points / visible points`.
//! - Distance efficiency: `eta_distance = cable length / distance travelled` (the true
//!   cable's arc length over the true path length over ground).
//! - Survey efficiency: `eta_survey = eta_inspection * eta_distance`.
//!
//! For an initial plus follow-up survey the paper states that "distance and survey
//! efficiencies are computed using the combined surveys": combined inspection counts a
//! point inspected in either survey, combined distance efficiency is the cable length over
//! the total distance of both surveys, and the combined survey efficiency is their product
//! (the paper's Table reproduces exactly this way: 52.27 % x 26.62 % = 13.91 %).

use cable_frame::Pose2;
use nalgebra::Point2;

use crate::autopilot::RouteRow;
use crate::camera::CameraModel;
use crate::run::{Setup, Trial};
use crate::spatial::Grid;
use crate::world::World;

/// The paper's headline figures: of one trial as fractions (`Metrics<f64>`, from
/// [`Trial::metrics`]), or their statistics over the seeds (`Metrics<Stat>` in the summary).
/// The field names are the JSON keys of `--json`.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct Metrics<T = f64> {
    /// Tracker, initial survey inspection.
    pub inspection_initial: T,
    /// Tracker, follow-up survey inspection (NaN without a follow-up).
    pub inspection_followup: T,
    /// Tracker, either survey.
    pub inspection_combined: T,
    /// Tracker distance efficiency (of the combined surveys when there is a follow-up).
    pub distance_efficiency: T,
    /// Tracker survey efficiency (combined).
    pub survey_efficiency: T,
    /// Tracker, initial survey alone: distance efficiency.
    pub distance_efficiency_initial: T,
    /// Tracker, initial survey alone: survey efficiency.
    pub survey_efficiency_initial: T,
    /// Lawnmower inspection.
    pub lawnmower_inspection: T,
    /// Lawnmower distance efficiency.
    pub lawnmower_distance_efficiency: T,
    /// Lawnmower survey efficiency.
    pub lawnmower_survey_efficiency: T,
}

impl<T> Metrics<T> {
    /// Builds every field with `f`, which is handed that field's accessor on another
    /// metrics set (typically to aggregate one field over many trials). Besides the
    /// declaration, this is the one place that names each metric.
    pub fn from_each<U>(mut f: impl FnMut(fn(&Metrics<U>) -> &U) -> T) -> Self {
        Self {
            inspection_initial: f(|m| &m.inspection_initial),
            inspection_followup: f(|m| &m.inspection_followup),
            inspection_combined: f(|m| &m.inspection_combined),
            distance_efficiency: f(|m| &m.distance_efficiency),
            survey_efficiency: f(|m| &m.survey_efficiency),
            distance_efficiency_initial: f(|m| &m.distance_efficiency_initial),
            survey_efficiency_initial: f(|m| &m.survey_efficiency_initial),
            lawnmower_inspection: f(|m| &m.lawnmower_inspection),
            lawnmower_distance_efficiency: f(|m| &m.lawnmower_distance_efficiency),
            lawnmower_survey_efficiency: f(|m| &m.lawnmower_survey_efficiency),
        }
    }
}

impl<T> Metrics<T> {
    /// `f` applied to every field.
    pub fn map<U>(&self, mut f: impl FnMut(&T) -> U) -> Metrics<U> {
        Metrics::from_each(|field: fn(&Self) -> &T| f(field(self)))
    }
}

impl<T: Copy> Metrics<T> {
    /// Every field set to `value`.
    pub fn splat(value: T) -> Self {
        Self::from_each(|_: fn(&Self) -> &T| value)
    }
}

impl Trial {
    /// The headline metrics (NaN where a survey did not run).
    pub fn metrics(&self, setup: &Setup) -> Metrics {
        let len = setup.world.cable.length_m();
        let mut m = Metrics::splat(f64::NAN);
        if let Some(i) = &self.initial {
            m.inspection_initial = i.inspection();
            m.distance_efficiency_initial = distance_efficiency(len, i.distance_m);
            m.survey_efficiency_initial = m.inspection_initial * m.distance_efficiency_initial;
            let (cov, dist) = match &self.follow_up {
                Some(f) => {
                    m.inspection_followup = f.inspection();
                    (i.coverage.union(&f.coverage), i.distance_m + f.distance_m)
                }
                None => (i.coverage.clone(), i.distance_m),
            };
            m.inspection_combined = cov.inspection_efficiency();
            m.distance_efficiency = distance_efficiency(len, dist);
            m.survey_efficiency = m.inspection_combined * m.distance_efficiency;
        }
        if let Some(l) = &self.lawnmower {
            m.lawnmower_inspection = l.inspection();
            m.lawnmower_distance_efficiency = distance_efficiency(len, l.distance_m);
            m.lawnmower_survey_efficiency =
                m.lawnmower_inspection * m.lawnmower_distance_efficiency;
        }
        m
    }
}

/// Which of the `N` true-cable points have been inspected.
#[derive(Clone, Debug)]
pub struct Coverage {
    points: Vec<Point2<f64>>,
    visible: Vec<bool>,
    inspected: Vec<bool>,
    /// The points by grid cell, for the images' lookups.
    grid: Grid,
}

impl Coverage {
    /// `n` points evenly spaced along the true cable of `world`.
    pub fn new(world: &World, n: usize) -> Self {
        let len = world.cable.length_m();
        let arcs: Vec<f64> = (0..n)
            .map(|i| {
                if n == 1 {
                    0.5 * len
                } else {
                    len * i as f64 / (n - 1) as f64
                }
            })
            .collect();
        let points: Vec<Point2<f64>> = arcs.iter().map(|&s| world.cable.point_at_arc(s)).collect();
        Self::from_points(
            world,
            points,
            arcs.iter().map(|&s| !world.cable.is_buried(s)).collect(),
        )
    }

    /// Explicit points (tests).
    pub fn from_points(world: &World, points: Vec<Point2<f64>>, visible: Vec<bool>) -> Self {
        let along: Vec<f64> = points.iter().map(|p| world.site.to_site(p).0).collect();
        // The points in order of `along` (a stable sort: ties keep their given order).
        let mut order: Vec<(f64, usize)> = along.iter().copied().zip(0..).collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0));
        let idx: Vec<usize> = order.into_iter().map(|(_, i)| i).collect();
        let n = points.len();
        let points = pick(&idx, &points);
        let grid = Grid::of_points(&points);
        Self {
            points,
            visible: pick(&idx, &visible),
            inspected: vec![false; n],
            grid,
        }
    }

    /// Marks the points inside the footprint of an image taken at the true `pose`.
    pub fn mark_image(&mut self, cam: &CameraModel, pose: &Pose2) {
        for i in self.grid.near(&pose.position(), cam.reach_m) {
            if let (Some(p), Some(flag)) = (self.points.get(i), self.inspected.get_mut(i))
                && !*flag
                && cam.sees(pose, p)
            {
                *flag = true;
            }
        }
    }

    /// Inspection efficiency in `[0, 1]` (0 when no point is visible).
    pub fn inspection_efficiency(&self) -> f64 {
        let visible = self.visible.iter().filter(|v| **v).count();
        let seen = self
            .visible
            .iter()
            .zip(&self.inspected)
            .filter(|(v, s)| **v && **s)
            .count();
        if visible == 0 {
            0.0
        } else {
            seen as f64 / visible as f64
        }
    }

    /// Visible points.
    pub fn visible_count(&self) -> usize {
        self.visible.iter().filter(|v| **v).count()
    }

    /// The union with another survey's coverage of the same points.
    pub fn union(&self, other: &Coverage) -> Coverage {
        let mut c = self.clone();
        for (a, b) in c.inspected.iter_mut().zip(&other.inspected) {
            *a |= *b;
        }
        c
    }

    /// The points with their flags (visible, inspected), for output.
    pub fn iter(&self) -> impl Iterator<Item = (&Point2<f64>, bool, bool)> {
        self.points
            .iter()
            .zip(self.visible.iter().zip(&self.inspected))
            .map(|(p, (v, s))| (p, *v, *s))
    }

    /// A fresh copy with nothing inspected.
    pub fn cleared(&self) -> Coverage {
        let mut c = self.clone();
        c.inspected.iter_mut().for_each(|f| *f = false);
        c
    }
}

fn pick<T: Copy>(idx: &[usize], v: &[T]) -> Vec<T> {
    idx.iter().filter_map(|&i| v.get(i).copied()).collect()
}

/// `cable length / distance travelled`, in `[0, inf)`; 0 when nothing was travelled.
pub fn distance_efficiency(cable_length_m: f64, distance_m: f64) -> f64 {
    if distance_m > 0.0 {
        cable_length_m / distance_m
    } else {
        0.0
    }
}

/// How well a survey's route estimate learned the true cable, in the cable frame of the
/// prior: of one trial (`RouteMetrics<f64>`, from [`Trial::route_metrics`]) or their
/// statistics over the seeds (in the summary). The field names are the JSON keys of
/// `--json`; a name without `_initial` is after the last survey (the follow-up when there is
/// one), with `_initial` after the initial survey. NaN where it cannot be measured.
///
/// - `route_rms_error*_m`: RMS over the route nodes of the lateral distance (`y_c` at the
///   node's `x_c`) from the node's estimate to the true cable, metres; `_prior_m` the same
///   for the prior; `_inspected` only over the nodes whose nearest of the `N` metric points
///   (by `x_c`) is a visible point inspected in the surveys so far;
///   `_inspected_kept_m` the final estimate over the nodes inspected in the initial survey
///   (the same nodes as `_inspected_initial_m`: whether the follow-up kept or spoilt what the
///   initial survey had confirmed).
/// - `envelope_containment*`: the fraction of route nodes whose envelope (estimate
///   `+- sigma`) holds the true cable.
/// - `displaced_inspection*`: inspection efficiency over the visible metric points more
///   than `sigma_max` from the prior (NaN when there are none), of the surveys so far.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct RouteMetrics<T = f64> {
    /// RMS distance from the final estimate to the true cable, m.
    pub route_rms_error_m: T,
    /// RMS distance from the estimate after the initial survey to the true cable, m.
    pub route_rms_error_initial_m: T,
    /// RMS distance from the prior to the true cable, m.
    pub route_rms_error_prior_m: T,
    /// As `route_rms_error_m` over the nodes at inspected points, m.
    pub route_rms_error_inspected_m: T,
    /// As `route_rms_error_initial_m` over the nodes at points inspected initially, m.
    pub route_rms_error_inspected_initial_m: T,
    /// As `route_rms_error_m` over the nodes at points inspected initially, m.
    pub route_rms_error_inspected_kept_m: T,
    /// Fraction of nodes whose final envelope holds the true cable.
    pub envelope_containment: T,
    /// Fraction of nodes whose envelope after the initial survey holds the true cable.
    pub envelope_containment_initial: T,
    /// Inspection of the displaced points, either survey.
    pub displaced_inspection: T,
    /// Inspection of the displaced points, initial survey.
    pub displaced_inspection_initial: T,
}

impl<T> RouteMetrics<T> {
    /// Builds every field with `f`, handed that field's accessor and whether the field is
    /// in metres (else a fraction). Besides the declaration, the one place naming each.
    pub fn from_each<U>(mut f: impl FnMut(fn(&RouteMetrics<U>) -> &U, bool) -> T) -> Self {
        Self {
            route_rms_error_m: f(|m| &m.route_rms_error_m, true),
            route_rms_error_initial_m: f(|m| &m.route_rms_error_initial_m, true),
            route_rms_error_prior_m: f(|m| &m.route_rms_error_prior_m, true),
            route_rms_error_inspected_m: f(|m| &m.route_rms_error_inspected_m, true),
            route_rms_error_inspected_initial_m: f(
                |m| &m.route_rms_error_inspected_initial_m,
                true,
            ),
            route_rms_error_inspected_kept_m: f(|m| &m.route_rms_error_inspected_kept_m, true),
            envelope_containment: f(|m| &m.envelope_containment, false),
            envelope_containment_initial: f(|m| &m.envelope_containment_initial, false),
            displaced_inspection: f(|m| &m.displaced_inspection, false),
            displaced_inspection_initial: f(|m| &m.displaced_inspection_initial, false),
        }
    }

    /// `f` applied to every field.
    pub fn map<U>(&self, mut f: impl FnMut(&T) -> U) -> RouteMetrics<U> {
        RouteMetrics::from_each(|field: fn(&Self) -> &T, _| f(field(self)))
    }
}

/// The lateral offset `y_c` of a polyline `(x_c, y_c)` sorted by `x_c`, linearly
/// interpolated at `x_c`; `None` outside its span.
pub fn normal_at(line: &[(f64, f64)], along_m: f64) -> Option<f64> {
    let first = line.first()?;
    let last = line.last()?;
    if !(along_m >= first.0 && along_m <= last.0) {
        return None;
    }
    let i = line.partition_point(|p| p.0 < along_m);
    match (i.checked_sub(1).and_then(|j| line.get(j)), line.get(i)) {
        (Some(a), Some(b)) if b.0 > a.0 => Some(a.1 + (b.1 - a.1) * (along_m - a.0) / (b.0 - a.0)),
        (_, Some(b)) => Some(b.1),
        (Some(a), None) => Some(a.1),
        (None, None) => None,
    }
}

fn rms(errors: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = errors.fold((0.0, 0usize), |(s, n), e| (s + e * e, n + 1));
    if n == 0 {
        f64::NAN
    } else {
        (sum / n as f64).sqrt()
    }
}

/// The metric points' `x_c`, sorted, with their indices: the nearest point to a node in
/// O(log N) instead of a scan of all N (a million-node route against 10,000 points).
struct PointsByAlong(Vec<(f64, usize)>);

impl PointsByAlong {
    fn new(points: &[(f64, f64, bool, bool)]) -> Self {
        let mut v: Vec<(f64, usize)> = points.iter().enumerate().map(|(k, p)| (p.0, k)).collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        Self(v)
    }

    /// The index of the point whose `x_c` is nearest `along_m`, the first in the points'
    /// order among equally near ones (what a scan with `min_by` finds).
    fn nearest(&self, along_m: f64) -> Option<usize> {
        let v = &self.0;
        let i = v.partition_point(|p| p.0 < along_m);
        // The lowest-index point among those at `x` (sorted by `x_c`, then index).
        let first_of = |x: f64| v.get(v.partition_point(|p| p.0 < x)).copied();
        let left = i
            .checked_sub(1)
            .and_then(|j| v.get(j))
            .and_then(|p| first_of(p.0));
        let right = v.get(i).copied();
        match (left, right) {
            (Some(l), Some(r)) => {
                let (dl, dr) = ((l.0 - along_m).abs(), (r.0 - along_m).abs());
                Some(match dl.total_cmp(&dr) {
                    std::cmp::Ordering::Less => l.1,
                    std::cmp::Ordering::Greater => r.1,
                    std::cmp::Ordering::Equal => l.1.min(r.1),
                })
            }
            (Some(p), None) | (None, Some(p)) => Some(p.1),
            (None, None) => None,
        }
    }
}

/// The route metrics of one route estimate against the true cable.
///
/// `truth` is the true cable and `prior` the prior route, both `(x_c, y_c)` sorted by `x_c`;
/// `points` the `N` metric points as `(x_c, y_c, visible, inspected)`; `sigma_max_m` the
/// envelope ceiling. Returns `(estimate RMS, prior RMS, inspected RMS, containment,
/// displaced inspection)`.
pub fn route_figures(
    route: &[RouteRow],
    truth: &[(f64, f64)],
    prior: &[(f64, f64)],
    points: &[(f64, f64, bool, bool)],
    sigma_max_m: f64,
) -> [f64; 5] {
    let nodes: Vec<(&RouteRow, f64)> = route
        .iter()
        .filter_map(|r| normal_at(truth, r.along_m).map(|y| (r, y)))
        .collect();
    let estimate = rms(nodes.iter().map(|(r, y)| r.estimate_m - y));
    // The scenario's prior, not the node's `prior_m` (a follow-up starts from the estimate).
    let prior_rms = rms(nodes
        .iter()
        .filter_map(|(r, y)| normal_at(prior, r.along_m).map(|p| p - y)));
    let by_along = PointsByAlong::new(points);
    let inspected = rms(nodes
        .iter()
        .filter(|(r, _)| {
            by_along
                .nearest(r.along_m)
                .and_then(|k| points.get(k))
                .is_some_and(|p| p.2 && p.3)
        })
        .map(|(r, y)| r.estimate_m - y));
    let contained = nodes
        .iter()
        .filter(|(r, y)| (y - r.estimate_m).abs() <= r.sigma_m)
        .count();
    let containment = if nodes.is_empty() {
        f64::NAN
    } else {
        contained as f64 / nodes.len() as f64
    };
    let displaced: Vec<bool> = points
        .iter()
        .filter(|p| p.2 && normal_at(prior, p.0).is_some_and(|y| (p.1 - y).abs() > sigma_max_m))
        .map(|p| p.3)
        .collect();
    let displaced_inspection = if displaced.is_empty() {
        f64::NAN
    } else {
        displaced.iter().filter(|s| **s).count() as f64 / displaced.len() as f64
    };
    [
        estimate,
        prior_rms,
        inspected,
        containment,
        displaced_inspection,
    ]
}

impl Trial {
    /// The route metrics (NaN where a survey did not run or kept no route).
    pub fn route_metrics(&self, setup: &Setup) -> RouteMetrics {
        let mut m = RouteMetrics::from_each(|_: fn(&RouteMetrics) -> &f64, _| f64::NAN);
        let sigma_max = setup.scenario.tracker.sigma_max_m;
        let figures = |route: &[RouteRow], cov: &Coverage| {
            let points: Vec<(f64, f64, bool, bool)> = cov
                .iter()
                .map(|(p, v, s)| {
                    let c = setup.frame.world_to_cable(p);
                    (c.along_m, c.normal_m, v, s)
                })
                .collect();
            route_figures(
                route,
                &setup.truth_cable,
                &setup.prior_cable,
                &points,
                sigma_max,
            )
        };
        let Some(i) = &self.initial else {
            return m;
        };
        if let Some(route) = &i.route {
            let [e, p, ins, c, d] = figures(route, &i.coverage);
            m.route_rms_error_initial_m = e;
            m.route_rms_error_prior_m = p;
            m.route_rms_error_inspected_initial_m = ins;
            m.envelope_containment_initial = c;
            m.displaced_inspection_initial = d;
        }
        let (route, cov) = match &self.follow_up {
            Some(f) => (f.route.as_ref(), i.coverage.union(&f.coverage)),
            None => (i.route.as_ref(), i.coverage.clone()),
        };
        if let Some(route) = route {
            let [e, p, ins, c, d] = figures(route, &cov);
            m.route_rms_error_inspected_kept_m = figures(route, &i.coverage)[2];
            m.route_rms_error_m = e;
            m.route_rms_error_prior_m = p;
            m.route_rms_error_inspected_m = ins;
            m.envelope_containment = c;
            m.displaced_inspection = d;
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::PointsByAlong;

    /// What `route_figures` did before the index: a scan for the first nearest point.
    fn scan(points: &[(f64, f64, bool, bool)], along_m: f64) -> Option<usize> {
        points
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1.0 - along_m).abs().total_cmp(&(b.1.0 - along_m).abs()))
            .map(|(k, _)| k)
    }

    #[test]
    fn the_nearest_point_is_the_one_a_scan_finds() {
        // Unsorted, with repeated x_c and ties half-way between points.
        let xs = [5.0, 1.0, 3.0, 3.0, 9.0, 1.0, 7.0, 5.0, -2.0];
        let points: Vec<_> = xs.iter().map(|&x| (x, 0.0, true, true)).collect();
        let index = PointsByAlong::new(&points);
        for k in -40..=120 {
            let x = f64::from(k) * 0.1;
            assert_eq!(index.nearest(x), scan(&points, x), "at {x}");
        }
        assert_eq!(PointsByAlong::new(&[]).nearest(1.0), None);
    }
}
