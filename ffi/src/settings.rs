//! The tracker's settings as one flat `#[repr(C)]` struct: filled by a preset
//! ([`ct_settings_paper_trial`], [`ct_settings_paper_method`]), edited by the caller, and
//! validated once when the tracker is built (`ct_tracker_new`), by the library's own
//! `TrackerSettings::build`, with a status that names the first bad field.

use cable_catenary::{CableParams, SigmaLimits};
use cable_detect_tiles::{Camera, DetectorConfig};
use cable_graph::Kernel;
use cable_graph::route::{AnchorCorrelation, RouteMapSettings};
use cable_search::{
    Acquisition, GuidanceSettings, ImprovementSet, Improvements, LosSettings, NavigationSettings,
    ReturnSettings, Side, SpeedSettings, TrackerSettings, ZigZagSettings,
};

use crate::status::{
    CT_INVALID_ANCHOR_CORRELATION, CT_INVALID_CAMERA_ALTITUDE, CT_INVALID_CAMERA_FOV,
    CT_INVALID_CAMERA_MOUNT, CT_INVALID_DETECTOR_MIN_TILES, CT_INVALID_DETECTOR_RATIO,
    CT_INVALID_DETECTOR_RESIDUAL, CT_INVALID_KERNEL, CT_INVALID_SETTINGS, CT_OK, catenary_status,
    ct_status,
};
use crate::types::CT_TILE_GRID_SIZE;

/// Robust kernel: plain least squares.
pub const CT_KERNEL_QUADRATIC: u32 = 0;
/// Robust kernel: Huber, quadratic up to `kernel_scale` standard deviations, linear beyond.
pub const CT_KERNEL_HUBER: u32 = 1;
/// Robust kernel: Cauchy (Lorentzian), `rho(s) = c^2 ln(1 + s / c^2)`, `c = kernel_scale`.
pub const CT_KERNEL_CAUCHY: u32 = 2;

/// Improvement bits of `ct_settings::improvement_set` (the `cable-search` crate's
/// `Improvement`, bit `k` for the `k`-th): zig-zag at once.
pub const CT_IMPROVEMENT_ZIGZAG_AT_ONCE: u16 = 1 << 0;
/// Improvement bit: the bearing fusion.
pub const CT_IMPROVEMENT_BEARING_FUSION: u16 = 1 << 1;
/// Improvement bit: the local search.
pub const CT_IMPROVEMENT_LOCAL_SEARCH: u16 = 1 << 2;
/// Improvement bit: the miss budget.
pub const CT_IMPROVEMENT_MISS_BUDGET: u16 = 1 << 3;
/// Improvement bit: integral LOS.
pub const CT_IMPROVEMENT_INTEGRAL_LOS: u16 = 1 << 4;
/// Improvement bit: the acquisition sweep.
pub const CT_IMPROVEMENT_ACQUISITION_SWEEP: u16 = 1 << 5;
/// Improvement bit: the route graph's anchors towards the prior.
pub const CT_IMPROVEMENT_ROUTE_ANCHOR: u16 = 1 << 6;
/// Improvement bit: the robust kernel on observation factors.
pub const CT_IMPROVEMENT_ROBUST_KERNEL: u16 = 1 << 7;
/// Improvement bit: the line detector's checks.
pub const CT_IMPROVEMENT_LINE_CHECKS: u16 = 1 << 8;
/// Improvement bit: the follow-up survey keeps the first survey's observation factors.
pub const CT_IMPROVEMENT_KEPT_EVIDENCE: u16 = 1 << 9;
/// Improvement bit: a run of observations must also span a minimum along the route.
pub const CT_IMPROVEMENT_RUN_SPAN: u16 = 1 << 10;
/// Improvement bit: the searched corridor stays the full band until the evidence is
/// confirmed.
pub const CT_IMPROVEMENT_CONFIRMED_SPAN: u16 = 1 << 11;
/// Improvement bit: the route graph's shape factors leave the cable's heading free up to the
/// catenary's heading allowance.
pub const CT_IMPROVEMENT_FREE_HEADING: u16 = 1 << 12;
/// Improvement bit: an observation continues a run by its offset across the route, over a
/// bounded gap along it.
pub const CT_IMPROVEMENT_LATERAL_RUNS: u16 = 1 << 13;

/// Anchors: every node's anchor has information `1 / sigma_anchor^2`.
pub const CT_ANCHOR_INDEPENDENT: u32 = 0;
/// Anchors: the nodes within one catenary length share one `sigma_anchor` measurement.
pub const CT_ANCHOR_CATENARY_LENGTH: u32 = 1;

