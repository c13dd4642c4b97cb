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

use crate::camera::CameraModel;
use crate::run::{Setup, Trial};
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
    along_m: Vec<f64>,
    visible: Vec<bool>,
    inspected: Vec<bool>,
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
        Self {
            points: pick(&idx, &points),
            along_m: pick(&idx, &along),
            visible: pick(&idx, &visible),
            inspected: vec![false; n],
        }
    }

    /// Marks the points inside the footprint of an image taken at the true `pose`.
    pub fn mark_image(&mut self, world: &World, cam: &CameraModel, pose: &Pose2) {
        let (a, _) = world.site.to_site(&pose.position());
        let lo = self.along_m.partition_point(|&x| x < a - cam.reach_m);
        let hi = self.along_m.partition_point(|&x| x <= a + cam.reach_m);
        for i in lo..hi {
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
