//! Calls every C entry point. Those a firmware calls at run time (`ct_tracker_step`, the
//! reads, `ct_tracker_start_follow_up`, `ct_status_name`, the size queries) carry
//! `#[no_panic]` with the `no-panic` feature, so that a release build links them and fails
//! if the compiler cannot prove them panic-free. The set-up calls (`ct_tracker_new`, the
//! settings presets) do not: the proof does not go through for them (the library's
//! constructors carry no proof either); they are panic-free by construction only.
//!
//! ```text
//! CARGO_PROFILE_RELEASE_LTO=fat CARGO_PROFILE_RELEASE_CODEGEN_UNITS=1 \
//!     cargo test --release -p cable-tracking-ffi --features no-panic --test no_panic
//! ```

use std::hint::black_box;
use std::ptr;

use cable_tracking_ffi::*;

#[test]
fn every_entry_point_links_without_panics() {
    let camera = ct_camera {
        hfov_rad: 60f32.to_radians(),
        vfov_rad: 46f32.to_radians(),
        altitude_m: 2.0,
        mount_forward_m: 0.0,
        mount_starboard_m: 0.0,
    };
    let mut settings = ct_settings::default();
    let n = black_box(20);
    let route: Vec<ct_point> = (0..n)
        .map(|i| ct_point {
            north_m: 1.2 * i as f64,
            east_m: 0.0,
        })
        .collect();
    let size = ct_tracker_storage_size(n, black_box(16));
    assert_eq!(ct_tracker_storage_align(), CT_TRACKER_ALIGN);
    let mut storage = vec![0u64; size / 8 + 1];
    let mut tracker = ptr::null_mut();
    let line = ct_frame {
        pose_at_image: ct_pose::default(),
        tiles: [[0, 1, 0], [0, 1, 0], [0, 1, 0]],
        ..ct_frame::default()
    };
    let mut command = ct_command::default();
    let mut report = ct_report::default();
    let mut nodes = vec![ct_route_node::default(); n];
    let (mut len, mut mode) = (0, 0);
    // SAFETY: every pointer is valid for its type and every length is its array's.
    unsafe {
        assert_eq!(ct_settings_paper_method(&camera, &mut settings), CT_OK);
        assert_eq!(ct_settings_paper_trial(&camera, &mut settings), CT_OK);
        let status = ct_tracker_new(
            storage.as_mut_ptr().cast(),
            storage.len() * 8,
            &settings,
            route.as_ptr(),
            n,
            16,
            &mut tracker,
        );
        assert_eq!(status, CT_OK);
        for (i, north) in [10.0, 12.0, 12.9, 13.8, 30.0].into_iter().enumerate() {
            let pose = ct_pose {
                north_m: black_box(north),
                east_m: 0.0,
                heading_rad: 0.0,
            };
            let frame = ct_frame {
                pose_at_image: pose,
                ..line
            };
            let seen = black_box(i % 4 != 0);
            let frame_ptr = if seen {
                &frame as *const _
            } else {
                ptr::null()
            };
            let status = if i % 2 == 0 {
                ct_tracker_step(tracker, 10.0 * i as f64, &pose, frame_ptr, &mut command)
            } else {
                let input = ct_step_input {
                    time_s: 10.0 * i as f64,
                    pose,
                    nav_reset: black_box(1),
                };
                ct_tracker_step_input(tracker, &input, frame_ptr, &mut command)
            };
            assert_eq!(status, CT_OK);
        }
        assert_eq!(ct_tracker_mode(tracker, &mut mode), CT_OK);
        assert_eq!(mode, CT_MODE_DONE);
        assert_eq!(ct_tracker_last_report(tracker, &mut report), CT_OK);
        assert_eq!(ct_tracker_route_len(tracker, &mut len), CT_OK);
        assert_eq!(
            ct_tracker_route(tracker, nodes.as_mut_ptr(), n, &mut len),
            CT_OK
        );
        assert_eq!(ct_tracker_start_follow_up(tracker), CT_OK);
        assert!(!ct_status_name(black_box(CT_OK)).is_null());
    }
}
