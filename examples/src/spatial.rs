//! A uniform grid of square cells over the world plane: which polyline segments (or points)
//! come near a point, for the camera's tile truth and the inspection metric.
//!
//! A lookup by the site's `along` coordinate alone needs the cable to advance monotonically
//! along one axis; a route that turns through 180 degrees does not. A sparse grid (a hash
//! map from cell to the items that touch it) needs no such order, costs memory only where
//! the cable is, and answers a query in the cells the query's square covers. Items are
//! entered by their bounding box, so a query returns a superset of what is within the
//! radius; the caller's exact test decides.

use std::collections::HashMap;

use nalgebra::Point2;

/// Cell side, metres: a few camera footprints, so that a query touches four cells or so
/// and a 0.5 m cable segment one or two.
pub const CELL_M: f64 = 4.0;

/// Items by grid cell.
#[derive(Clone, Debug, Default)]
pub struct Grid {
    cells: HashMap<(i64, i64), Vec<usize>>,
}

fn cell(v: f64) -> i64 {
    // Saturating: a non-finite or huge coordinate lands in an edge cell, never panics.
    (v / CELL_M).floor() as i64
}

impl Grid {
    /// The segments `points[i] .. points[i + 1]` of a polyline, item `i` each.
    pub fn of_segments(points: &[Point2<f64>]) -> Self {
        let mut g = Self::default();
        for (i, w) in points.windows(2).enumerate() {
            if let [a, b] = w {
                g.insert(i, a.x.min(b.x), a.y.min(b.y), a.x.max(b.x), a.y.max(b.y));
            }
        }
        g
    }

    /// Points, item `i` each.
    pub fn of_points(points: &[Point2<f64>]) -> Self {
        let mut g = Self::default();
        for (i, p) in points.iter().enumerate() {
            g.insert(i, p.x, p.y, p.x, p.y);
        }
        g
    }

    fn insert(&mut self, item: usize, x0: f64, y0: f64, x1: f64, y1: f64) {
        for cx in cell(x0)..=cell(x1) {
            for cy in cell(y0)..=cell(y1) {
                self.cells.entry((cx, cy)).or_default().push(item);
            }
        }
    }

    /// The items whose bounding box shares a cell with the square of half side `radius_m`
    /// about `p`, in increasing order, each once.
    pub fn near(&self, p: &Point2<f64>, radius_m: f64) -> Vec<usize> {
        let mut out = Vec::new();
        for cx in cell(p.x - radius_m)..=cell(p.x + radius_m) {
            for cy in cell(p.y - radius_m)..=cell(p.y + radius_m) {
                if let Some(items) = self.cells.get(&(cx, cy)) {
                    out.extend_from_slice(items);
                }
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_query_finds_every_segment_within_its_radius_on_a_hairpin() {
        // North 40 m, east 6 m, south 40 m: two legs 6 m apart.
        let pts: Vec<Point2<f64>> = (0..=40)
            .map(|k| Point2::new(f64::from(k), 0.0))
            .chain((0..=40).map(|k| Point2::new(f64::from(40 - k), 6.0)))
            .collect();
        let g = Grid::of_segments(&pts);
        let near = g.near(&Point2::new(20.2, 3.0), 3.5);
        // Both legs' segments at x = 20 are there, in order, once.
        assert!(near.contains(&20) && near.contains(&61));
        assert!(near.windows(2).all(|w| w[0] < w[1]));
        // Nothing far away.
        assert!(g.near(&Point2::new(100.0, 100.0), 3.0).is_empty());
    }

    #[test]
    fn non_finite_queries_do_not_panic() {
        let g = Grid::of_points(&[Point2::new(0.0, 0.0)]);
        let _ = g.near(&Point2::new(f64::NAN, f64::INFINITY), 1.0);
    }
}
