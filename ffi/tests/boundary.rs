//! The C entry points against bad pointers, bad lengths and bad numbers: every refusal is
//! the documented status, and no output is written on a refusal.

use core::ffi::CStr;
use core::ptr;

use cable_tracking_ffi::*;

const NODES: usize = 20;
const OBSERVATIONS: usize = 16;

/// 8-byte aligned storage of at least `bytes` bytes.
fn buffer(bytes: usize) -> Vec<u64> {
    vec![0; bytes.div_ceil(8) + 1]
}

fn camera() -> ct_camera {
    ct_camera {
        hfov_rad: 60f32.to_radians(),
        vfov_rad: 46f32.to_radians(),
        altitude_m: 2.0,
        mount_forward_m: 0.0,
        mount_starboard_m: 0.0,
    }
}

fn settings() -> ct_settings {
    let mut s = ct_settings::default();
    // SAFETY: both pointers are valid for their types.
    assert_eq!(unsafe { ct_settings_paper_trial(&camera(), &mut s) }, CT_OK);
    s
}

fn route() -> Vec<ct_point> {
    (0..NODES)
        .map(|i| ct_point {
            north_m: 1.2 * i as f64,
            east_m: 7.5,
        })
        .collect()
}

/// A tracker in `storage` (which must outlive it).
fn tracker(storage: &mut [u64]) -> *mut ct_tracker {
    let mut out = ptr::null_mut();
    // SAFETY: valid pointers and lengths.
    let status = unsafe {
        ct_tracker_new(
            storage.as_mut_ptr().cast(),
            storage.len() * 8,
            &settings(),
            route().as_ptr(),
            NODES,
            OBSERVATIONS,
            &mut out,
        )
    };
    assert_eq!(status, CT_OK, "{}", name(status));
    assert!(!out.is_null());
    out
}

fn name(status: ct_status) -> String {
    // SAFETY: ct_status_name returns a static NUL-terminated string.
    unsafe { CStr::from_ptr(ct_status_name(status)) }
        .to_str()
        .unwrap()
        .to_owned()
}

fn pose(north_m: f64, east_m: f64) -> ct_pose {
    ct_pose {
        north_m,
        east_m,
        heading_rad: 0.0,
    }
}

/// A command no step writes: the output must still hold it after a refusal.
const SENTINEL: ct_command = ct_command {
    mode: 0xdead,
    heading_rad: 123.0,
    segment_start: ct_point {
        north_m: 1.0,
        east_m: 2.0,
    },
    target: ct_point {
        north_m: 3.0,
        east_m: 4.0,
    },
    cross_track_m: 5.0,
    speed: 0xbeef,
};

#[test]
fn storage_size_matches_the_header_constants() {
    let size = ct_tracker_storage_size(NODES, OBSERVATIONS);
    assert_eq!(
        size,
        CT_TRACKER_HEADER_SIZE
            + NODES * CT_TRACKER_NODE_SIZE
            + OBSERVATIONS * CT_TRACKER_OBSERVATION_SIZE
    );
    assert_eq!(
        ct_tracker_storage_size(CT_TRACKER_FIXED_NODES, CT_TRACKER_FIXED_OBSERVATIONS),
        CT_TRACKER_FIXED_STORAGE_SIZE
    );
    assert_eq!(ct_tracker_storage_align(), CT_TRACKER_ALIGN);
    assert_eq!(ct_tracker_storage_size(0, 10), 0);
    assert_eq!(ct_tracker_storage_size(1, 10), 0);
    assert_eq!(ct_tracker_storage_size(usize::MAX, 0), 0);
    assert_eq!(ct_tracker_storage_size(2, usize::MAX), 0);
    assert_eq!(
        ct_tracker_storage_size(usize::MAX / CT_TRACKER_NODE_SIZE, 0),
        0
    );
}

