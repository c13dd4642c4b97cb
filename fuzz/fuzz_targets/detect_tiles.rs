//! detect-tiles from outside data: arbitrary classifier scores, tile lists and boolean grids,
//! arbitrary camera and detector parameters, then detect -> to_cable -> waypoint with
//! arbitrary poses, frames and look-ahead distances, for a 3 x 3 and a 6 x 6 grid.
//!
//! Asserts: no panic; each constructor accepts exactly what its documentation allows; a
//! refused `set` leaves the grid as it was; the detection agrees with the grid's count and
//! the configuration's thresholds; an observation's position lies inside the camera
//! footprint, its bearing in `(-pi/2, pi/2]`, its quality finite; the cable-frame
//! observation and the waypoint are finite for physical poses, the bearing points along the
//! survey direction and the waypoint lies `L_wp` from the observation.
#![no_main]

use arbitrary::Arbitrary;
use cable_detect_tiles::{
    CableObservation, Camera, Detection, DetectorConfig, Error, FitQuality, SurveyDirection,
    TileGrid,
};
use cable_frame::{CableFrame, CablePoint, Pose2};
use core::f64::consts::{FRAC_PI_2, PI};
use fuzz_inputs::{Real, physical};
use libfuzzer_sys::fuzz_target;
use nalgebra::Point2;

/// Largest camera altitude and mount offset, m, for which finite fits are demanded: a
/// camera a kilometre above the seabed is already far beyond any vehicle's.
const PHYSICAL_CAMERA_M: f32 = 1e3;
/// Largest footprint, m, for which finite fits are demanded (a field of view near pi at a
/// kilometre's altitude gives one of 1e38 m, whose squared tile offsets overflow `f32`).
const PHYSICAL_FOOTPRINT_M: f32 = 1e5;

#[derive(Arbitrary, Debug)]
enum GridChoice {
    /// Row-major bits.
    Bits(u64),
    /// Classifier scores (row-major, padded with zeros) and a threshold.
    Scores(Vec<Real>, Real),
    /// A list of tiles (may be out of range).
    Tiles(Vec<(u8, u8)>),
}

#[derive(Arbitrary, Debug)]
enum ConfigChoice {
    ForCamera,
    Any(u8, Real, Real),
}

#[derive(Arbitrary, Debug)]
struct Input {
    six: bool,
    grid: GridChoice,
    set: (u8, u8, bool),
    camera: (Real, Real, Real),
    mount: Option<(Real, Real)>,
    config: ConfigChoice,
    frame: (Real, Real, Real),
    pose: (Real, Real, Real),
    decreasing: bool,
    look_ahead: Real,
    direct: (Real, Real, Real),
}

fuzz_target!(|input: Input| {
    if input.six {
        run::<6>(&input);
    } else {
        run::<3>(&input);
    }
    direct_observation(&input);
});

