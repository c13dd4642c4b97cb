//! Tiles to a body-frame observation: outcomes, an independent f64 reference, symmetries.
mod common;

use cable_detect_tiles::{Camera, Detection, DetectorConfig, FitQuality, TileGrid};
use common::*;
use nalgebra::{Matrix2, SymmetricEigen};
use proptest::prelude::*;

fn permissive() -> DetectorConfig {
    DetectorConfig::try_new(2, 1e9, 1.0).unwrap()
}

fn line<const N: usize>(
    camera: &Camera,
    tiles: &[(usize, usize)],
) -> cable_detect_tiles::BodyObservation {
    let grid = TileGrid::<N>::from_tiles(tiles).unwrap();
    match permissive().detect(camera, &grid) {
        Detection::Line(obs) => obs,
        d => panic!("expected a line, got {d:?}"),
    }
}

#[test]
fn outcomes_are_distinct() {
    let camera = paper_camera();
    let config = DetectorConfig::for_camera::<3>(&camera);
    assert_eq!(
        config.detect(&camera, &TileGrid::<3>::empty()),
        Detection::NoDetection
    );
    let one = TileGrid::<3>::from_tiles(&[(2, 1)]).unwrap();
    assert_eq!(
        config.detect(&camera, &one),
        Detection::TooFewTiles { detected: 1 }
    );
    let all = TileGrid::<3>::from_bools([[true; 3]; 3]);
    assert_eq!(config.detect(&camera, &all), Detection::AllTiles);
    // Every tile but one is not "all tiles", and is far from a line.
    let mut almost = all;
    almost.set(1, 1, false).unwrap();
    assert!(matches!(
        config.detect(&camera, &almost),
        Detection::NotALine(_)
    ));
    let two = TileGrid::<3>::from_tiles(&[(0, 0), (0, 1)]).unwrap();
    assert!(config.detect(&camera, &two).observation().is_some());
    // A larger minimum turns two tiles into too few.
    let three = DetectorConfig::try_new(3, 1e9, 1.0).unwrap();
    assert_eq!(
        three.detect(&camera, &two),
        Detection::TooFewTiles { detected: 2 }
    );
    // Too few takes precedence over all tiles (a 2 x 2 grid, minimum 5).
    let five = DetectorConfig::try_new(5, 1e9, 1.0).unwrap();
    let full2 = TileGrid::<2>::from_bools([[true; 2]; 2]);
    assert_eq!(
        five.detect(&camera, &full2),
        Detection::TooFewTiles { detected: 4 }
    );
    assert_eq!(permissive().detect(&camera, &full2), Detection::AllTiles);
}

#[test]
fn one_by_one_grid_never_gives_a_line() {
    let camera = paper_camera();
    let config = DetectorConfig::for_camera::<1>(&camera);
    assert_eq!(
        config.detect(&camera, &TileGrid::<1>::empty()),
        Detection::NoDetection
    );
    let one = TileGrid::<1>::from_bools([[true]]);
    assert_eq!(
        config.detect(&camera, &one),
        Detection::TooFewTiles { detected: 1 }
    );
}

#[test]
fn isotropic_sets_are_not_lines() {
    let camera = square_camera();
    let corners = TileGrid::<3>::from_tiles(&[(0, 0), (0, 2), (2, 0), (2, 2)]).unwrap();
    let plus = TileGrid::<3>::from_tiles(&[(0, 1), (1, 0), (1, 1), (1, 2), (2, 1)]).unwrap();
    let ring = TileGrid::<5>::from_tiles(&[
        (1, 1),
        (1, 3),
        (3, 1),
        (3, 3),
        (0, 2),
        (4, 2),
        (2, 0),
        (2, 4),
    ])
    .unwrap();
    for d in [
        permissive().detect(&camera, &corners),
        permissive().detect(&camera, &plus),
        permissive().detect(&camera, &ring),
    ] {
        match d {
            Detection::NotALine(q) => assert!((q.eigen_ratio - 1.0).abs() < 1e-4, "{q:?}"),
            other => panic!("isotropic set gave {other:?}"),
        }
    }
    // With the paper's rectangular footprint the corners are not isotropic (they spread
    // more athwartships), but they are a whole tile from any line: the default rejects them.
    let paper = paper_camera();
    let config = DetectorConfig::for_camera::<3>(&paper);
    let Detection::NotALine(q) = config.detect(&paper, &corners) else {
        panic!("corners passed as a line")
    };
    assert!((q.rms_residual_m - paper.height_m() / 3.0).abs() < 1e-5);
    assert!(q.rms_residual_m > config.max_rms_residual_m());
    let obs = line::<3>(&paper, &[(0, 0), (0, 2), (2, 0), (2, 2)]);
    assert!((obs.bearing_rad() - core::f32::consts::FRAC_PI_2).abs() < 1e-6);
}

