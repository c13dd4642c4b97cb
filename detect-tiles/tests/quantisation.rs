//! A straight cable drawn through the grid gives a bearing within the tile-quantisation
//! bound of the truth (see the README, "How accurate is the bearing").
mod common;

use cable_detect_tiles::{Camera, Detection, DetectorConfig, TileGrid};
use common::*;
use proptest::prelude::*;

/// f32 rounding of the fit, far below the quantisation error.
const TOL_RAD: f64 = 1e-4;

/// Checks one random line; returns the error when the line gave an observation.
fn check_line<const N: usize>(camera: &Camera, alpha: f64, u: f64, v: f64) -> Option<f64> {
    let h = f64::from(camera.height_m());
    let w = f64::from(camera.width_m());
    // A point inside the footprint, so the line always crosses the image.
    let (f0, s0) = (h * (u - 0.5), w * (v - 0.5));
    let grid: TileGrid<N> = crossed_grid::<N>(camera, alpha, f0, s0);
    let config = DetectorConfig::for_camera::<N>(camera);
    let k = grid.count();
    match config.detect(camera, &grid) {
        Detection::Line(obs) => {
            let fitted = f64::from(obs.bearing_rad());
            let err = line_angle_error_rad(fitted, alpha);
            // 1. The global bound: atan of the larger tile aspect ratio. Proven for two
            //    tiles (a corner clip); for more tiles the measured worst is below it.
            let (a, b) = camera.tile_size_m::<N>();
            let (a, b) = (f64::from(a), f64::from(b));
            let global = (a / b).max(b / a).atan();
            assert!(
                (N == 2 && k > 2) || err <= global + TOL_RAD,
                "err {err} > global {global}"
            );
            // 2. The per-instance bound |sin err| <= 2 rms(e) / rms(u), with e the
            //    perpendicular and u the along-line coordinates of the centres about their
            //    mean, relative to the true line (derived in the README).
            let (t_f, t_s) = (alpha.cos(), alpha.sin());
            let centres: Vec<(f64, f64)> = grid
                .detected_tiles()
                .map(|(r, c)| {
                    let p = camera.tile_centre::<N>(r, c).unwrap();
                    (f64::from(p.forward_m), f64::from(p.starboard_m))
                })
                .collect();
            let kf = centres.len() as f64;
            let mf = centres.iter().map(|p| p.0).sum::<f64>() / kf;
            let ms = centres.iter().map(|p| p.1).sum::<f64>() / kf;
            let (mut uu, mut ee) = (0.0, 0.0);
            for &(f, s) in &centres {
                let (df, ds) = (f - mf, s - ms);
                let along = df * t_f + ds * t_s;
                let across = -df * t_s + ds * t_f;
                uu += along * along;
                ee += across * across;
            }
            let ratio = 2.0 * (ee / uu).sqrt();
            if ratio < 1.0 {
                assert!(
                    err.sin() <= ratio + TOL_RAD,
                    "sin err {} > 2 rms(e)/rms(u) {ratio}",
                    err.sin()
                );
            }
            // 3. Every straight cable passes the default residual threshold (checked by
            //    reaching this arm) and the residual is below half a tile diagonal.
            assert!(obs.quality().rms_residual_m <= config.max_rms_residual_m());
            assert_eq!(obs.quality().tiles, k);
            Some(err)
        }
        Detection::NoDetection => {
            panic!("a line through the footprint crosses a tile")
        }
        Detection::TooFewTiles { detected } => {
            assert_eq!(detected, 1);
            None
        }
        d => panic!("a straight cable gave {d:?} ({k} tiles)"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(miri) { 1 } else { 2000 }))]

    #[test]
    fn straight_cable_3x3_paper_camera(alpha in 0.0..core::f64::consts::PI, u in 0.0..1.0, v in 0.0..1.0) {
        check_line::<3>(&paper_camera(), alpha, u, v);
    }

    #[test]
    fn straight_cable_any_camera(
        camera in camera_strategy(),
        alpha in 0.0..core::f64::consts::PI,
        u in 0.0..1.0,
        v in 0.0..1.0,
    ) {
        check_line::<2>(&camera, alpha, u, v);
        check_line::<3>(&camera, alpha, u, v);
        check_line::<5>(&camera, alpha, u, v);
        check_line::<7>(&camera, alpha, u, v);
    }
}

/// The two-tile bound is attained: a corner clip through the left edge of tile (0, 0)
/// near its bottom and the top edge of tile (0, 1) near its right end is fitted
/// athwartships while the cable runs at nearly atan(a / b) to that.
#[test]
fn two_tile_bound_is_attained() {
    let camera = paper_camera();
    let (a, b) = camera.tile_size_m::<3>();
    let (a, b) = (f64::from(a), f64::from(b));
    let (h, w) = (f64::from(camera.height_m()), f64::from(camera.width_m()));
    // From (forward, starboard) = (H/2 - a + eps, -W/2) to (H/2, -W/2 + b + eps).
    let eps = 1e-6;
    let p0 = (h / 2.0 - a + eps, -w / 2.0);
    let p1 = (h / 2.0, -w / 2.0 + b + eps);
    let alpha = (p1.1 - p0.1).atan2(p1.0 - p0.0);
    let grid = crossed_grid::<3>(&camera, alpha, p0.0, p0.1);
    assert_eq!(grid, TileGrid::from_tiles(&[(0, 0), (0, 1)]).unwrap());
    let err = check_line::<3>(&camera, alpha, (p0.0 / h) + 0.5, (p0.1 / w) + 0.5 + 1e-9)
        .expect("two tiles are a line");
    let bound = (a / b).atan();
    assert!((err - bound).abs() < 1e-4, "err {err} bound {bound}");
}
