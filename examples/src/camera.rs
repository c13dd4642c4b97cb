//! The camera: footprint, 3 x 3 tiles, and which tiles the visible cable (and the linear
//! features) actually cross, seen from the vehicle's TRUE pose.
//!
//! A tile shows cable when a visible cable segment intersects the tile's rectangle in the
//! true body frame (exact segment-rectangle intersection, Liang-Barsky clipping). Tile
//! geometry comes from `cable_detect_tiles::Camera`, so the simulator and the detector agree on
//! where each tile is.

use cable_detect_tiles::Camera;
use cable_frame::Pose2;
use nalgebra::Point2;

use crate::world::{Segment, World};

/// Tiles per side (the paper's 3 x 3).
pub const N: usize = 3;

/// A body-frame rectangle `[f0, f1] x [s0, s1]` (forward, starboard).
#[derive(Clone, Copy, Debug)]
pub struct Rect {
    /// Forward range.
    pub f: [f64; 2],
    /// Starboard range.
    pub s: [f64; 2],
}

impl Rect {
    /// Whether a body point lies inside (edges included).
    pub fn contains(&self, f: f64, s: f64) -> bool {
        f >= self.f[0] && f <= self.f[1] && s >= self.s[0] && s <= self.s[1]
    }

    /// Whether the segment `p -> q` (body frame) intersects the rectangle
    /// (Liang-Barsky: clip the parameter interval `[0, 1]` against the four slabs).
    pub fn intersects_segment(&self, p: (f64, f64), q: (f64, f64)) -> bool {
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        let d = (q.0 - p.0, q.1 - p.1);
        for (start, delta, lo, hi) in [
            (p.0, d.0, self.f[0], self.f[1]),
            (p.1, d.1, self.s[0], self.s[1]),
        ] {
            if delta == 0.0 {
                if start < lo || start > hi {
                    return false;
                }
            } else {
                let (mut ta, mut tb) = ((lo - start) / delta, (hi - start) / delta);
                if ta > tb {
                    std::mem::swap(&mut ta, &mut tb);
                }
                t0 = t0.max(ta);
                t1 = t1.min(tb);
                if t0 > t1 {
                    return false;
                }
            }
        }
        true
    }
}

/// What one image truly shows, tile by tile.
#[derive(Clone, Copy, Debug, Default)]
pub struct TileTruth {
    /// Visible cable crosses the tile.
    pub cable: [[bool; N]; N],
    /// The highest detection probability of a linear feature crossing the tile (0: none).
    pub feature_p: [[f64; N]; N],
    /// Substrate index at the tile centre.
    pub substrate: [[usize; N]; N],
}

/// The camera model.
#[derive(Clone, Debug)]
pub struct CameraModel {
    /// The detect-tiles camera (footprint, tile centres).
    pub camera: Camera,
    /// The whole footprint, body frame.
    pub footprint: Rect,
    /// Each tile's rectangle, body frame, `[row][col]`.
    pub tiles: [[Rect; N]; N],
    /// Half the footprint diagonal (a bound on how far any imaged point is), metres.
    pub reach_m: f64,
}

/// A world point in the body frame of `pose`: (forward, starboard).
pub fn to_body(pose: &Pose2, p: &Point2<f64>) -> (f64, f64) {
    let (s, c) = pose.heading_rad().sin_cos();
    let (dn, de) = (p.x - pose.x_m(), p.y - pose.y_m());
    (c * dn + s * de, -s * dn + c * de)
}

impl CameraModel {
    /// The camera of a scenario.
    ///
    /// # Errors
    /// detect-tiles' error for an impossible field of view or altitude.
    pub fn new(
        hfov_deg: f64,
        vfov_deg: f64,
        altitude_m: f64,
    ) -> Result<Self, cable_detect_tiles::Error> {
        let camera = Camera::try_new(
            hfov_deg.to_radians() as f32,
            vfov_deg.to_radians() as f32,
            altitude_m as f32,
        )?;
        let (h, w) = (f64::from(camera.height_m()), f64::from(camera.width_m()));
        let (tf, ts) = camera.tile_size_m::<N>();
        let (tf, ts) = (f64::from(tf), f64::from(ts));
        let mut tiles = [[Rect {
            f: [0.0; 2],
            s: [0.0; 2],
        }; N]; N];
        for (r, row) in tiles.iter_mut().enumerate() {
            for (c, t) in row.iter_mut().enumerate() {
                let centre = camera.tile_centre::<N>(r, c)?;
                let (cf, cs) = (f64::from(centre.forward_m), f64::from(centre.starboard_m));
                *t = Rect {
                    f: [cf - 0.5 * tf, cf + 0.5 * tf],
                    s: [cs - 0.5 * ts, cs + 0.5 * ts],
                };
            }
        }
        Ok(Self {
            camera,
            footprint: Rect {
                f: [-0.5 * h, 0.5 * h],
                s: [-0.5 * w, 0.5 * w],
            },
            tiles,
            reach_m: 0.5 * (h * h + w * w).sqrt(),
        })
    }