fn run<const N: usize>(input: &Input) {
    let Some(mut grid) = grid::<N>(&input.grid) else {
        return;
    };
    let (row, col, value) = (
        usize::from(input.set.0),
        usize::from(input.set.1),
        input.set.2,
    );
    let before = grid;
    match grid.set(row, col, value) {
        Ok(()) => {
            assert!(row < N && col < N);
            assert_eq!(grid.get(row, col), Some(value));
        }
        Err(e) => {
            assert_eq!(e, Error::TileOutOfRange { row, col });
            assert_eq!(grid, before, "a refused set changed the grid");
        }
    }
    assert_eq!(grid.count(), grid.detected_tiles().count());
    assert_eq!(grid.is_full(), grid.count() == N * N);

    let Some(camera) = camera(input) else { return };
    let config = match input.config {
        ConfigChoice::ForCamera => DetectorConfig::for_camera::<N>(&camera),
        ConfigChoice::Any(min, rms, ratio) => {
            let (min, rms, ratio) = (usize::from(min), rms.get_f32(), ratio.get_f32());
            let result = DetectorConfig::try_new(min, rms, ratio);
            let valid = min >= 2
                && rms.is_finite()
                && ratio.is_finite()
                && rms >= 0.0
                && (0.0..=1.0).contains(&ratio);
            assert_eq!(
                result.is_ok(),
                valid,
                "DetectorConfig::try_new{:?}",
                (min, rms, ratio)
            );
            let Ok(config) = result else { return };
            config
        }
    };

    let detection = config.detect(&camera, &grid);
    let count = grid.count();
    let observation = match detection {
        Detection::NoDetection => {
            assert_eq!(count, 0);
            return;
        }
        Detection::TooFewTiles { detected } => {
            assert!(detected == count && count > 0 && count < config.min_tiles());
            return;
        }
        Detection::AllTiles => {
            assert!(grid.is_full() && count >= config.min_tiles());
            return;
        }
        Detection::NotALine(quality) => {
            assert!(count >= config.min_tiles() && !grid.is_full());
            assert_eq!(quality.tiles, count);
            return;
        }
        Detection::Line(observation) => observation,
        other => panic!("a detection outcome this target does not check: {other:?}"),
    };
    assert!(count >= config.min_tiles() && !grid.is_full());
    let quality = observation.quality();
    assert_eq!(quality.tiles, count);
    let physical_camera = [
        input.camera.2.get_f32(),
        camera.mount_offset().forward_m,
        camera.mount_offset().starboard_m,
    ]
    .iter()
    .all(|v| v.abs() <= PHYSICAL_CAMERA_M)
        && camera.width_m().max(camera.height_m()) <= PHYSICAL_FOOTPRINT_M;
    // Known: with a mount offset near f32::MAX (or a footprint near it) the sum of the tile centres overflows and the
    // fit is NaN (found by this target; reported to detect-tiles). Only "no panic" is
    // demanded there.
    if !physical_camera {
        return;
    }
    let position = observation.position();
    assert!(position.forward_m.is_finite() && position.starboard_m.is_finite());
    assert!(quality.rms_residual_m.is_finite() && quality.eigen_ratio.is_finite());
    // The mean of tile centres lies inside the footprint around the mount.
    let mount = camera.mount_offset();
    // f32 rounding of a sum of `count` centres about a mount offset far from the body origin
    // grows with the count and the offset's magnitude (found by this target: 36 tiles, a
    // 92 m mount, a tiny footprint).
    let scale =
        mount.forward_m.abs() + mount.starboard_m.abs() + camera.width_m() + camera.height_m();
    let slack = 1e-4 * (1.0 + camera.width_m() + camera.height_m())
        + 4.0 * count as f32 * f32::EPSILON * scale;
    assert!((position.forward_m - mount.forward_m).abs() <= 0.5 * camera.height_m() + slack);
    assert!((position.starboard_m - mount.starboard_m).abs() <= 0.5 * camera.width_m() + slack);
    assert!(quality.rms_residual_m >= 0.0 && quality.rms_residual_m <= config.max_rms_residual_m());
    assert!(quality.eigen_ratio >= 0.0 && quality.eigen_ratio <= config.max_eigen_ratio());
    let bearing = observation.bearing_rad();
    assert!(
        bearing > -core::f32::consts::FRAC_PI_2 && bearing <= core::f32::consts::FRAC_PI_2,
        "bearing {bearing}"
    );

    let (fx, fy, fh) = (
        input.frame.0.get(),
        input.frame.1.get(),
        input.frame.2.get(),
    );
    let Ok(frame) = CableFrame::try_from_origin_heading(Point2::new(fx, fy), fh) else {
        return;
    };
    let (px, py, ph) = (input.pose.0.get(), input.pose.1.get(), input.pose.2.get());
    let Ok(pose) = Pose2::try_new(px, py, ph) else {
        return;
    };
    let direction = if input.decreasing {
        SurveyDirection::Decreasing
    } else {
        SurveyDirection::Increasing
    };
    let cable = observation.to_cable(&frame, &pose, direction);
    assert_eq!(cable.direction(), direction);
    assert_eq!(cable.quality(), quality);
    if ![fx, fy, px, py].into_iter().all(physical) {
        return;
    }
    check_cable_observation(&cable);
    waypoint(&cable, input.look_ahead.get());
}

fn grid<const N: usize>(choice: &GridChoice) -> Option<TileGrid<N>> {
    match choice {
        GridChoice::Bits(bits) => {
            let mut detected = [[false; N]; N];
            for (k, cell) in detected.iter_mut().flatten().enumerate() {
                *cell = bits >> (k % 64) & 1 == 1;
            }
            let grid = TileGrid::from_bools(detected);
            assert_eq!(grid.as_bools(), &detected);
            Some(grid)
        }
        GridChoice::Scores(values, threshold) => {
            let mut scores = [[0.0_f32; N]; N];
            for (cell, value) in scores.iter_mut().flatten().zip(values) {
                *cell = value.get_f32();
            }
            let threshold = threshold.get_f32();
            let result = TileGrid::from_scores(&scores, threshold);
            let first_bad = scores
                .iter()
                .flatten()
                .position(|s| !s.is_finite())
                .map(|k| (k / N, k % N));
            match (result, first_bad) {
                (Err(Error::NonFinite), _) => assert!(!threshold.is_finite()),
                (Err(Error::NonFiniteScore { row, col }), Some(bad)) => {
                    assert!(threshold.is_finite());
                    assert_eq!((row, col), bad);
                }
                (Ok(grid), None) => {
                    assert!(threshold.is_finite());
                    for (r, row) in scores.iter().enumerate() {
                        for (c, &s) in row.iter().enumerate() {
                            assert_eq!(grid.get(r, c), Some(s >= threshold));
                        }
                    }
                    return Some(grid);
                }
                (other, bad) => panic!("from_scores = {other:?} with first bad score {bad:?}"),
            }
            None
        }
        GridChoice::Tiles(tiles) => {
            let tiles: Vec<(usize, usize)> = tiles
                .iter()
                .take(64)
                .map(|&(r, c)| (usize::from(r % 8), usize::from(c % 8)))
                .collect();
            let result = TileGrid::<N>::from_tiles(&tiles);
            let first_bad = tiles.iter().find(|(r, c)| *r >= N || *c >= N);
            match (result, first_bad) {
                (Ok(grid), None) => {
                    for &(r, c) in &tiles {
                        assert_eq!(grid.get(r, c), Some(true));
                    }
                    let listed = |r: usize, c: usize| tiles.contains(&(r, c));
                    assert!(grid.detected_tiles().all(|(r, c)| listed(r, c)));
                    Some(grid)
                }
                (Err(e), Some(&(row, col))) => {
                    assert_eq!(e, Error::TileOutOfRange { row, col });
                    None
                }
                (other, bad) => panic!("from_tiles = {other:?} with first bad tile {bad:?}"),
            }
        }
    }
}