#[test]
fn every_status_has_a_name_and_unknown_ones_say_so() {
    let codes = [
        CT_OK,
        CT_NULL_POINTER,
        CT_MISALIGNED,
        CT_STORAGE_TOO_SMALL,
        CT_BAD_LENGTH,
        CT_NON_FINITE,
        CT_TIME_REVERSED,
        CT_NOT_DONE,
        CT_NO_REPORT,
        CT_BAD_ROUTE,
        CT_INTERNAL,
        CT_INVALID_SETTINGS,
        CT_OVERLAP,
        CT_NAV_COVARIANCE_NON_FINITE,
        CT_NAV_COVARIANCE_ASYMMETRIC,
        CT_NAV_COVARIANCE_NOT_PSD,
    ];
    let fields = CT_INVALID_WAYPOINT_DISTANCE..=CT_INVALID_DETECTOR_RATIO;
    let mut names = Vec::new();
    for code in codes.into_iter().chain(fields) {
        let n = name(code);
        assert!(n.starts_with("CT_"), "{code}: {n}");
        names.push(n);
    }
    names.sort();
    names.dedup();
    assert_eq!(names.len(), 16 + 33);
    for unknown in [16, 99, 133, 1000, u32::MAX] {
        assert_eq!(name(unknown), "unknown status");
    }
}

#[test]
fn presets_refuse_null_misaligned_and_bad_cameras_without_writing() {
    let marker = ct_settings {
        waypoint_distance_m: -42.0,
        ..ct_settings::default()
    };
    let mut out = marker;
    // SAFETY: for every call below, the pointers are null, misaligned or valid; the
    // function must check them before use.
    unsafe {
        assert_eq!(
            ct_settings_paper_trial(ptr::null(), &mut out),
            CT_NULL_POINTER
        );
        assert_eq!(
            ct_settings_paper_method(&camera(), ptr::null_mut()),
            CT_NULL_POINTER
        );
        let mut bytes = [0u64; 2];
        let misaligned = bytes.as_mut_ptr().cast::<u8>().add(1).cast::<ct_camera>();
        assert_eq!(ct_settings_paper_trial(misaligned, &mut out), CT_MISALIGNED);
        let mut storage = vec![0u64; size_of::<ct_settings>() / 8 + 1];
        let misaligned_out = storage
            .as_mut_ptr()
            .cast::<u8>()
            .add(4)
            .cast::<ct_settings>();
        assert_eq!(
            ct_settings_paper_trial(&camera(), misaligned_out),
            CT_MISALIGNED
        );
        assert!(storage.iter().all(|&w| w == 0));
        for (camera, status) in [
            (
                ct_camera {
                    altitude_m: f32::NAN,
                    ..camera()
                },
                CT_INVALID_CAMERA_ALTITUDE,
            ),
            (
                ct_camera {
                    altitude_m: -1.0,
                    ..camera()
                },
                CT_INVALID_CAMERA_ALTITUDE,
            ),
            (
                ct_camera {
                    hfov_rad: 4.0,
                    ..camera()
                },
                CT_INVALID_CAMERA_FOV,
            ),
            (
                ct_camera {
                    mount_forward_m: f32::INFINITY,
                    ..camera()
                },
                CT_INVALID_CAMERA_MOUNT,
            ),
        ] {
            assert_eq!(ct_settings_paper_trial(&camera, &mut out), status);
        }
    }
    assert_eq!(out, marker);
    let paper = {
        let mut s = ct_settings::default();
        // SAFETY: valid pointers.
        let status = unsafe { ct_settings_paper_method(&camera(), &mut s) };
        assert_eq!(status, CT_OK);
        s
    };
    assert_eq!((paper.improvements, paper.ilos_gain_mps), (0, 0.0));
    assert_eq!(paper.improvement_set, 0);
    assert_eq!(settings().improvements, 1);
    let every = [
        CT_IMPROVEMENT_ZIGZAG_AT_ONCE,
        CT_IMPROVEMENT_BEARING_FUSION,
        CT_IMPROVEMENT_LOCAL_SEARCH,
        CT_IMPROVEMENT_MISS_BUDGET,
        CT_IMPROVEMENT_INTEGRAL_LOS,
        CT_IMPROVEMENT_ACQUISITION_SWEEP,
        CT_IMPROVEMENT_ROUTE_ANCHOR,
        CT_IMPROVEMENT_ROBUST_KERNEL,
        CT_IMPROVEMENT_LINE_CHECKS,
        CT_IMPROVEMENT_KEPT_EVIDENCE,
        CT_IMPROVEMENT_RUN_SPAN,
        CT_IMPROVEMENT_CONFIRMED_SPAN,
        CT_IMPROVEMENT_FREE_HEADING,
        CT_IMPROVEMENT_LATERAL_RUNS,
    ];
    assert_eq!(
        settings().improvement_set,
        every.iter().fold(0, |all, bit| all | bit)
    );
    // The bits are the library's, in its order.
    for (bit, i) in every.into_iter().zip(cable_search::Improvement::ALL) {
        assert_eq!(
            cable_search::ImprovementSet::NONE.with(i).bits(),
            bit,
            "{}",
            i.name()
        );
    }
}