    /// Footprint width (athwartships), metres.
    pub fn width_m(&self) -> f64 {
        self.footprint.s[1] - self.footprint.s[0]
    }

    /// Whether a world point is inside the footprint of an image taken at `pose`.
    pub fn sees(&self, pose: &Pose2, p: &Point2<f64>) -> bool {
        let (f, s) = to_body(pose, p);
        self.footprint.contains(f, s)
    }

    fn mark(&self, pose: &Pose2, seg: &Segment, mut hit: impl FnMut(usize, usize)) {
        let (p, q) = (to_body(pose, &seg.a), to_body(pose, &seg.b));
        if !self.footprint.intersects_segment(p, q) {
            return;
        }
        for (r, row) in self.tiles.iter().enumerate() {
            for (c, t) in row.iter().enumerate() {
                if t.intersects_segment(p, q) {
                    hit(r, c);
                }
            }
        }
    }

    /// What an image taken at the true `pose` shows.
    pub fn truth(&self, world: &World, pose: &Pose2) -> TileTruth {
        let mut truth = TileTruth::default();
        let margin = self.reach_m + 1.0;
        for i in world.cable.segments_near(&pose.position(), margin) {
            if let Some((seg, true)) = world.cable.segment(i) {
                self.mark(pose, &seg, |r, c| {
                    if let Some(v) = truth.cable.get_mut(r).and_then(|row| row.get_mut(c)) {
                        *v = true;
                    }
                });
            }
        }
        let pos = pose.position();
        for f in &world.features {
            let (lo, hi) = f.bbox;
            if pos.x < lo.x - margin
                || pos.x > hi.x + margin
                || pos.y < lo.y - margin
                || pos.y > hi.y + margin
            {
                continue;
            }
            for seg in &f.segments {
                self.mark(pose, seg, |r, c| {
                    if let Some(v) = truth.feature_p.get_mut(r).and_then(|row| row.get_mut(c)) {
                        *v = v.max(f.tile_detect_probability);
                    }
                });
            }
        }
        for (r, row) in truth.substrate.iter_mut().enumerate() {
            for (c, sub) in row.iter_mut().enumerate() {
                if let Some(t) = self.tiles.get(r).and_then(|row| row.get(c)) {
                    let (cf, cs) = (0.5 * (t.f[0] + t.f[1]), 0.5 * (t.s[0] + t.s[1]));
                    let (s, co) = pose.heading_rad().sin_cos();
                    let w = Point2::new(pos.x + co * cf - s * cs, pos.y + s * cf + co * cs);
                    *sub = world.substrate_at(&w);
                }
            }
        }
        truth
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_rect_cases() {
        let r = Rect {
            f: [0.0, 1.0],
            s: [0.0, 1.0],
        };
        assert!(r.intersects_segment((-1.0, 0.5), (2.0, 0.5))); // straight through
        assert!(r.intersects_segment((0.2, 0.2), (0.3, 0.3))); // inside
        assert!(!r.intersects_segment((-1.0, 2.0), (2.0, 2.0))); // above
        assert!(!r.intersects_segment((-1.0, 0.5), (-0.1, 0.5))); // stops short
        assert!(r.intersects_segment((-1.0, 1.0), (1.0, -1.0))); // through a corner region
        assert!(!r.intersects_segment((1.5, 0.0), (2.5, -1.0))); // diagonal, outside
        assert!(!r.intersects_segment((2.5, 0.5), (0.5, 2.5))); // passes outside a corner
        assert!(r.intersects_segment((1.5, 0.0), (0.0, 1.5))); // cuts the corner
    }

    #[test]
    fn footprint_matches_paper() -> Result<(), cable_detect_tiles::Error> {
        let cam = CameraModel::new(60.0, 46.0, 2.0)?;
        assert!((cam.width_m() - 2.31).abs() < 0.01);
        assert!((cam.footprint.f[1] - cam.footprint.f[0] - 1.70).abs() < 0.01);
        Ok(())
    }
}
