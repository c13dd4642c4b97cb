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
use crate::world::World;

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
        let mut idx: Vec<usize> = (0..points.len()).collect();
        let along: Vec<f64> = points.iter().map(|p| world.site.to_site(p).0).collect();
        idx.sort_by(|&a, &b| along[a].total_cmp(&along[b]));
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