#[test]
fn axis_aligned_cables_including_the_one_regression_cannot_fit() {
    let camera = paper_camera();
    // Straight ahead (a vertical line in the image: y-on-x regression would divide by 0).
    for col in 0..3 {
        let obs = line::<3>(&camera, &[(0, col), (1, col), (2, col)]);
        assert_eq!(obs.bearing_rad(), 0.0);
        assert_eq!(obs.quality().rms_residual_m, 0.0);
        assert_eq!(obs.quality().eigen_ratio, 0.0);
        let expected = (col as f32 - 1.0) * camera.width_m() / 3.0;
        assert!((obs.position().starboard_m - expected).abs() < 1e-6);
        assert!(obs.position().forward_m.abs() < 1e-6);
    }
    // Athwartships: pi/2, the upper end of the half-open range.
    let obs = line::<3>(&camera, &[(1, 0), (1, 1), (1, 2)]);
    assert_eq!(obs.bearing_rad(), core::f32::consts::FRAC_PI_2);
}

#[test]
fn diagonals_of_larger_grids() {
    let camera = paper_camera();
    let (h, w) = (f64::from(camera.height_m()), f64::from(camera.width_m()));
    // Main diagonal: from the top-left (forward, port) to the bottom-right (aft, starboard),
    // direction (-h, w), the same line as (h, -w).
    let expected = (-w).atan2(h);
    let o5 = line::<5>(&camera, &[(0, 0), (1, 1), (2, 2), (3, 3), (4, 4)]);
    let o7 = line::<7>(&camera, &(0..7).map(|i| (i, i)).collect::<Vec<_>>());
    for obs in [o5, o7] {
        assert!((f64::from(obs.bearing_rad()) - expected).abs() < 1e-6);
        assert!(obs.quality().rms_residual_m < 1e-6);
        assert!(obs.position().forward_m.abs() < 1e-6 && obs.position().starboard_m.abs() < 1e-6);
    }
    // Anti-diagonal of a 7 x 7: direction (h, w).
    let anti = line::<7>(&camera, &(0..7).map(|i| (i, 6 - i)).collect::<Vec<_>>());
    assert!((f64::from(anti.bearing_rad()) - w.atan2(h)).abs() < 1e-6);
}

/// Independent reference: centres from the footprint in f64, the scatter's eigenvectors by
/// nalgebra's symmetric eigen-decomposition.
fn reference<const N: usize>(camera: &Camera, grid: &TileGrid<N>) -> ((f64, f64), f64, FitQuality) {
    let (h, w) = (f64::from(camera.height_m()), f64::from(camera.width_m()));
    let n = N as f64;
    let pts: Vec<(f64, f64)> = grid
        .detected_tiles()
        .map(|(r, c)| {
            (
                h / 2.0 - (r as f64 + 0.5) * h / n,
                -w / 2.0 + (c as f64 + 0.5) * w / n,
            )
        })
        .collect();
    let k = pts.len() as f64;
    let mf = pts.iter().map(|p| p.0).sum::<f64>() / k;
    let ms = pts.iter().map(|p| p.1).sum::<f64>() / k;
    let mut s = Matrix2::zeros();
    for &(f, st) in &pts {
        let d = nalgebra::Vector2::new(f - mf, st - ms);
        s += d * d.transpose();
    }
    let eig = SymmetricEigen::new(s);
    let (i_big, i_small) = if eig.eigenvalues.x >= eig.eigenvalues.y {
        (0, 1)
    } else {
        (1, 0)
    };
    let v = eig.eigenvectors.column(i_big);
    let bearing = v.y.atan2(v.x);
    let big = eig.eigenvalues[i_big];
    let small = eig.eigenvalues[i_small].max(0.0);
    let q = FitQuality {
        tiles: pts.len(),
        rms_residual_m: (small / k).sqrt() as f32,
        eigen_ratio: (small / big) as f32,
    };
    ((mf, ms), bearing, q)
}