#[test]
fn an_improvement_set_builds_and_an_unknown_bit_is_refused() {
    let mut s = settings();
    s.improvement_set = CT_IMPROVEMENT_BEARING_FUSION | CT_IMPROVEMENT_LINE_CHECKS;
    assert_eq!(build(&s), CT_OK);
    s.improvement_set = 1 << 15;
    assert_eq!(build(&s), CT_INVALID_SETTINGS);
    // The curvature prior's bit: its bend storage is not in the C ABI's tracker.
    s.improvement_set = cable_search::ImprovementSet::NONE
        .with(cable_search::Improvement::Curvature)
        .bits();
    assert_eq!(build(&s), CT_INVALID_SETTINGS);
    // Without improvements the set is not read.
    s.improvements = 0;
    assert_eq!(build(&s), CT_OK);
}

/// Builds with `settings`, expecting `status`; `out` must stay null on a refusal.
fn build(settings: &ct_settings) -> ct_status {
    let mut storage = buffer(ct_tracker_storage_size(NODES, OBSERVATIONS));
    let mut out = ptr::null_mut();
    // SAFETY: valid pointers and lengths.
    let status = unsafe {
        ct_tracker_new(
            storage.as_mut_ptr().cast(),
            storage.len() * 8,
            settings,
            route().as_ptr(),
            NODES,
            OBSERVATIONS,
            &mut out,
        )
    };
    assert_eq!(status == CT_OK, !out.is_null());
    status
}

#[test]
fn every_bad_setting_is_named() {
    type Edit = fn(&mut ct_settings);
    let cases: [(Edit, ct_status); 33] = [
        (
            |s| s.waypoint_distance_m = 0.0,
            CT_INVALID_WAYPOINT_DISTANCE,
        ),
        (|s| s.los_lookahead_m = f64::NAN, CT_INVALID_LOS_LOOKAHEAD),
        (|s| s.ilos_gain_mps = -1.0, CT_INVALID_ILOS_GAIN),
        (|s| s.beta_min_rad = 0.0, CT_INVALID_BETA_MIN),
        (|s| s.beta_max_rad = 2.0, CT_INVALID_BETA_MAX),
        (
            |s| s.return_threshold_m = f64::NAN,
            CT_INVALID_RETURN_THRESHOLD,
        ),
        (|s| s.tangent_baseline_m = 0.0, CT_INVALID_TANGENT_BASELINE),
        (
            |s| s.route_bearing_sigma_rad = f64::NAN,
            CT_INVALID_ROUTE_BEARING_SIGMA,
        ),
        (|s| s.local_search_m = -1.0, CT_INVALID_LOCAL_SEARCH),
        (|s| s.follow_miss_frames = 0, CT_INVALID_FOLLOW_MISS_FRAMES),
        (
            |s| s.acquisition_beta_rad = 3.0,
            CT_INVALID_ACQUISITION_ANGLE,
        ),
        (|s| s.envelope_step_m = 0.0, CT_INVALID_ENVELOPE_STEP),
        (
            |s| s.observation_sigma_m = 0.0,
            CT_INVALID_OBSERVATION_SIGMA,
        ),
        (|s| s.d_obs_m = f64::INFINITY, CT_INVALID_D_OBS),
        (|s| s.n_obs = 1, CT_INVALID_N_OBS),
        (|s| s.kernel = 7, CT_INVALID_KERNEL),
        (|s| s.kernel_scale = -1.0, CT_INVALID_KERNEL),
        (|s| s.max_iterations = 0, CT_INVALID_MAX_ITERATIONS),
        (
            |s| {
                s.has_anchor_sigma = 1;
                s.anchor_sigma_m = f64::NAN;
            },
            CT_INVALID_ANCHOR_SIGMA,
        ),
        (|s| s.anchor_correlation = 2, CT_INVALID_ANCHOR_CORRELATION),
        (|s| s.along_sigma_m = 0.0, CT_INVALID_ALONG_SIGMA),
        (|s| s.sigma_min_m = 20.0, CT_INVALID_SIGMA_MIN),
        (|s| s.sigma_max_m = f64::NAN, CT_INVALID_SIGMA_MAX),
        (
            |s| s.cable_wet_weight_n_per_m = 0.0,
            CT_INVALID_CABLE_WET_WEIGHT,
        ),
        (|s| s.cable_mu_normal = f64::NAN, CT_INVALID_CABLE_MU_NORMAL),
        (|s| s.cable_mu_axial = -0.1, CT_INVALID_CABLE_MU_AXIAL),
        (
            |s| s.cable_lay_tension_n = 1e9,
            CT_INVALID_CABLE_LAY_TENSION,
        ),
        (|s| s.cable_mbl_n = f64::NAN, CT_INVALID_CABLE_MBL),
        (|s| s.camera.vfov_rad = 0.0, CT_INVALID_CAMERA_FOV),
        (|s| s.camera.altitude_m = 0.0, CT_INVALID_CAMERA_ALTITUDE),
        (|s| s.detector_min_tiles = 1, CT_INVALID_DETECTOR_MIN_TILES),
        (
            |s| s.detector_max_rms_residual_m = -1.0,
            CT_INVALID_DETECTOR_RESIDUAL,
        ),
        (
            |s| s.detector_max_eigen_ratio = f32::NAN,
            CT_INVALID_DETECTOR_RATIO,
        ),
    ];
    for (edit, status) in cases {
        let mut s = settings();
        edit(&mut s);
        assert_eq!(build(&s), status, "expected {}", name(status));
    }
    assert_eq!(build(&settings()), CT_OK);
}

