//! Edge cases of the validated inputs: grids, scores, cameras, configurations.
mod common;
use cable_detect_tiles::{Camera, DetectorConfig, Error, TileGrid};
use common::*;

#[test]
fn paper_camera_footprint() {
    // Independent: 2 h tan(fov/2) in f64.
    let width = 4.0 * 30f64.to_radians().tan();
    let height = 4.0 * 23f64.to_radians().tan();
    let camera = paper_camera();
    assert!((f64::from(camera.width_m()) - width).abs() < 1e-6);
    assert!((f64::from(camera.height_m()) - height).abs() < 1e-6);
    // The paper's rounded 2.3 m x 1.7 m.
    assert!((camera.width_m() - 2.3).abs() < 0.01);
    assert!((camera.height_m() - 1.7).abs() < 0.01);
}

#[test]
fn camera_rejects_bad_input() {
    let ok = 1.0;
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        assert_eq!(Camera::try_new(bad, ok, ok), Err(Error::NonFinite));
        assert_eq!(Camera::try_new(ok, bad, ok), Err(Error::NonFinite));
        assert_eq!(Camera::try_new(ok, ok, bad), Err(Error::NonFinite));
        assert_eq!(
            Camera::try_new(ok, ok, ok)
                .unwrap()
                .with_mount_offset(bad, 0.0),
            Err(Error::NonFinite)
        );
        assert_eq!(
            Camera::try_new(ok, ok, ok)
                .unwrap()
                .with_mount_offset(0.0, bad),
            Err(Error::NonFinite)
        );
    }
    for alt in [0.0, -0.0, -1.0, -f32::MIN_POSITIVE] {
        assert_eq!(
            Camera::try_new(ok, ok, alt),
            Err(Error::NonPositiveAltitude)
        );
    }
    for fov in [0.0, -0.1, core::f32::consts::PI, 3.2, 10.0] {
        assert_eq!(Camera::try_new(fov, ok, ok), Err(Error::FovOutOfRange));
        assert_eq!(Camera::try_new(ok, fov, ok), Err(Error::FovOutOfRange));
    }
    // Just below pi the footprint is huge but finite; with a huge altitude it overflows.
    let below_pi = core::f32::consts::PI.next_down();
    let wide = Camera::try_new(below_pi, ok, 1.0).unwrap();
    assert!(wide.width_m().is_finite() && wide.width_m() > 1e6);
    assert_eq!(
        Camera::try_new(below_pi, ok, 1e35),
        Err(Error::FovOutOfRange)
    );
}

#[test]
fn tile_centres_follow_the_documented_axes() {
    let camera = paper_camera();
    let (h, w) = (camera.height_m(), camera.width_m());
    // Top-left tile: most forward, most to port.
    let tl = camera.tile_centre::<3>(0, 0).unwrap();
    assert!((tl.forward_m - h / 3.0).abs() < 1e-6 && (tl.starboard_m + w / 3.0).abs() < 1e-6);
    let centre = camera.tile_centre::<3>(1, 1).unwrap();
    assert_eq!((centre.forward_m, centre.starboard_m), (0.0, 0.0));
    let br = camera.tile_centre::<3>(2, 2).unwrap();
    assert!((br.forward_m + h / 3.0).abs() < 1e-6 && (br.starboard_m - w / 3.0).abs() < 1e-6);
    // Even grid: no tile at the centre.
    let t = camera.tile_centre::<2>(0, 1).unwrap();
    assert!((t.forward_m - h / 4.0).abs() < 1e-6 && (t.starboard_m - w / 4.0).abs() < 1e-6);
    assert_eq!(
        camera.tile_centre::<3>(3, 0),
        Err(Error::TileOutOfRange { row: 3, col: 0 })
    );
    assert_eq!(
        camera.tile_centre::<3>(0, usize::MAX),
        Err(Error::TileOutOfRange {
            row: 0,
            col: usize::MAX
        })
    );
    // The mount offset shifts every centre.
    let mounted = camera.with_mount_offset(0.5, -0.25).unwrap();
    let m = mounted.tile_centre::<3>(0, 0).unwrap();
    assert!((m.forward_m - tl.forward_m - 0.5).abs() < 1e-6);
    assert!((m.starboard_m - tl.starboard_m + 0.25).abs() < 1e-6);
    // N = 1: the one tile is the image centre.
    let one = camera.tile_centre::<1>(0, 0).unwrap();
    assert_eq!((one.forward_m, one.starboard_m), (0.0, 0.0));
}