fn check_against_reference<const N: usize>(camera: &Camera, bools: [[bool; N]; N]) {
    let grid = TileGrid::from_bools(bools);
    let k = grid.count();
    let d = permissive().detect(camera, &grid);
    if k == 0 {
        assert_eq!(d, Detection::NoDetection);
        return;
    }
    if k == 1 {
        assert_eq!(d, Detection::TooFewTiles { detected: 1 });
        return;
    }
    if k == N * N {
        assert_eq!(d, Detection::AllTiles);
        return;
    }
    let ((mf, ms), bearing, q) = reference(camera, &grid);
    let scale = f64::from(camera.height_m().max(camera.width_m()));
    match d {
        Detection::Line(obs) => {
            assert!((f64::from(obs.position().forward_m) - mf).abs() < 1e-5 * scale);
            assert!((f64::from(obs.position().starboard_m) - ms).abs() < 1e-5 * scale);
            let b = obs.bearing_rad();
            assert!(b > -core::f32::consts::FRAC_PI_2 && b <= core::f32::consts::FRAC_PI_2);
            // The bearing of a nearly isotropic set is ill-conditioned: compare it only
            // where the eigenvalue gap leaves it well defined.
            if q.eigen_ratio < 0.9 {
                assert!(
                    line_angle_error_rad(f64::from(b), bearing) < 1e-4,
                    "{b} vs {bearing}"
                );
            }
            let fq = obs.quality();
            assert_eq!(fq.tiles, q.tiles);
            assert!((fq.rms_residual_m - q.rms_residual_m).abs() < 2e-3 * scale as f32);
            assert!((fq.eigen_ratio - q.eigen_ratio).abs() < 1e-3);
        }
        Detection::NotALine(fq) => {
            // Only isotropic sets fail the permissive configuration.
            assert!(q.eigen_ratio > 0.999, "{fq:?} vs {q:?}");
        }
        other => panic!("{other:?} for {k} tiles"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(miri) { 1 } else { 500 }))]

    #[test]
    fn fit_matches_f64_eigen_reference(
        camera in camera_strategy(),
        b3 in any::<[[bool; 3]; 3]>(),
        b5 in any::<[[bool; 5]; 5]>(),
        b7 in any::<[[bool; 7]; 7]>(),
    ) {
        check_against_reference::<3>(&camera, b3);
        check_against_reference::<5>(&camera, b5);
        check_against_reference::<7>(&camera, b7);
    }

    #[test]
    fn order_of_detections_changes_nothing(
        camera in camera_strategy(),
        tiles in proptest::collection::vec((0usize..5, 0usize..5), 0..30),
        seed in any::<u64>(),
    ) {
        let mut shuffled = tiles.clone();
        // Fisher-Yates with a small LCG, so the permutation is arbitrary but reproducible.
        let mut x = seed | 1;
        for i in (1..shuffled.len()).rev() {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let j = (x >> 33) as usize % (i + 1);
            shuffled.swap(i, j);
        }
        // Built tile by tile in reverse order, as a third route to the same grid.
        let mut by_set = TileGrid::<5>::empty();
        for &(r, c) in tiles.iter().rev() {
            by_set.set(r, c, true).unwrap();
        }
        let a = TileGrid::<5>::from_tiles(&tiles).unwrap();
        let b = TileGrid::<5>::from_tiles(&shuffled).unwrap();
        let config = DetectorConfig::for_camera::<5>(&camera);
        let da = config.detect(&camera, &a);
        // Bit for bit: compare the f32 bit patterns, not just with ==.
        for other in [config.detect(&camera, &b), config.detect(&camera, &by_set)] {
            prop_assert_eq!(format!("{:?}", da), format!("{:?}", other));
            if let (Detection::Line(x), Detection::Line(y)) = (da, other) {
                prop_assert_eq!(x.bearing_rad().to_bits(), y.bearing_rad().to_bits());
                prop_assert_eq!(x.position().forward_m.to_bits(), y.position().forward_m.to_bits());
                prop_assert_eq!(x.position().starboard_m.to_bits(), y.position().starboard_m.to_bits());
            }
        }
    }

    /// Mirroring the image left-right negates starboard and the bearing; top-bottom negates
    /// forward and the bearing.
    #[test]
    fn mirror_symmetry(camera in camera_strategy(), b in any::<[[bool; 5]; 5]>()) {
        let grid = TileGrid::from_bools(b);
        let mut lr = [[false; 5]; 5];
        let mut tb = [[false; 5]; 5];
        for (r, c) in grid.detected_tiles() {
            lr[r][4 - c] = true;
            tb[4 - r][c] = true;
        }
        let config = permissive();
        let d = config.detect(&camera, &grid);
        let scale = camera.height_m().max(camera.width_m());
        for (m, flip_f, flip_s) in [(lr, 1.0, -1.0), (tb, -1.0, 1.0)] {
            let dm = config.detect(&camera, &TileGrid::from_bools(m));
            match (d, dm) {
                (Detection::Line(o), Detection::Line(om)) => {
                    prop_assert!((om.position().forward_m - flip_f * o.position().forward_m).abs() < 1e-5 * scale);
                    prop_assert!((om.position().starboard_m - flip_s * o.position().starboard_m).abs() < 1e-5 * scale);
                    if o.quality().eigen_ratio < 0.9 {
                        prop_assert!(line_angle_error_rad(f64::from(om.bearing_rad()), -f64::from(o.bearing_rad())) < 1e-4);
                    }
                    prop_assert!((om.quality().rms_residual_m - o.quality().rms_residual_m).abs() < 1e-3 * scale);
                }
                (Detection::NotALine(_), Detection::NotALine(_)) => {}
                (a, b) => prop_assert_eq!(a, b),
            }
        }
    }

    /// The default thresholds: a line exactly when residual and ratio are within them.
    #[test]
    fn thresholds_decide_line_or_not(
        camera in camera_strategy(),
        b in any::<[[bool; 3]; 3]>(),
        max_rms in f32_in(0.0, 2.0),
        max_ratio in f32_in(0.0, 1.0),
    ) {
        let grid = TileGrid::from_bools(b);
        let strict = DetectorConfig::try_new(2, max_rms, max_ratio).unwrap();
        match (permissive().detect(&camera, &grid), strict.detect(&camera, &grid)) {
            (Detection::Line(o), Detection::Line(s)) => {
                prop_assert_eq!(o, s);
                prop_assert!(o.quality().rms_residual_m <= max_rms && o.quality().eigen_ratio <= max_ratio);
            }
            (Detection::Line(o), Detection::NotALine(q)) => {
                prop_assert_eq!(o.quality(), q);
                prop_assert!(q.rms_residual_m > max_rms || q.eigen_ratio > max_ratio);
            }
            (a, b) => prop_assert_eq!(a, b),
        }
    }
}