#[test]
fn construction_refuses_bad_pointers_and_lengths_without_writing() {
    let size = ct_tracker_storage_size(NODES, OBSERVATIONS);
    let mut storage = buffer(size);
    let base = storage.as_mut_ptr().cast::<u8>();
    let settings = settings();
    let good = route();
    let mut nan = route();
    nan[3].east_m = f64::NAN;
    let same = vec![ct_point::default(); NODES];
    let mut back = route();
    back.swap(4, 5);
    let mut out = ptr::null_mut();
    let new = |storage: *mut u8,
               bytes: usize,
               settings: *const ct_settings,
               route: *const ct_point,
               n: usize,
               m: usize,
               out: *mut *mut ct_tracker| {
        // SAFETY: the pointers are null, misaligned, inside the storage or valid; the
        // function must check them before use.
        unsafe { ct_tracker_new(storage.cast(), bytes, settings, route, n, m, out) }
    };
    let r = good.as_ptr();
    let cases = [
        (
            new(ptr::null_mut(), size, &settings, r, NODES, 16, &mut out),
            CT_NULL_POINTER,
        ),
        (
            new(base, size, ptr::null(), r, NODES, 16, &mut out),
            CT_NULL_POINTER,
        ),
        (
            new(base, size, &settings, ptr::null(), NODES, 16, &mut out),
            CT_NULL_POINTER,
        ),
        (
            new(base, size, &settings, r, NODES, 16, ptr::null_mut()),
            CT_NULL_POINTER,
        ),
        (
            new(
                base.wrapping_add(1),
                size,
                &settings,
                r,
                NODES,
                16,
                &mut out,
            ),
            CT_MISALIGNED,
        ),
        (
            new(
                base,
                size,
                &settings,
                r.cast::<u8>().wrapping_add(1).cast(),
                NODES,
                16,
                &mut out,
            ),
            CT_MISALIGNED,
        ),
        (
            new(base, size - 1, &settings, r, NODES, 16, &mut out),
            CT_STORAGE_TOO_SMALL,
        ),
        (
            new(base, size, &settings, r, NODES, 17, &mut out),
            CT_STORAGE_TOO_SMALL,
        ),
        (
            new(base, size, &settings, r, 1, 16, &mut out),
            CT_BAD_LENGTH,
        ),
        (
            new(base, size, &settings, r, 0, 16, &mut out),
            CT_BAD_LENGTH,
        ),
        (
            new(base, usize::MAX, &settings, r, usize::MAX, 16, &mut out),
            CT_BAD_LENGTH,
        ),
        (
            // The route inside the storage.
            new(base, size, &settings, base.cast(), 2, 16, &mut out),
            CT_OVERLAP,
        ),
        (
            // `out` inside the storage, aligned.
            new(
                base,
                size,
                &settings,
                r,
                NODES,
                16,
                base.wrapping_add(64).cast(),
            ),
            CT_OVERLAP,
        ),
        (
            new(base, size, &settings, nan.as_ptr(), NODES, 16, &mut out),
            CT_NON_FINITE,
        ),
        (
            new(base, size, &settings, same.as_ptr(), NODES, 16, &mut out),
            CT_BAD_ROUTE,
        ),
        (
            new(base, size, &settings, back.as_ptr(), NODES, 16, &mut out),
            CT_BAD_ROUTE,
        ),
    ];
    for (i, (got, want)) in cases.into_iter().enumerate() {
        assert_eq!(got, want, "case {i}: {} for {}", name(got), name(want));
    }
    assert!(out.is_null());
}