#[test]
fn scores_and_thresholds() {
    let scores = [[0.1, 0.6, 0.5], [f32::MIN, 0.49, 1.0], [0.0, -3.0, 0.5]];
    let grid = TileGrid::from_scores(&scores, 0.5).unwrap();
    let expected = TileGrid::from_bools([
        [false, true, true],
        [false, false, true],
        [false, false, true],
    ]);
    assert_eq!(grid, expected);
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        assert_eq!(TileGrid::from_scores(&scores, bad), Err(Error::NonFinite));
        let mut s = scores;
        s[2][1] = bad;
        assert_eq!(
            TileGrid::from_scores(&s, 0.5),
            Err(Error::NonFiniteScore { row: 2, col: 1 })
        );
        // The first bad tile in row-major order is reported.
        s[0][2] = bad;
        assert_eq!(
            TileGrid::from_scores(&s, 0.5),
            Err(Error::NonFiniteScore { row: 0, col: 2 })
        );
    }
}

#[test]
fn grid_construction_and_failed_set_keeps_state() {
    let mut grid = TileGrid::<3>::from_tiles(&[(0, 0), (1, 1), (0, 0)]).unwrap();
    assert_eq!(grid.count(), 2);
    let before = grid;
    assert_eq!(
        grid.set(0, 3, true),
        Err(Error::TileOutOfRange { row: 0, col: 3 })
    );
    assert_eq!(grid, before);
    assert_eq!(
        TileGrid::<3>::from_tiles(&[(0, 0), (5, 1)]),
        Err(Error::TileOutOfRange { row: 5, col: 1 })
    );
    assert_eq!(grid.get(3, 0), None);
    grid.set(1, 1, false).unwrap();
    assert_eq!(grid.detected_tiles().collect::<Vec<_>>(), vec![(0, 0)]);
    assert!(TileGrid::<2>::from_bools([[true; 2]; 2]).is_full());
    assert!(!TileGrid::<2>::default().is_full());
}

#[test]
fn config_validation() {
    assert_eq!(
        DetectorConfig::try_new(0, 0.5, 0.5),
        Err(Error::MinTilesTooSmall)
    );
    assert_eq!(
        DetectorConfig::try_new(1, 0.5, 0.5),
        Err(Error::MinTilesTooSmall)
    );
    assert!(DetectorConfig::try_new(2, 0.0, 0.0).is_ok());
    assert!(DetectorConfig::try_new(2, 0.5, 1.0).is_ok());
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        assert_eq!(DetectorConfig::try_new(2, bad, 0.5), Err(Error::NonFinite));
        assert_eq!(DetectorConfig::try_new(2, 0.5, bad), Err(Error::NonFinite));
    }
    assert_eq!(
        DetectorConfig::try_new(2, -0.1, 0.5),
        Err(Error::NegativeResidual)
    );
    assert_eq!(
        DetectorConfig::try_new(2, 0.5, -0.1),
        Err(Error::RatioOutOfRange)
    );
    assert_eq!(
        DetectorConfig::try_new(2, 0.5, 1.01),
        Err(Error::RatioOutOfRange)
    );
}

#[test]
fn errors_display() {
    let all = [
        Error::NonFinite,
        Error::NonPositiveAltitude,
        Error::FovOutOfRange,
        Error::NonFiniteScore { row: 1, col: 2 },
        Error::TileOutOfRange { row: 1, col: 2 },
        Error::MinTilesTooSmall,
        Error::NegativeResidual,
        Error::RatioOutOfRange,
        Error::NonPositiveLookAhead,
    ];
    for (i, a) in all.iter().enumerate() {
        assert!(!a.to_string().is_empty());
        for b in &all[i + 1..] {
            assert_ne!(a.to_string(), b.to_string());
        }
    }
    let e: &dyn core::error::Error = &Error::NonFinite;
    assert!(e.source().is_none());
}
