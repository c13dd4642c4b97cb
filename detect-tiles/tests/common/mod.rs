//! Test helpers: an independent, exact (f64) rasteriser of a straight cable onto the tiles,
//! and the strategies the property tests share.
//!
//! f32 values are drawn on an integer grid of 2^24 steps and scaled: proptest 1.12's f32
//! range sampler can trip its own debug assertion (`self.low - result < initial.step` in
//! `float_samplers.rs`) on some seeds, which fails a run for no fault of the code under test.
#![allow(dead_code)]

use cable_detect_tiles::{Camera, TileGrid};
use proptest::prelude::*;

/// The tiles of an `N x N` grid whose open square the infinite line through the footprint
/// point `(forward0_m, starboard0_m)` with direction `alpha_rad` (from forward towards
/// starboard) crosses. Computed from the footprint alone, independently of the crate's
/// tile-centre code: tile `(r, c)` covers forward `[H/2 - (r+1) H/N, H/2 - r H/N]` and
/// starboard `[-W/2 + c W/N, -W/2 + (c+1) W/N]`. The line crosses the open square exactly
/// when the square's corners lie strictly on both sides of it.
pub fn crossed_grid<const N: usize>(
    camera: &Camera,
    alpha_rad: f64,
    forward0_m: f64,
    starboard0_m: f64,
) -> TileGrid<N> {
    let h = f64::from(camera.height_m());
    let w = f64::from(camera.width_m());
    let n = N as f64;
    // Unit normal of the line in (forward, starboard).
    let (normal_f, normal_s) = (-alpha_rad.sin(), alpha_rad.cos());
    let mut grid = TileGrid::<N>::empty();
    for r in 0..N {
        for c in 0..N {
            let f_hi = h / 2.0 - r as f64 * h / n;
            let f_lo = h / 2.0 - (r + 1) as f64 * h / n;
            let s_lo = -w / 2.0 + c as f64 * w / n;
            let s_hi = -w / 2.0 + (c + 1) as f64 * w / n;
            let mut min = f64::INFINITY;
            let mut max = f64::NEG_INFINITY;
            for (f, s) in [(f_lo, s_lo), (f_lo, s_hi), (f_hi, s_lo), (f_hi, s_hi)] {
                let d = normal_f * (f - forward0_m) + normal_s * (s - starboard0_m);
                min = min.min(d);
                max = max.max(d);
            }
            if min < 0.0 && max > 0.0 {
                grid.set(r, c, true).unwrap();
            }
        }
    }
    grid
}

/// The angle between two undirected lines, in `[0, pi/2]`.
pub fn line_angle_error_rad(a_rad: f64, b_rad: f64) -> f64 {
    let d = (a_rad - b_rad).rem_euclid(core::f64::consts::PI);
    d.min(core::f64::consts::PI - d)
}

/// The paper's camera: 60 x 46 degrees at 2 m.
pub fn paper_camera() -> Camera {
    Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).unwrap()
}

/// A camera with a square footprint (equal fields of view).
pub fn square_camera() -> Camera {
    Camera::try_new(1.0, 1.0, 2.0).unwrap()
}

/// An f32 drawn uniformly from `[lo, hi)` on a grid of 2^24 steps.
pub fn f32_in(lo: f64, hi: f64) -> impl Strategy<Value = f32> {
    const STEPS: u32 = 1 << 24;
    (0..STEPS).prop_map(move |i| (lo + (hi - lo) * f64::from(i) / f64::from(STEPS)) as f32)
}

/// A camera with fields of view 0.2 to 2.6 rad and an altitude of 0.3 to 20 m.
pub fn camera_strategy() -> impl Strategy<Value = Camera> {
    (f32_in(0.2, 2.6), f32_in(0.2, 2.6), f32_in(0.3, 20.0))
        .prop_map(|(hfov, vfov, alt)| Camera::try_new(hfov, vfov, alt).unwrap())
}