#[test]
fn a_refused_step_changes_nothing() {
    let mut storage = buffer(ct_tracker_storage_size(NODES, OBSERVATIONS));
    let t = tracker(&mut storage);
    let mut command = SENTINEL;
    let mut report = ct_report::default();
    // SAFETY: for every call below, the pointers are null, misaligned, inside the storage
    // or valid; the functions must check them before use.
    unsafe {
        assert_eq!(ct_tracker_last_report(t, &mut report), CT_NO_REPORT);
        assert_eq!(ct_tracker_start_follow_up(t), CT_NOT_DONE);
        assert_eq!(
            ct_tracker_step(t, 1.0, &pose(0.0, 7.5), ptr::null(), &mut command),
            CT_OK
        );
        let first = command;
        assert_eq!(first.mode, CT_MODE_SEARCH);
        assert!(first.heading_rad.is_finite());
        assert_eq!(ct_tracker_last_report(t, &mut report), CT_OK);
        let last = report;
        let frame = ct_frame {
            pose_at_image: pose(0.0, 7.5),
            tiles: [[0, 1, 0], [0, 1, 0], [0, 1, 0]],
            ..ct_frame::default()
        };
        let bad_frame = ct_frame {
            pose_at_image: pose(f64::NAN, 7.5),
            ..frame
        };
        let misaligned_tracker = t.cast::<u8>().add(4).cast::<ct_tracker>();
        let mut out_bytes = [0u64; 8];
        let misaligned_out = out_bytes
            .as_mut_ptr()
            .cast::<u8>()
            .add(1)
            .cast::<ct_command>();
        let inside = t.cast::<u8>().add(8).cast::<ct_command>();
        let cases = [
            (
                ptr::null_mut(),
                2.0,
                pose(0.0, 7.5),
                None,
                true,
                CT_NULL_POINTER,
            ),
            (
                misaligned_tracker,
                2.0,
                pose(0.0, 7.5),
                None,
                true,
                CT_MISALIGNED,
            ),
            (t, f64::NAN, pose(0.0, 7.5), None, true, CT_NON_FINITE),
            (t, f64::INFINITY, pose(0.0, 7.5), None, true, CT_NON_FINITE),
            (t, 2.0, pose(f64::NAN, 7.5), None, true, CT_NON_FINITE),
            (
                t,
                2.0,
                pose(0.0, f64::NEG_INFINITY),
                None,
                true,
                CT_NON_FINITE,
            ),
            (t, 2.0, pose(1e300, 0.0), None, true, CT_NON_FINITE),
            (t, 2.0, pose(0.0, 7.5), Some(bad_frame), true, CT_NON_FINITE),
            (t, 0.5, pose(0.0, 7.5), Some(frame), true, CT_TIME_REVERSED),
            (t, 2.0, pose(0.0, 7.5), Some(frame), false, CT_NULL_POINTER),
        ];
        for (i, (tracker, time, p, frame, with_out, want)) in cases.into_iter().enumerate() {
            let frame_ptr = frame.as_ref().map_or(ptr::null(), |f| f as *const ct_frame);
            let out = if with_out {
                &mut command as *mut ct_command
            } else {
                ptr::null_mut()
            };
            let got = ct_tracker_step(tracker, time, &p, frame_ptr, out);
            assert_eq!(got, want, "case {i}: {}", name(got));
            assert_eq!(command, first, "case {i} wrote its output");
        }
        assert_eq!(
            ct_tracker_step(t, 2.0, ptr::null(), ptr::null(), &mut command),
            CT_NULL_POINTER
        );
        assert_eq!(
            ct_tracker_step(t, 2.0, &pose(0.0, 7.5), ptr::null(), misaligned_out),
            CT_MISALIGNED
        );
        assert!(out_bytes.iter().all(|&w| w == 0));
        assert_eq!(
            ct_tracker_step(t, 2.0, &pose(0.0, 7.5), ptr::null(), inside),
            CT_OVERLAP
        );
        // Nothing changed: the last report is the first step's, and the tracker still steps
        // at the refused times.
        assert_eq!(ct_tracker_last_report(t, &mut report), CT_OK);
        assert_eq!(report, last);
        assert_eq!(
            ct_tracker_step(t, 1.0, &pose(0.0, 7.5), &frame, &mut command),
            CT_OK
        );
    }
}