fn camera(input: &Input) -> Option<Camera> {
    let (h, v, alt) = (
        input.camera.0.get_f32(),
        input.camera.1.get_f32(),
        input.camera.2.get_f32(),
    );
    let camera = match Camera::try_new(h, v, alt) {
        Ok(camera) => camera,
        Err(e) => {
            match e {
                Error::NonFinite => assert!(!(h.is_finite() && v.is_finite() && alt.is_finite())),
                Error::NonPositiveAltitude => assert!(alt <= 0.0),
                Error::FovOutOfRange => {}
                other => panic!("Camera::try_new: unexpected {other:?}"),
            }
            return None;
        }
    };
    let fov = |f: f32| f > 0.0 && f < core::f32::consts::PI;
    assert!(alt > 0.0 && fov(h) && fov(v));
    assert!(camera.width_m().is_finite() && camera.width_m() > 0.0);
    assert!(camera.height_m().is_finite() && camera.height_m() > 0.0);
    let Some((f, s)) = input.mount else {
        return Some(camera);
    };
    let (f, s) = (f.get_f32(), s.get_f32());
    let mounted = camera.with_mount_offset(f, s);
    assert_eq!(mounted.is_ok(), f.is_finite() && s.is_finite());
    mounted.ok()
}

fn check_cable_observation(cable: &CableObservation) {
    let p = cable.position();
    assert!(p.is_finite(), "non-finite cable observation {cable:?}");
    let bearing = cable.bearing_rad();
    assert!(
        bearing.is_finite() && bearing.abs() <= PI + 1e-12,
        "bearing {bearing}"
    );
    let deviation = cable.deviation_from_survey_rad();
    assert!(
        deviation.abs() <= FRAC_PI_2 + 1e-9,
        "deviation {deviation} from the survey"
    );
}

fn waypoint(cable: &CableObservation, look_ahead_m: f64) {
    match cable.waypoint(look_ahead_m) {
        Ok(wp) => {
            assert!(look_ahead_m.is_finite() && look_ahead_m > 0.0);
            assert!(wp.is_finite());
            let p = cable.position();
            // The distance in units of the look-ahead: near f64::MAX the distance itself can
            // round up past it (found by this target).
            let relative = ((wp.along_m - p.along_m) / look_ahead_m)
                .hypot((wp.normal_m - p.normal_m) / look_ahead_m);
            let scale = look_ahead_m + p.along_m.abs() + p.normal_m.abs();
            // The documented bound of the single-precision offset (3e-7 L_wp), a relative
            // tolerance for the f64 sum, and an absolute one for subnormal look-aheads, where
            // every product rounds to a multiple of the smallest subnormal (found by this target).
            let tolerance = 3e-7 * look_ahead_m + 1e-9 * scale + f64::MIN_POSITIVE;
            assert!(
                (relative - 1.0).abs() <= tolerance / look_ahead_m,
                "waypoint {wp:?} of {cable:?}"
            );
            // It lies ahead along the survey direction (or level with it, at right angles).
            let ahead = (wp.along_m - p.along_m) * cable.direction().sign();
            assert!(ahead >= -tolerance);
        }
        Err(Error::NonFinite) => {
            // Either the distance is not finite, or it is so large that the waypoint overflows.
            assert!(
                !(look_ahead_m.is_finite() && look_ahead_m <= 1e300),
                "L_wp = {look_ahead_m}"
            );
        }
        Err(Error::NonPositiveLookAhead) => assert!(look_ahead_m <= 0.0),
        Err(other) => panic!("waypoint: unexpected {other:?}"),
    }
}

/// An observation from its parts (a simulator's), with any position and bearing.
fn direct_observation(input: &Input) {
    let (x, y, b) = (
        input.direct.0.get(),
        input.direct.1.get(),
        input.direct.2.get(),
    );
    let quality = FitQuality {
        tiles: 3,
        rms_residual_m: 0.0,
        eigen_ratio: 0.0,
    };
    let direction = if input.decreasing {
        SurveyDirection::Decreasing
    } else {
        SurveyDirection::Increasing
    };
    let result = CableObservation::try_new(CablePoint::new(x, y), b, direction, quality);
    assert_eq!(
        result.is_ok(),
        x.is_finite() && y.is_finite() && b.is_finite()
    );
    if let Ok(cable) = result {
        check_cable_observation(&cable);
        if physical(x) && physical(y) {
            waypoint(&cable, input.look_ahead.get());
        }
    }
}