/// A downward camera: its fields of view, its altitude above a flat seabed and its mount
/// offset in the body frame.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ct_camera {
    /// Horizontal (athwartships) field of view, rad, in `(0, pi)`.
    pub hfov_rad: f32,
    /// Vertical (fore-aft) field of view, rad, in `(0, pi)`.
    pub vfov_rad: f32,
    /// Altitude above the seabed, m (finite, positive).
    pub altitude_m: f32,
    /// Mount offset ahead of the body origin, m (finite).
    pub mount_forward_m: f32,
    /// Mount offset to starboard of the body origin, m (finite).
    pub mount_starboard_m: f32,
}

/// Everything the tracker needs, as plain settings. Fill with a preset, edit, and hand to
/// `ct_tracker_new`, which checks every field and names the first bad one.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ct_settings {
    /// `L_wp`: the distance from an observation to its cable-following waypoint along the
    /// followed bearing, m (finite, positive).
    pub waypoint_distance_m: f64,
    /// `Delta`: the LOS lookahead distance along the segment, m (finite, positive).
    pub los_lookahead_m: f64,
    /// `kappa`: the ILOS integral gain, m/s (finite, non-negative; 0 is plain LOS used as a
    /// heading law).
    pub ilos_gain_mps: f64,
    /// Zig-zag `beta_min`, rad, in `(0, pi/2)`, at most `beta_max`.
    pub beta_min_rad: f64,
    /// Zig-zag `beta_max`, rad, in `(0, pi/2)`.
    pub beta_max_rad: f64,
    /// Return when more than this far beyond the envelope, m (finite, non-negative).
    pub return_threshold_m: f64,
    /// The baseline of the route-direction estimate, m (finite, positive).
    pub tangent_baseline_m: f64,
    /// Nonzero: this library's changes to the paper's method (the fields below up to
    /// `acquisition_legs`); 0: the paper's method.
    pub improvements: u8,
    /// With `improvements` nonzero, the changes in force: an OR of `CT_IMPROVEMENT_` bits
    /// (every bit in the `paper_trial` preset); any other bit is refused.
    pub improvement_set: u16,
    /// Change 2: the standard deviation of the cable's direction about the estimated
    /// route's tangent, the prior of the bearing fusion, rad (positive, not NaN; infinity
    /// follows the observed bearing alone).
    pub route_bearing_sigma_rad: f64,
    /// Change 3: the local-search distance `D_trust` along the route from the last
    /// confirmed observation, m (finite, non-negative; 0 is none).
    pub local_search_m: f64,
    /// Change 4: consecutive classified frames without a line after which a follow is given
    /// up (at least 1; `UINT32_MAX` only at the segment's end).
    pub follow_miss_frames: u32,
    /// Change 6: nonzero flies the acquisition sweep of a survey that starts with no
    /// accepted observation; 0 flies the paper's zig-zag from the start.
    pub acquisition: u8,
    /// The fixed zig angle of the acquisition legs, rad, in `(0, pi/2)`.
    pub acquisition_beta_rad: f64,
    /// How many completed legs the sweep lasts (0: none).
    pub acquisition_legs: u32,
    /// Observation position standard deviation (both axes), m (1e-6 to 1e9).
    pub observation_sigma_m: f64,
    /// `d_obs`: the largest distance between consecutive observations of one run, m
    /// (finite, positive).
    pub d_obs_m: f64,
    /// `N_obs`: the number of consecutive observations that makes a run accepted (at least
    /// 2: an isolated detection must never be accepted).
    pub n_obs: u32,
    /// The robust kernel on observation factors (`CT_KERNEL_*`).
    pub kernel: u32,
    /// The kernel's scale on the whitened norm, in standard deviations (finite, positive;
    /// unused by `CT_KERNEL_QUADRATIC`).
    pub kernel_scale: f64,
    /// The solver's iteration limit (at least 1).
    pub max_iterations: u32,
    /// Nonzero: `anchor_sigma_m` is the anchor standard deviation; 0: the envelope's
    /// `sigma_max`.
    pub has_anchor_sigma: u8,
    /// The anchor standard deviation, m (1e-6 to 1e9), if `has_anchor_sigma`.
    pub anchor_sigma_m: f64,
    /// How the anchors share the anchor standard deviation (`CT_ANCHOR_*`).
    pub anchor_correlation: u32,
    /// Along-track standard deviation of a shape factor, m (1e-6 to 1e9).
    pub along_sigma_m: f64,
    /// The catenary envelope's lower limit `sigma_min`, m (finite, non-negative).
    pub sigma_min_m: f64,
    /// The catenary envelope's upper limit `sigma_max`, m (1e-6 to 1e9, at least
    /// `sigma_min`).
    pub sigma_max_m: f64,
    /// The cable's immersed (wet) weight per metre, N/m (finite, positive).
    pub cable_wet_weight_n_per_m: f64,
    /// Normal (lateral) seabed friction coefficient (finite, positive).
    pub cable_mu_normal: f64,
    /// Axial seabed friction coefficient (finite, non-negative).
    pub cable_mu_axial: f64,
    /// Lay tension `T0`, N (finite, positive, below the minimum breaking load).
    pub cable_lay_tension_n: f64,
    /// Minimum breaking load `T_MBL`, N (finite, positive).
    pub cable_mbl_n: f64,
    /// The catenary envelope table's step `h`, m (finite, positive). The table holds
    /// [`CT_ENVELOPE_CAPACITY`](crate::CT_ENVELOPE_CAPACITY) steps; beyond them the envelope
    /// is `sigma_max`.
    pub envelope_step_m: f64,
    /// The camera.
    pub camera: ct_camera,
    /// The line detector: the minimum number of detected tiles for a line (at least 2).
    pub detector_min_tiles: u32,
    /// The line detector: the largest RMS perpendicular residual of a line, m (finite,
    /// non-negative).
    pub detector_max_rms_residual_m: f32,
    /// The line detector: the largest eigenvalue ratio `lambda_2 / lambda_1`, in `[0, 1]`.
    pub detector_max_eigen_ratio: f32,
}