#[test]
fn reads_refuse_short_arrays_and_bad_pointers_without_writing() {
    let mut storage = buffer(ct_tracker_storage_size(NODES, OBSERVATIONS));
    let t = tracker(&mut storage);
    let marker = ct_route_node {
        along_m: -1.0,
        ..ct_route_node::default()
    };
    let mut nodes = vec![marker; NODES + 1];
    let mut len = 12345usize;
    let mut mode = 77u32;
    // SAFETY: for every call below, the pointers are null, inside the storage or valid, and
    // the capacities are the arrays' lengths or shorter.
    unsafe {
        assert_eq!(
            ct_tracker_route(t, nodes.as_mut_ptr(), NODES - 1, &mut len),
            CT_BAD_LENGTH
        );
        assert_eq!(
            ct_tracker_route(t, ptr::null_mut(), NODES, &mut len),
            CT_NULL_POINTER
        );
        assert_eq!(
            ct_tracker_route(t, nodes.as_mut_ptr(), NODES, ptr::null_mut()),
            CT_NULL_POINTER
        );
        assert_eq!(
            ct_tracker_route(ptr::null(), nodes.as_mut_ptr(), NODES, &mut len),
            CT_NULL_POINTER
        );
        let inside = t
            .cast::<u8>()
            .add(CT_TRACKER_HEADER_SIZE)
            .cast::<ct_route_node>();
        assert_eq!(ct_tracker_route(t, inside, NODES, &mut len), CT_OVERLAP);
        assert!(nodes.iter().all(|n| *n == marker));
        assert_eq!(len, 12345);
        assert_eq!(ct_tracker_route_len(t, ptr::null_mut()), CT_NULL_POINTER);
        assert_eq!(ct_tracker_mode(ptr::null(), &mut mode), CT_NULL_POINTER);
        assert_eq!(ct_tracker_mode(t, ptr::null_mut()), CT_NULL_POINTER);
        assert_eq!(mode, 77);

        assert_eq!(ct_tracker_route_len(t, &mut len), CT_OK);
        assert_eq!(len, NODES);
        assert_eq!(
            ct_tracker_route(t, nodes.as_mut_ptr(), NODES + 1, &mut len),
            CT_OK
        );
        assert_eq!(len, NODES);
        assert_eq!(nodes[NODES], marker, "written beyond the route");
        for (i, node) in nodes.iter().take(NODES).enumerate() {
            assert!((node.prior.north_m - 1.2 * i as f64).abs() < 1e-9);
            assert!((node.prior.east_m - 7.5).abs() < 1e-9);
            assert!(node.sigma_m > 0.0);
        }
        assert_eq!(ct_tracker_mode(t, &mut mode), CT_OK);
        assert_eq!(mode, CT_MODE_SEARCH);
    }
}

/// A small deterministic generator (xorshift64*), so that the fuzz loop is reproducible.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    /// A number that is often NaN, infinite, huge or negative.
    fn number(&mut self, scale: f64) -> f64 {
        match self.next() % 10 {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => f64::from_bits(self.next()),
            _ => (self.next() as f64 / u64::MAX as f64 - 0.5) * scale,
        }
    }
}

