//! Inputs whose arithmetic overflows `f32` (found by fuzzing) never yield a line with NaN.

use cable_detect_tiles::{Camera, Detection, DetectorConfig, TileGrid};

#[test]
fn a_mount_offset_near_f32_max_gives_no_line() {
    let camera = Camera::try_new(1.0, 0.8, 2.0)
        .unwrap()
        .with_mount_offset(f32::MAX, f32::MAX)
        .unwrap();
    let grid = TileGrid::<3>::from_tiles(&[(0, 1), (1, 1), (2, 1)]).unwrap();
    let detection = DetectorConfig::for_camera::<3>(&camera).detect(&camera, &grid);
    match detection {
        Detection::Line(obs) => {
            assert!(obs.position().forward_m.is_finite() && obs.bearing_rad().is_finite());
        }
        other => assert!(matches!(other, Detection::NotALine(_)), "{other:?}"),
    }
}