/// The paper's field trial for `camera` (the library's `TrackerSettings::paper_trial`):
/// `L_wp = 12 m`, zig-zag 30 to 50 degrees, return threshold 10 m, the route map's paper
/// settings, the envelope limits 3 to 14.14 m, the trial cable, a 0.1 m envelope step and
/// the detector thresholds for the camera's 3 x 3 tiles, with this library's improvements.
/// The detector thresholds follow the camera given here: set them again if the camera is
/// changed afterwards.
///
/// # Safety
/// `camera` is null or points to a readable `ct_camera`; `out` is null or points to a
/// writable `ct_settings`.
///
/// Returns `CT_NULL_POINTER`, `CT_MISALIGNED`, or a `CT_INVALID_CAMERA_*` status for a
/// camera out of range; `*out` is written only on `CT_OK`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn ct_settings_paper_trial(
    camera: *const ct_camera,
    out: *mut ct_settings,
) -> ct_status {
    // SAFETY: the caller's contract above, passed on.
    unsafe { preset(camera, out, TrackerSettings::paper_trial) }
}

/// The paper's method exactly (the library's `TrackerSettings::paper_method`):
/// [`ct_settings_paper_trial`] without this library's improvements and with plain LOS.
///
/// # Safety
/// As [`ct_settings_paper_trial`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn ct_settings_paper_method(
    camera: *const ct_camera,
    out: *mut ct_settings,
) -> ct_status {
    // SAFETY: the caller's contract above, passed on.
    unsafe { preset(camera, out, TrackerSettings::paper_method) }
}

/// # Safety
/// As [`ct_settings_paper_trial`].
unsafe fn preset(
    camera: *const ct_camera,
    out: *mut ct_settings,
    make: fn(Camera) -> TrackerSettings,
) -> ct_status {
    // SAFETY: the caller's contract: null or a readable `ct_camera`.
    let camera = match unsafe { crate::read(camera) } {
        Ok(c) => c,
        Err(status) => return status,
    };
    if let Err(status) = crate::check_out(out) {
        return status;
    }
    let built = match build_camera(&camera) {
        Ok(c) => c,
        Err(status) => return status,
    };
    let settings = from_library(&make(built), camera);
    // SAFETY: `out` was checked non-null and aligned; the caller's contract makes it
    // writable.
    unsafe { out.write(settings) };
    CT_OK
}