#[test]
fn random_steps_return_a_known_status_and_write_only_on_success() {
    let mut storage = buffer(ct_tracker_storage_size(NODES, OBSERVATIONS));
    let t = tracker(&mut storage);
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut time = 0.0;
    let (mut ok, mut refused) = (0, 0);
    // Miri (the aliasing and alignment checks of the pointer handling) is far slower.
    let rounds = if cfg!(miri) { 200 } else { 20_000 };
    for _ in 0..rounds {
        let good = rng.next().is_multiple_of(2);
        let step_time = if good { time + 0.1 } else { rng.number(100.0) };
        let p = ct_pose {
            north_m: if good {
                rng.number(60.0).clamp(-50.0, 50.0)
            } else {
                rng.number(1e9)
            },
            east_m: rng.number(40.0),
            heading_rad: rng.number(10.0),
        };
        let tiles = rng.next();
        let frame = ct_frame {
            pose_at_image: ct_pose {
                north_m: rng.number(60.0),
                ..p
            },
            tiles: core::array::from_fn(|r| {
                core::array::from_fn(|c| ((tiles >> (3 * r + c)) & 1) as u8 * 255)
            }),
            ..ct_frame::default()
        };
        let with_frame = rng.next().is_multiple_of(3);
        let mut command = SENTINEL;
        // SAFETY: valid pointers.
        let status = unsafe {
            ct_tracker_step(
                t,
                step_time,
                &p,
                if with_frame { &frame } else { ptr::null() },
                &mut command,
            )
        };
        match status {
            CT_OK => {
                ok += 1;
                time = step_time;
                assert!(command.mode <= CT_MODE_DONE);
                assert!(command.heading_rad.abs() <= core::f64::consts::PI + 1e-12);
            }
            CT_NON_FINITE | CT_TIME_REVERSED => {
                refused += 1;
                assert_eq!(command, SENTINEL);
            }
            other => panic!("unexpected status {}", name(other)),
        }
    }
    assert!(
        ok > rounds / 20 && refused > rounds / 20,
        "{ok} accepted, {refused} refused"
    );
}

/// A line straight ahead, seen from `(north_m, 7.5)` at `image_time_s` (if any).
fn line_frame(north_m: f64, image_time_s: Option<f64>) -> ct_frame {
    ct_frame {
        pose_at_image: pose(north_m, 7.5),
        tiles: [[0, 1, 0], [0, 1, 0], [0, 1, 0]],
        has_image_time: u8::from(image_time_s.is_some()),
        image_time_s: image_time_s.unwrap_or(0.0),
        ..ct_frame::default()
    }
}

/// Steps `t` along the prior at 1 m/s from `north_m` for `steps` steps of 0.2 s from `time`,
/// a frame every fifth step; returns the commands and reports.
fn fly_steps(
    t: *mut ct_tracker,
    time: f64,
    steps: u32,
    frame_of: impl Fn(f64) -> ct_frame,
    through_input: bool,
) -> Vec<(ct_command, ct_report)> {
    (0..steps)
        .map(|k| {
            let time_s = time + 0.2 * f64::from(k);
            let p = pose(time_s, 7.5);
            let frame = frame_of(time_s);
            let frame_ptr = if k % 5 == 4 {
                &frame as *const ct_frame
            } else {
                ptr::null()
            };
            let mut command = SENTINEL;
            let mut report = ct_report::default();
            // SAFETY: valid pointers.
            unsafe {
                let status = if through_input {
                    let input = ct_step_input {
                        time_s,
                        pose: p,
                        ..ct_step_input::default()
                    };
                    ct_tracker_step_input(t, &input, frame_ptr, &mut command)
                } else {
                    ct_tracker_step(t, time_s, &p, frame_ptr, &mut command)
                };
                assert_eq!(status, CT_OK, "{}", name(status));
                assert_eq!(ct_tracker_last_report(t, &mut report), CT_OK);
            }
            (command, report)
        })
        .collect()
}

#[test]
#[cfg_attr(miri, ignore)] // hundreds of steps: slow under Miri
fn zero_initialised_new_fields_give_the_plain_step() {
    let mut a = buffer(ct_tracker_storage_size(NODES, OBSERVATIONS));
    let mut b = buffer(ct_tracker_storage_size(NODES, OBSERVATIONS));
    let (plain, input) = (tracker(&mut a), tracker(&mut b));
    // A zero-initialised frame with the pose and tiles set, through the plain step; a
    // zero-initialised step input with the time and the pose set, through the new one.
    let frame = |time_s: f64| ct_frame {
        pose_at_image: pose(time_s - 0.2, 7.5),
        tiles: [[0, 1, 0], [0, 1, 0], [0, 1, 0]],
        ..ct_frame::default()
    };
    let x = fly_steps(plain, 0.0, 100, frame, false);
    let y = fly_steps(input, 0.0, 100, frame, true);
    assert_eq!(x, y);
    assert!(x.iter().any(|(_, r)| r.filter == CT_FILTER_ACCEPTED));
    for (c, r) in &x {
        assert_eq!(c.speed, CT_SPEED_CRUISE);
        assert_eq!((r.frame_refused, r.pose_held), (CT_FRAME_USED, 0));
    }
}

