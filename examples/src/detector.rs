//! The classifier model: per-tile detections drawn from the substrate's rates, and the
//! translation of the paper's per-image rates into per-tile ones.
//!
//! Per tile, independently:
//! - a tile that visible cable crosses is marked with probability `1 - fn` (the substrate's
//!   per-tile false-negative rate at the tile centre);
//! - otherwise, a tile that a linear feature crosses is marked with the feature's
//!   probability (spatially correlated false positives: the feature is there in every
//!   image that sees it);
//! - otherwise it is a false positive with the substrate's per-tile rate.
//!
//! ## From per-image to per-tile rates
//!
//! The paper's rates are per image. On the vehicle an image yields an observation when the
//! detector rule (`cable_detect_tiles::DetectorConfig::for_camera`: at least two tiles, forming
//! a line) accepts the marked tiles. With independent tiles at rate `p`, the probability
//! that an image yields an observation is
//!
//! ```text
//! P(p) = sum over the 512 subsets S of the 3 x 3 tiles with detect(S) = Line of
//!        p^|S| (1 - p)^(9 - |S|)
//! ```
//!
//! evaluated with the library's own `detect`, and `p` is solved from `P(p) = P_image` by
//! bisection (`P` is increasing on `[0, 1/2]`). For the cable recall the image holds a cable:
//! the tiles it crosses are averaged over a deterministic sweep of cable lines (180
//! directions x 201 offsets, every line that crosses the footprint counted with equal
//! weight, i.e. position and direction uniform), each crossed tile marked with probability
//! `q = 1 - fn`, the others not (false positives add well under 1 % to recall), and `q`
//! solved from the recall by bisection.

use cable_detect_tiles::{Detection, DetectorConfig, TileGrid};
use rand::Rng;

use crate::camera::{CameraModel, N, TileTruth};
use crate::scenario::Scenario;
use crate::world::World;

const TILES: usize = N * N;
const MASKS: usize = 1 << TILES;

fn grid_of(mask: usize) -> TileGrid<N> {
    let mut b = [[false; N]; N];
    for (i, row) in b.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = mask & (1 << (i * N + j)) != 0;
        }
    }
    TileGrid::from_bools(b)
}

/// For each of the 512 tile subsets, whether the detector rule gives a line.
pub fn line_table(cam: &CameraModel, cfg: &DetectorConfig) -> Vec<bool> {
    (0..MASKS)
        .map(|m| matches!(cfg.detect(&cam.camera, &grid_of(m)), Detection::Line(_)))
        .collect()
}

/// Per-image observation probability for background tiles at per-tile rate `p`.
pub fn image_rate_from_tile(table: &[bool], p: f64) -> f64 {
    table
        .iter()
        .enumerate()
        .filter(|(_, ok)| **ok)
        .map(|(m, _)| {
            let k = m.count_ones() as i32;
            p.powi(k) * (1.0 - p).powi(TILES as i32 - k)
        })
        .sum()
}

/// The tile masks crossed by a deterministic sweep of lines over the footprint, as
/// (mask, number of lines) pairs.
pub fn crossing_masks(cam: &CameraModel) -> Vec<(usize, usize)> {
    let r = cam.reach_m;
    let mut masks = Vec::new();
    for ia in 0..180 {
        let th = (ia as f64 + 0.5).to_radians();
        let (s, c) = th.sin_cos();
        for io in 0..=200 {
            let off = -r + 2.0 * r * io as f64 / 200.0;
            // Line through (off * normal) with direction (c, s), long enough to cross all.
            let (nx, ny) = (-s * off, c * off);
            let p = (nx - 2.0 * r * c, ny - 2.0 * r * s);
            let q = (nx + 2.0 * r * c, ny + 2.0 * r * s);
            let mut m = 0usize;
            for (i, row) in cam.tiles.iter().enumerate() {
                for (j, t) in row.iter().enumerate() {
                    if t.intersects_segment(p, q) {
                        m |= 1 << (i * N + j);
                    }
                }
            }
            if m != 0 {
                masks.push(m);
            }
        }
    }
    // A few dozen distinct masks: count them once instead of summing 36,000 lines at every
    // bisection step.
    masks.sort_unstable();
    let mut counted: Vec<(usize, usize)> = Vec::new();
    for m in masks {
        match counted.last_mut() {
            Some((last, n)) if *last == m => *n += 1,
            _ => counted.push((m, 1)),
        }
    }
    counted
}

/// Per-image recall when each crossed tile is marked with probability `q`.
pub fn recall_from_tile(table: &[bool], masks: &[(usize, usize)], q: f64) -> f64 {
    let lines: usize = masks.iter().map(|(_, n)| n).sum();
    if lines == 0 {
        return 0.0;
    }
    let total: f64 = masks
        .iter()
        .map(|&(m, count)| {
            let k = m.count_ones() as i32;
            // Sum over subsets of m.
            let mut sub = m;
            let mut acc = 0.0;
            loop {
                if table.get(sub).copied().unwrap_or(false) {
                    let j = sub.count_ones() as i32;
                    acc += q.powi(j) * (1.0 - q).powi(k - j);
                }
                if sub == 0 {
                    break;
                }
                sub = (sub - 1) & m;
            }
            acc * count as f64
        })
        .sum();
    total / lines as f64
}