/// The library's settings as the C struct, with the camera as the caller gave it.
fn from_library(s: &TrackerSettings, camera: ct_camera) -> ct_settings {
    let g = &s.guidance;
    let improvements = s.improvements.unwrap_or(Improvements::PAPER);
    let acquisition = improvements
        .acquisition
        .unwrap_or(Improvements::DEFAULT_ACQUISITION);
    let (kernel, kernel_scale) = match s.route.kernel {
        Kernel::Quadratic => (CT_KERNEL_QUADRATIC, 1.0),
        Kernel::Huber { c } => (CT_KERNEL_HUBER, c),
        Kernel::Cauchy { c } => (CT_KERNEL_CAUCHY, c),
        // The presets use none of the kernels the C ABI has no constant for (Kernel is
        // non-exhaustive): a new one needs its CT_KERNEL_ constant before a preset uses it.
        _ => (CT_KERNEL_QUADRATIC, 1.0),
    };
    ct_settings {
        waypoint_distance_m: g.waypoint_distance_m,
        los_lookahead_m: g.los.lookahead_m,
        ilos_gain_mps: g.los.kappa_mps,
        beta_min_rad: g.zigzag.beta_min_rad,
        beta_max_rad: g.zigzag.beta_max_rad,
        return_threshold_m: g.ret.threshold_m,
        tangent_baseline_m: g.ret.tangent_baseline_m,
        improvements: u8::from(s.improvements.is_some()),
        improvement_set: improvements.enabled.bits(),
        route_bearing_sigma_rad: improvements.route_bearing_sigma_rad,
        local_search_m: improvements.local_search_m,
        follow_miss_frames: improvements.follow_miss_frames,
        acquisition: u8::from(improvements.acquisition.is_some()),
        acquisition_beta_rad: acquisition.beta_rad,
        acquisition_legs: acquisition.legs,
        observation_sigma_m: s.route.observation_sigma_m,
        d_obs_m: s.route.d_obs_m,
        n_obs: u32::try_from(s.route.n_obs).unwrap_or(u32::MAX),
        kernel,
        kernel_scale,
        max_iterations: s.route.max_iterations,
        has_anchor_sigma: u8::from(s.route.anchor_sigma_m.is_some()),
        anchor_sigma_m: s.route.anchor_sigma_m.unwrap_or(s.limits.max_m()),
        anchor_correlation: match s.route.anchor_correlation {
            AnchorCorrelation::Independent => CT_ANCHOR_INDEPENDENT,
            AnchorCorrelation::CatenaryLength => CT_ANCHOR_CATENARY_LENGTH,
            // As for the kernel: the presets use only the two above.
            _ => CT_ANCHOR_CATENARY_LENGTH,
        },
        along_sigma_m: s.route.along_sigma_m,
        sigma_min_m: s.limits.min_m(),
        sigma_max_m: s.limits.max_m(),
        cable_wet_weight_n_per_m: s.cable.wet_weight_n_per_m(),
        cable_mu_normal: s.cable.mu_normal(),
        cable_mu_axial: s.cable.mu_axial(),
        cable_lay_tension_n: s.cable.lay_tension_n(),
        cable_mbl_n: s.cable.mbl_n(),
        envelope_step_m: s.envelope_step_m,
        camera,
        detector_min_tiles: u32::try_from(s.detector.min_tiles()).unwrap_or(u32::MAX),
        detector_max_rms_residual_m: s.detector.max_rms_residual_m(),
        detector_max_eigen_ratio: s.detector.max_eigen_ratio(),
    }
}

