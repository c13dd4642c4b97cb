//! Sweep (not a check): prints the worst bearing error per detected-tile count. Run with
//! `cargo test -p detect-tiles --test measure_quantisation -- --ignored --nocapture`.
mod common;
use cable_detect_tiles::{Camera, Detection, DetectorConfig};
use common::*;

fn sweep<const N: usize>(name: &str, camera: &Camera) {
    let config = DetectorConfig::for_camera::<N>(camera);
    let h = f64::from(camera.height_m());
    let w = f64::from(camera.width_m());
    let reach = 0.5 * (h * h + w * w).sqrt();
    let mut worst = vec![0.0_f64; 2 * N + 1];
    let mut lines = vec![0usize; 2 * N + 1];
    let mut max_rms = 0.0_f32;
    let mut max_ratio = 0.0_f32;
    let mut other = 0;
    let steps_a = 3600;
    let steps_o = 400;
    for ia in 0..steps_a {
        let alpha = core::f64::consts::PI * (ia as f64 + 0.37) / steps_a as f64;
        for io in 0..steps_o {
            let off = reach * (2.0 * (io as f64 + 0.5) / steps_o as f64 - 1.0);
            let (f0, s0) = (-alpha.sin() * off, alpha.cos() * off);
            let grid = crossed_grid::<N>(camera, alpha, f0, s0);
            match config.detect(camera, &grid) {
                Detection::Line(obs) => {
                    let k = obs.quality().tiles;
                    let e = line_angle_error_rad(f64::from(obs.bearing_rad()), alpha);
                    worst[k] = worst[k].max(e);
                    lines[k] += 1;
                    max_rms = max_rms.max(obs.quality().rms_residual_m);
                    max_ratio = max_ratio.max(obs.quality().eigen_ratio);
                }
                Detection::NoDetection | Detection::TooFewTiles { .. } => {}
                d => {
                    other += 1;
                    if other < 5 {
                        println!("{name}: unexpected {d:?} alpha {alpha} off {off}");
                    }
                }
            }
        }
    }
    let (th, tw) = camera.tile_size_m::<N>();
    println!(
        "{name} N={N} tile {th:.3} fore x {tw:.3} athwart; atan(h/w)={:.2} atan(w/h)={:.2} deg; max rms {max_rms:.3} (bound {:.3}) max ratio {max_ratio:.3}; non-lines {other}",
        (th / tw).atan().to_degrees(),
        (tw / th).atan().to_degrees(),
        config.max_rms_residual_m()
    );
    for k in 2..=2 * N - 1 {
        println!(
            "  k={k:2}: {:6} lines, worst {:6.2} deg",
            lines[k],
            worst[k].to_degrees()
        );
    }
}

#[test]
#[ignore = "measurement sweep, prints a table"]
fn measure() {
    sweep::<2>("square", &square_camera());
    sweep::<3>("square", &square_camera());
    sweep::<3>("paper", &paper_camera());
    sweep::<5>("paper", &paper_camera());
    sweep::<7>("paper", &paper_camera());
    sweep::<7>("square", &square_camera());
}