/// Solves an increasing `f(x) = target` on `[lo, hi]` by bisection.
fn bisect(f: impl Fn(f64) -> f64, target: f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The derived per-tile rates of a scenario.
#[derive(Clone, Debug)]
pub struct DerivedRates {
    /// `(fp_per_tile, fn_per_tile)` per substrate, in scenario order.
    pub substrate: Vec<(f64, f64)>,
    /// The default per-tile false-negative rate.
    pub cable_fn_per_tile: f64,
    /// Per-image false-positive rate the per-tile rate gives back, per substrate.
    pub fp_per_image: Vec<f64>,
    /// Per-image cable recall the per-tile rate gives back.
    pub recall_per_image: f64,
}

/// Converts the scenario's rates into per-tile rates.
pub fn derive_rates(s: &Scenario, cam: &CameraModel) -> DerivedRates {
    let cfg = DetectorConfig::for_camera::<N>(&cam.camera);
    let table = line_table(cam, &cfg);
    let masks = crossing_masks(cam);
    let cable_fn = match (
        s.detector.cable_fn_per_tile,
        s.detector.cable_recall_per_image,
    ) {
        (Some(f), _) => f,
        (None, Some(r)) => 1.0 - bisect(|q| recall_from_tile(&table, &masks, q), r, 0.0, 1.0),
        (None, None) => 0.0,
    };
    let substrate: Vec<(f64, f64)> = s
        .substrate
        .iter()
        .map(|sub| {
            let fp = match (sub.fp_per_tile, sub.fp_per_image) {
                (Some(p), _) => p,
                (None, Some(pi)) => bisect(|p| image_rate_from_tile(&table, p), pi, 0.0, 0.5),
                (None, None) => 0.0,
            };
            (fp, sub.fn_per_tile.unwrap_or(cable_fn))
        })
        .collect();
    DerivedRates {
        fp_per_image: substrate
            .iter()
            .map(|&(fp, _)| image_rate_from_tile(&table, fp))
            .collect(),
        recall_per_image: recall_from_tile(&table, &masks, 1.0 - cable_fn),
        substrate,
        cable_fn_per_tile: cable_fn,
    }
}

/// Draws one image's classifier output.
pub fn draw(truth: &TileTruth, world: &World, rng: &mut impl Rng) -> TileGrid<N> {
    let mut out = [[false; N]; N];
    for (r, row) in out.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            let cable = truth
                .cable
                .get(r)
                .and_then(|x| x.get(c))
                .copied()
                .unwrap_or(false);
            let feature = truth
                .feature_p
                .get(r)
                .and_then(|x| x.get(c))
                .copied()
                .unwrap_or(0.0);
            let sub = truth
                .substrate
                .get(r)
                .and_then(|x| x.get(c))
                .and_then(|&i| world.substrates.get(i));
            let (fp, fn_) = sub.map_or((0.0, 0.0), |s| (s.fp_per_tile, s.fn_per_tile));
            // One uniform draw per tile whatever the case, so the random stream (and thus
            // every later draw) does not depend on what the tile shows.
            let u: f64 = rng.random();
            *v = if cable {
                u >= fn_
            } else if feature > 0.0 {
                u < feature.max(fp)
            } else {
                u < fp
            };
        }
    }
    TileGrid::from_bools(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup() -> Option<(CameraModel, Vec<bool>)> {
        let cam = CameraModel::new(60.0, 46.0, 2.0).ok()?;
        let cfg = DetectorConfig::for_camera::<N>(&cam.camera);
        let t = line_table(&cam, &cfg);
        Some((cam, t))
    }

    #[test]
    fn every_pair_is_a_line_and_small_p_is_36_p_squared() {
        let Some((_, t)) = setup() else {
            panic!("camera")
        };
        let pairs = (0..MASKS)
            .filter(|m| m.count_ones() == 2)
            .filter(|&m| t[m])
            .count();
        assert_eq!(pairs, 36);
        assert!(!t[MASKS - 1], "all tiles is not a line");
        let p = 1e-4;
        let r = image_rate_from_tile(&t, p);
        assert!((r / (36.0 * p * p) - 1.0).abs() < 0.01);
    }

    #[test]
    fn bisection_inverts() {
        let Some((cam, t)) = setup() else {
            panic!("camera")
        };
        let p = bisect(|p| image_rate_from_tile(&t, p), 0.0078, 0.0, 0.5);
        assert!((image_rate_from_tile(&t, p) - 0.0078).abs() < 1e-9);
        let masks = crossing_masks(&cam);
        assert!(!masks.is_empty());
        assert!((recall_from_tile(&t, &masks, 1.0) - 1.0).abs() < 0.2);
        assert!(recall_from_tile(&t, &masks, 0.0).abs() < 1e-12);
    }
}