/// The library's settings from the C struct: the values that have their own types (camera,
/// detector, limits, cable, kernel) are built here and refused with the status of their
/// field; the rest are checked by `TrackerSettings::build`.
pub(crate) fn to_library(c: &ct_settings) -> Result<TrackerSettings, ct_status> {
    let camera = build_camera(&c.camera)?;
    let detector = DetectorConfig::try_new(
        usize::try_from(c.detector_min_tiles).unwrap_or(usize::MAX),
        c.detector_max_rms_residual_m,
        c.detector_max_eigen_ratio,
    )
    .map_err(|e| detector_status(e, c))?
    // The paper's method (no improvements) detects by its rule alone, as the library's preset.
    .with_line_checks(c.improvements != 0);
    let limits = SigmaLimits::try_new(c.sigma_min_m, c.sigma_max_m).map_err(catenary_status)?;
    let cable = CableParams::try_new(
        c.cable_wet_weight_n_per_m,
        c.cable_mu_normal,
        c.cable_mu_axial,
        c.cable_lay_tension_n,
        c.cable_mbl_n,
    )
    .map_err(catenary_status)?;
    let kernel = match c.kernel {
        CT_KERNEL_QUADRATIC => Kernel::Quadratic,
        CT_KERNEL_HUBER => Kernel::Huber { c: c.kernel_scale },
        CT_KERNEL_CAUCHY => Kernel::Cauchy { c: c.kernel_scale },
        _ => return Err(CT_INVALID_KERNEL),
    };
    let anchor_correlation = match c.anchor_correlation {
        CT_ANCHOR_INDEPENDENT => AnchorCorrelation::Independent,
        CT_ANCHOR_CATENARY_LENGTH => AnchorCorrelation::CatenaryLength,
        _ => return Err(CT_INVALID_ANCHOR_CORRELATION),
    };
    let enabled = match (
        c.improvements != 0,
        // The C ABI's tracker storage has no room for the curvature prior's bend factors:
        // the `CT_IMPROVEMENT_` bits are the default set's.
        ImprovementSet::from_bits(c.improvement_set)
            .filter(|set| set.bits() & !ImprovementSet::DEFAULT.bits() == 0),
    ) {
        (false, _) => ImprovementSet::NONE,
        (true, Some(set)) => set,
        (true, None) => return Err(CT_INVALID_SETTINGS),
    };
    let improvements = (c.improvements != 0).then_some(Improvements {
        enabled,
        route_bearing_sigma_rad: c.route_bearing_sigma_rad,
        local_search_m: c.local_search_m,
        follow_miss_frames: c.follow_miss_frames,
        acquisition: (c.acquisition != 0).then_some(Acquisition {
            beta_rad: c.acquisition_beta_rad,
            legs: c.acquisition_legs,
        }),
    });
    Ok(TrackerSettings {
        guidance: GuidanceSettings {
            waypoint_distance_m: c.waypoint_distance_m,
            los: LosSettings {
                lookahead_m: c.los_lookahead_m,
                kappa_mps: c.ilos_gain_mps,
            },
            zigzag: ZigZagSettings {
                beta_min_rad: c.beta_min_rad,
                beta_max_rad: c.beta_max_rad,
                tie_side: Side::Positive,
            },
            ret: ReturnSettings {
                threshold_m: c.return_threshold_m,
                tangent_baseline_m: c.tangent_baseline_m,
            },
        },
        improvements,
        route: RouteMapSettings {
            observation_sigma_m: c.observation_sigma_m,
            d_obs_m: c.d_obs_m,
            n_obs: usize::try_from(c.n_obs).unwrap_or(usize::MAX),
            kernel,
            max_iterations: c.max_iterations,
            anchor_sigma_m: (c.has_anchor_sigma != 0).then_some(c.anchor_sigma_m),
            anchor_correlation,
            along_sigma_m: c.along_sigma_m,
            // Not in the C settings: the tracker's `run_span`, `lateral_runs`,
            // `free_heading` and `curvature` switches set them.
            min_run_span_m: 0.0,
            run_gap_m: 0.0,
            free_heading: false,
            curvature_scale: 0.0,
        },
        limits,
        cable,
        envelope_step_m: c.envelope_step_m,
        camera,
        detector,
        // The C settings have no navigation fields: the library's defaults.
        detector_grid: CT_TILE_GRID_SIZE,
        navigation: NavigationSettings::DEFAULT,
        speed: SpeedSettings::DEFAULT,
    })
}

/// The camera, or the status of its first bad field.
fn build_camera(c: &ct_camera) -> Result<Camera, ct_status> {
    if !(c.altitude_m.is_finite() && c.altitude_m > 0.0) {
        return Err(CT_INVALID_CAMERA_ALTITUDE);
    }
    Camera::try_new(c.hfov_rad, c.vfov_rad, c.altitude_m)
        .map_err(|_| CT_INVALID_CAMERA_FOV)?
        .with_mount_offset(c.mount_forward_m, c.mount_starboard_m)
        .map_err(|_| CT_INVALID_CAMERA_MOUNT)
}

fn detector_status(error: cable_detect_tiles::Error, c: &ct_settings) -> ct_status {
    use cable_detect_tiles::Error as E;
    match error {
        E::MinTilesTooSmall => CT_INVALID_DETECTOR_MIN_TILES,
        E::NegativeResidual => CT_INVALID_DETECTOR_RESIDUAL,
        E::RatioOutOfRange => CT_INVALID_DETECTOR_RATIO,
        E::NonFinite if !c.detector_max_rms_residual_m.is_finite() => CT_INVALID_DETECTOR_RESIDUAL,
        E::NonFinite => CT_INVALID_DETECTOR_RATIO,
        _ => CT_INVALID_SETTINGS,
    }
}

/// The presets' detector thresholds are the library's for 3 x 3 tiles
/// (`TrackerSettings::paper_trial`): the grid size of the C API.
const _: () = assert!(CT_TILE_GRID_SIZE == 3);