#[test]
fn image_times_covariances_resets_and_speed_cross_the_boundary() {
    let mut storage = buffer(ct_tracker_storage_size(NODES, OBSERVATIONS));
    let t = tracker(&mut storage);
    fly_steps(
        t,
        0.0,
        50,
        |time_s| line_frame(time_s - 0.2, Some(time_s - 0.2)),
        false,
    );
    let mut command = SENTINEL;
    let mut report = ct_report::default();
    // SAFETY: valid pointers throughout.
    unsafe {
        // The last frame used was taken at about 9.6 s (the last step's time, 9.8 s, less
        // a step): again is a re-delivery, earlier is out of order.
        let last_image = 0.2 * f64::from(49) - 0.2;
        for (image_time, want) in [
            (last_image, CT_FRAME_DUPLICATE),
            (last_image - 0.6, CT_FRAME_OUT_OF_ORDER),
        ] {
            let f = line_frame(9.6, Some(image_time));
            let status = ct_tracker_step(t, 10.0, &pose(10.0, 7.5), &f, &mut command);
            assert_eq!(status, CT_OK);
            assert_eq!(ct_tracker_last_report(t, &mut report), CT_OK);
            assert_eq!(report.frame_refused, want);
            assert_eq!(report.has_observation, 0);
        }
        // Bad covariances: the step is refused by name and nothing changes.
        let last = report;
        for (c, want) in [
            ([[f64::NAN, 0.0], [0.0, 1.0]], CT_NAV_COVARIANCE_NON_FINITE),
            ([[4.0, 1.0], [0.0, 4.0]], CT_NAV_COVARIANCE_ASYMMETRIC),
            ([[1.0, 3.0], [3.0, 1.0]], CT_NAV_COVARIANCE_NOT_PSD),
        ] {
            let f = ct_frame {
                has_nav_covariance: 1,
                nav_covariance_m2: c,
                ..line_frame(10.2, Some(10.2))
            };
            let mut out = SENTINEL;
            let status = ct_tracker_step(t, 10.6, &pose(10.4, 7.5), &f, &mut out);
            assert_eq!(status, want, "{}", name(status));
            assert_eq!(out, SENTINEL);
            assert_eq!(ct_tracker_last_report(t, &mut report), CT_OK);
            assert_eq!(report, last);
        }
        // A good one is used.
        let f = ct_frame {
            has_nav_covariance: 1,
            nav_covariance_m2: [[25.0, 0.0], [0.0, 4.0]],
            ..line_frame(10.2, Some(10.2))
        };
        assert_eq!(
            ct_tracker_step(t, 10.6, &pose(10.4, 7.5), &f, &mut command),
            CT_OK
        );
        assert_eq!(ct_tracker_last_report(t, &mut report), CT_OK);
        assert_eq!(
            (report.frame_refused, report.has_observation),
            (CT_FRAME_USED, 1)
        );
        // A jump of 200 m: held without the reset flag, trusted with it.
        let jump = pose(10.6, 207.5);
        assert_eq!(
            ct_tracker_step(t, 10.8, &jump, ptr::null(), &mut command),
            CT_OK
        );
        assert_eq!(ct_tracker_last_report(t, &mut report), CT_OK);
        assert_eq!(report.pose_held, 1);
        let input = ct_step_input {
            time_s: 11.0,
            pose: jump,
            nav_reset: 1,
        };
        assert_eq!(
            ct_tracker_step_input(t, &input, ptr::null(), &mut command),
            CT_OK
        );
        assert_eq!(ct_tracker_last_report(t, &mut report), CT_OK);
        assert_eq!(report.pose_held, 0);
        assert_eq!(
            ct_tracker_step_input(t, ptr::null(), ptr::null(), &mut command),
            CT_NULL_POINTER
        );
    }
}

#[test]
#[cfg_attr(miri, ignore)] // hundreds of steps: slow under Miri
fn the_command_asks_to_hold_once_done() {
    let mut storage = buffer(ct_tracker_storage_size(NODES, OBSERVATIONS));
    let t = tracker(&mut storage);
    // Past the end of the 22.8 m route and on for the done distance.
    let steps = fly_steps(t, 0.0, 400, |_| line_frame(0.0, None), false);
    let (done, _) = steps
        .iter()
        .find(|(c, _)| c.mode == CT_MODE_DONE)
        .expect("the survey ends");
    assert_eq!(done.speed, CT_SPEED_HOLD);
    assert!(
        steps
            .iter()
            .all(|(c, _)| c.mode == CT_MODE_DONE || c.speed != CT_SPEED_HOLD)
    );
}