/// Every one of the 512 subsets of a 3 x 3 grid, as a grid.
fn subset(mask: usize) -> TileGrid<3> {
    let mut b = [[false; 3]; 3];
    for (i, row) in b.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = mask & (1 << (3 * i + j)) != 0;
        }
    }
    TileGrid::from_bools(b)
}

#[test]
#[cfg_attr(miri, ignore)] // 1024 fits: over 3 ms natively under Miri
fn without_line_checks_every_set_of_two_tiles_is_a_line() {
    // The paper's rule: at least two tiles give a bearing. With the line checks the lines
    // are a strict subset (all nine, the isotropic and the scattered sets are refused), and
    // a set that is a line either way gives the same observation.
    for camera in [paper_camera(), square_camera()] {
        let checked = DetectorConfig::for_camera::<3>(&camera);
        assert!(checked.line_checks());
        let paper = checked.with_line_checks(false);
        assert!(!paper.line_checks());
        let mut refused_by_checks = 0;
        for mask in 0..512usize {
            let grid = subset(mask);
            let (with, without) = (checked.detect(&camera, &grid), paper.detect(&camera, &grid));
            match mask.count_ones() {
                0 => assert_eq!(without, Detection::NoDetection),
                1 => assert!(matches!(without, Detection::TooFewTiles { detected: 1 })),
                _ => {
                    let obs = without.observation().copied();
                    assert!(obs.is_some(), "mask {mask:09b}: {without:?}");
                    match with {
                        Detection::Line(o) => assert_eq!(Some(o), obs),
                        Detection::AllTiles | Detection::NotALine(_) => refused_by_checks += 1,
                        d => panic!("mask {mask:09b}: {d:?}"),
                    }
                }
            }
        }
        // All nine at least, and the scattered corner sets.
        assert!(refused_by_checks > 1, "{refused_by_checks}");
    }
}
