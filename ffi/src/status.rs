//! The status every entry point returns, its names, and the mapping from the library's
//! errors.
//!
//! A plain integer type with named constants rather than a Rust enum: C may hand any value
//! back to [`ct_status_name`], and a Rust enum holding a value outside its variants would be
//! undefined behaviour.

use core::ffi::c_char;

use cable_catenary::Parameter;
use cable_graph::RouteError;
use cable_graph::route::ConfigField;
use cable_search::{CovarianceFault, Field, TrackerError};

/// What a call did: [`CT_OK`] or why it refused. Every entry point returns one; outputs are
/// written only on [`CT_OK`].
pub type ct_status = u32;

/// Success.
pub const CT_OK: ct_status = 0;
/// A required pointer was null.
pub const CT_NULL_POINTER: ct_status = 1;
/// A pointer was not aligned for its type (storage: [`CT_TRACKER_ALIGN`](crate::CT_TRACKER_ALIGN)).
pub const CT_MISALIGNED: ct_status = 2;
/// The storage is smaller than `ct_tracker_storage_size` for the route and observations,
/// or the route map's storage ran out.
pub const CT_STORAGE_TOO_SMALL: ct_status = 3;
/// A length is out of range: fewer than two route nodes, a size that overflows, or an output
/// array shorter than the data.
pub const CT_BAD_LENGTH: ct_status = 4;
/// A time, pose, point or observation is NaN or infinite (or overflows in the cable frame).
pub const CT_NON_FINITE: ct_status = 5;
/// The step's time is earlier than the previous step's.
pub const CT_TIME_REVERSED: ct_status = 6;
/// A follow-up survey can only start once the survey is done.
pub const CT_NOT_DONE: ct_status = 7;
/// No step has been made yet, so there is no report.
pub const CT_NO_REPORT: ct_status = 8;
/// The prior route is unusable: all points in one place, or points that do not advance
/// along the route.
pub const CT_BAD_ROUTE: ct_status = 9;
/// The library refused for a reason that a validated tracker does not expect (the solver).
pub const CT_INTERNAL: ct_status = 10;
/// A setting is out of its range and none of the more specific codes names it.
pub const CT_INVALID_SETTINGS: ct_status = 11;
/// An input or output lies inside the tracker's storage, which the tracker owns.
pub const CT_OVERLAP: ct_status = 12;
/// The frame's navigation covariance has a NaN or infinite entry, or its eigenvalues
/// overflow.
pub const CT_NAV_COVARIANCE_NON_FINITE: ct_status = 13;
/// The frame's navigation covariance is not symmetric.
pub const CT_NAV_COVARIANCE_ASYMMETRIC: ct_status = 14;
/// The frame's navigation covariance has a negative eigenvalue.
pub const CT_NAV_COVARIANCE_NOT_PSD: ct_status = 15;

/// `waypoint_distance_m` (L_wp) must be finite and positive.
pub const CT_INVALID_WAYPOINT_DISTANCE: ct_status = 100;
/// `los_lookahead_m` (Delta) must be finite and positive.
pub const CT_INVALID_LOS_LOOKAHEAD: ct_status = 101;
/// `ilos_gain_mps` (kappa) must be finite and non-negative.
pub const CT_INVALID_ILOS_GAIN: ct_status = 102;
/// `beta_min_rad` must lie in (0, pi/2) and not exceed beta_max.
pub const CT_INVALID_BETA_MIN: ct_status = 103;
/// `beta_max_rad` must lie in (0, pi/2).
pub const CT_INVALID_BETA_MAX: ct_status = 104;
/// `return_threshold_m` must be finite and non-negative.
pub const CT_INVALID_RETURN_THRESHOLD: ct_status = 105;
/// `tangent_baseline_m` must be finite and positive.
pub const CT_INVALID_TANGENT_BASELINE: ct_status = 106;
/// `route_bearing_sigma_rad` must be positive (or infinite).
pub const CT_INVALID_ROUTE_BEARING_SIGMA: ct_status = 107;
/// `local_search_m` must be finite and non-negative.
pub const CT_INVALID_LOCAL_SEARCH: ct_status = 108;
/// `follow_miss_frames` must be at least 1.
pub const CT_INVALID_FOLLOW_MISS_FRAMES: ct_status = 109;
/// `acquisition_beta_rad` must lie in (0, pi/2).
pub const CT_INVALID_ACQUISITION_ANGLE: ct_status = 110;
/// `envelope_step_m` must be finite and positive.
pub const CT_INVALID_ENVELOPE_STEP: ct_status = 111;
/// `observation_sigma_m` must lie from 1e-6 to 1e9 m.
pub const CT_INVALID_OBSERVATION_SIGMA: ct_status = 112;
/// `d_obs_m` must be finite and positive.
pub const CT_INVALID_D_OBS: ct_status = 113;
/// `n_obs` must be at least 2.
pub const CT_INVALID_N_OBS: ct_status = 114;
/// `kernel` must be one of the `CT_KERNEL_*` values, with a finite positive `kernel_scale`.
pub const CT_INVALID_KERNEL: ct_status = 115;
/// `max_iterations` must be at least 1.
pub const CT_INVALID_MAX_ITERATIONS: ct_status = 116;
/// `anchor_sigma_m` must lie from 1e-6 to 1e9 m when `has_anchor_sigma` is set.
pub const CT_INVALID_ANCHOR_SIGMA: ct_status = 117;
/// `anchor_correlation` must be one of the `CT_ANCHOR_*` values.
pub const CT_INVALID_ANCHOR_CORRELATION: ct_status = 118;
/// `along_sigma_m` must lie from 1e-6 to 1e9 m.
pub const CT_INVALID_ALONG_SIGMA: ct_status = 119;
/// `sigma_min_m` must be finite, non-negative and at most `sigma_max_m`.
pub const CT_INVALID_SIGMA_MIN: ct_status = 120;
/// `sigma_max_m` must lie from 1e-6 to 1e9 m (it is the anchor's default sigma).
pub const CT_INVALID_SIGMA_MAX: ct_status = 121;
/// `cable_wet_weight_n_per_m` must be finite and positive.
pub const CT_INVALID_CABLE_WET_WEIGHT: ct_status = 122;
/// `cable_mu_normal` must be finite and positive.
pub const CT_INVALID_CABLE_MU_NORMAL: ct_status = 123;
/// `cable_mu_axial` must be finite and non-negative.
pub const CT_INVALID_CABLE_MU_AXIAL: ct_status = 124;
/// `cable_lay_tension_n` must be finite, positive and below `cable_mbl_n`.
pub const CT_INVALID_CABLE_LAY_TENSION: ct_status = 125;
/// `cable_mbl_n` must be finite and positive.
pub const CT_INVALID_CABLE_MBL: ct_status = 126;
/// `camera.hfov_rad` and `camera.vfov_rad` must lie in (0, pi).
pub const CT_INVALID_CAMERA_FOV: ct_status = 127;
/// `camera.altitude_m` must be finite and positive.
pub const CT_INVALID_CAMERA_ALTITUDE: ct_status = 128;
/// `camera.mount_forward_m` and `camera.mount_starboard_m` must be finite.
pub const CT_INVALID_CAMERA_MOUNT: ct_status = 129;
/// `detector_min_tiles` must be at least 2.
pub const CT_INVALID_DETECTOR_MIN_TILES: ct_status = 130;
/// `detector_max_rms_residual_m` must be finite and non-negative.
pub const CT_INVALID_DETECTOR_RESIDUAL: ct_status = 131;
/// `detector_max_eigen_ratio` must lie in [0, 1].
pub const CT_INVALID_DETECTOR_RATIO: ct_status = 132;

/// The status's constant name and meaning, as a static NUL-terminated string (never null;
/// an unknown value gives `"unknown status"`).
#[unsafe(no_mangle)]
#[cfg_attr(feature = "no-panic", no_panic::no_panic)]
pub extern "C" fn ct_status_name(status: ct_status) -> *const c_char {
    let name: &'static core::ffi::CStr = match status {
        CT_OK => c"CT_OK: success",
        CT_NULL_POINTER => c"CT_NULL_POINTER: a required pointer was null",
        CT_MISALIGNED => c"CT_MISALIGNED: a pointer was not aligned for its type",
        CT_STORAGE_TOO_SMALL => c"CT_STORAGE_TOO_SMALL: the storage is too small",
        CT_BAD_LENGTH => c"CT_BAD_LENGTH: a length or an output array is out of range",
        CT_NON_FINITE => c"CT_NON_FINITE: a time, pose, point or observation is NaN or infinite",
        CT_TIME_REVERSED => c"CT_TIME_REVERSED: the step's time is earlier than the previous one",
        CT_NOT_DONE => {
            c"CT_NOT_DONE: a follow-up survey can only start once the survey is done"
        }
        CT_NO_REPORT => c"CT_NO_REPORT: no step has been made yet",
        CT_BAD_ROUTE => c"CT_BAD_ROUTE: the prior route's points coincide or do not advance",
        CT_INTERNAL => c"CT_INTERNAL: the solver refused a validated problem",
        CT_INVALID_SETTINGS => c"CT_INVALID_SETTINGS: a setting is out of its range",
        CT_OVERLAP => c"CT_OVERLAP: an input or output lies inside the tracker's storage",
        CT_NAV_COVARIANCE_NON_FINITE => {
            c"CT_NAV_COVARIANCE_NON_FINITE: the frame's navigation covariance is NaN, infinite or overflows"
        }
        CT_NAV_COVARIANCE_ASYMMETRIC => {
            c"CT_NAV_COVARIANCE_ASYMMETRIC: the frame's navigation covariance is not symmetric"
        }
        CT_NAV_COVARIANCE_NOT_PSD => {
            c"CT_NAV_COVARIANCE_NOT_PSD: the frame's navigation covariance has a negative eigenvalue"
        }
        CT_INVALID_WAYPOINT_DISTANCE => {
            c"CT_INVALID_WAYPOINT_DISTANCE: waypoint_distance_m (L_wp) must be finite and positive"
        }
        CT_INVALID_LOS_LOOKAHEAD => {
            c"CT_INVALID_LOS_LOOKAHEAD: los_lookahead_m (Delta) must be finite and positive"
        }
        CT_INVALID_ILOS_GAIN => {
            c"CT_INVALID_ILOS_GAIN: ilos_gain_mps (kappa) must be finite and non-negative"
        }
        CT_INVALID_BETA_MIN => {
            c"CT_INVALID_BETA_MIN: beta_min_rad must lie in (0, pi/2) and not exceed beta_max"
        }
        CT_INVALID_BETA_MAX => c"CT_INVALID_BETA_MAX: beta_max_rad must lie in (0, pi/2)",
        CT_INVALID_RETURN_THRESHOLD => {
            c"CT_INVALID_RETURN_THRESHOLD: return_threshold_m must be finite and non-negative"
        }
        CT_INVALID_TANGENT_BASELINE => {
            c"CT_INVALID_TANGENT_BASELINE: tangent_baseline_m must be finite and positive"
        }
        CT_INVALID_ROUTE_BEARING_SIGMA => {
            c"CT_INVALID_ROUTE_BEARING_SIGMA: route_bearing_sigma_rad must be positive (or infinite)"
        }
        CT_INVALID_LOCAL_SEARCH => {
            c"CT_INVALID_LOCAL_SEARCH: local_search_m must be finite and non-negative"
        }
        CT_INVALID_FOLLOW_MISS_FRAMES => {
            c"CT_INVALID_FOLLOW_MISS_FRAMES: follow_miss_frames must be at least 1"
        }
        CT_INVALID_ACQUISITION_ANGLE => {
            c"CT_INVALID_ACQUISITION_ANGLE: acquisition_beta_rad must lie in (0, pi/2)"
        }
        CT_INVALID_ENVELOPE_STEP => {
            c"CT_INVALID_ENVELOPE_STEP: envelope_step_m must be finite and positive"
        }
        CT_INVALID_OBSERVATION_SIGMA => {
            c"CT_INVALID_OBSERVATION_SIGMA: observation_sigma_m must lie from 1e-6 to 1e9 m"
        }
        CT_INVALID_D_OBS => c"CT_INVALID_D_OBS: d_obs_m must be finite and positive",
        CT_INVALID_N_OBS => c"CT_INVALID_N_OBS: n_obs must be at least 2",
        CT_INVALID_KERNEL => {
            c"CT_INVALID_KERNEL: kernel must be a CT_KERNEL_* value with a finite positive kernel_scale"
        }
        CT_INVALID_MAX_ITERATIONS => {
            c"CT_INVALID_MAX_ITERATIONS: max_iterations must be at least 1"
        }
        CT_INVALID_ANCHOR_SIGMA => {
            c"CT_INVALID_ANCHOR_SIGMA: anchor_sigma_m must lie from 1e-6 to 1e9 m"
        }
        CT_INVALID_ANCHOR_CORRELATION => {
            c"CT_INVALID_ANCHOR_CORRELATION: anchor_correlation must be a CT_ANCHOR_* value"
        }
        CT_INVALID_ALONG_SIGMA => {
            c"CT_INVALID_ALONG_SIGMA: along_sigma_m must lie from 1e-6 to 1e9 m"
        }
        CT_INVALID_SIGMA_MIN => {
            c"CT_INVALID_SIGMA_MIN: sigma_min_m must be finite, non-negative and at most sigma_max_m"
        }
        CT_INVALID_SIGMA_MAX => {
            c"CT_INVALID_SIGMA_MAX: sigma_max_m must lie from 1e-6 to 1e9 m"
        }
        CT_INVALID_CABLE_WET_WEIGHT => {
            c"CT_INVALID_CABLE_WET_WEIGHT: cable_wet_weight_n_per_m must be finite and positive"
        }
        CT_INVALID_CABLE_MU_NORMAL => {
            c"CT_INVALID_CABLE_MU_NORMAL: cable_mu_normal must be finite and positive"
        }
        CT_INVALID_CABLE_MU_AXIAL => {
            c"CT_INVALID_CABLE_MU_AXIAL: cable_mu_axial must be finite and non-negative"
        }
        CT_INVALID_CABLE_LAY_TENSION => {
            c"CT_INVALID_CABLE_LAY_TENSION: cable_lay_tension_n must be finite, positive and below cable_mbl_n"
        }
        CT_INVALID_CABLE_MBL => c"CT_INVALID_CABLE_MBL: cable_mbl_n must be finite and positive",
        CT_INVALID_CAMERA_FOV => {
            c"CT_INVALID_CAMERA_FOV: camera.hfov_rad and camera.vfov_rad must lie in (0, pi)"
        }
        CT_INVALID_CAMERA_ALTITUDE => {
            c"CT_INVALID_CAMERA_ALTITUDE: camera.altitude_m must be finite and positive"
        }
        CT_INVALID_CAMERA_MOUNT => {
            c"CT_INVALID_CAMERA_MOUNT: camera.mount_forward_m and camera.mount_starboard_m must be finite"
        }
        CT_INVALID_DETECTOR_MIN_TILES => {
            c"CT_INVALID_DETECTOR_MIN_TILES: detector_min_tiles must be at least 2"
        }
        CT_INVALID_DETECTOR_RESIDUAL => {
            c"CT_INVALID_DETECTOR_RESIDUAL: detector_max_rms_residual_m must be finite and non-negative"
        }
        CT_INVALID_DETECTOR_RATIO => {
            c"CT_INVALID_DETECTOR_RATIO: detector_max_eigen_ratio must lie in [0, 1]"
        }
        _ => c"unknown status",
    };
    name.as_ptr()
}

/// The status of a tracker error.
pub(crate) fn tracker_status(error: TrackerError) -> ct_status {
    match error {
        // The C ABI keeps one status for a value beyond its documented range and a
        // non-finite one.
        TrackerError::NonFinite | TrackerError::OutOfRange => CT_NON_FINITE,
        // The C tracker's grid is fixed and its detector thresholds are set for it.
        TrackerError::DetectorGridMismatch { .. } => CT_INVALID_SETTINGS,
        TrackerError::EnvelopeTableTooSmall => CT_INVALID_ENVELOPE_STEP,
        TrackerError::TimeReversed => CT_TIME_REVERSED,
        TrackerError::NavCovariance(fault) => match fault {
            CovarianceFault::NonFinite => CT_NAV_COVARIANCE_NON_FINITE,
            CovarianceFault::Asymmetric => CT_NAV_COVARIANCE_ASYMMETRIC,
            _ => CT_NAV_COVARIANCE_NOT_PSD,
        },
        TrackerError::NotDone => CT_NOT_DONE,
        TrackerError::IntervalOutsideRoute => CT_BAD_ROUTE,
        TrackerError::InvalidConfig(field) => field_status(field),
        TrackerError::Route(e) => route_status(e),
        TrackerError::Catenary(e) => catenary_status(e),
        TrackerError::Frame(e) => frame_status(e),
        _ => CT_INTERNAL,
    }
}

fn field_status(field: Field) -> ct_status {
    match field {
        Field::WaypointDistance => CT_INVALID_WAYPOINT_DISTANCE,
        Field::LosLookahead => CT_INVALID_LOS_LOOKAHEAD,
        Field::IlosGain => CT_INVALID_ILOS_GAIN,
        Field::BetaMin => CT_INVALID_BETA_MIN,
        Field::BetaMax => CT_INVALID_BETA_MAX,
        Field::ReturnThreshold => CT_INVALID_RETURN_THRESHOLD,
        Field::TangentBaseline => CT_INVALID_TANGENT_BASELINE,
        Field::RouteBearingSigma => CT_INVALID_ROUTE_BEARING_SIGMA,
        Field::LocalSearch => CT_INVALID_LOCAL_SEARCH,
        Field::FollowMissFrames => CT_INVALID_FOLLOW_MISS_FRAMES,
        Field::AcquisitionAngle => CT_INVALID_ACQUISITION_ANGLE,
        Field::EnvelopeStep => CT_INVALID_ENVELOPE_STEP,
        _ => CT_INVALID_SETTINGS,
    }
}

/// The status of a route map error.
pub(crate) fn route_status(error: RouteError) -> ct_status {
    match error {
        RouteError::InvalidConfig(field) => match field {
            ConfigField::ObservationSigma => CT_INVALID_OBSERVATION_SIGMA,
            ConfigField::DObs => CT_INVALID_D_OBS,
            ConfigField::NObs => CT_INVALID_N_OBS,
            ConfigField::KernelScale => CT_INVALID_KERNEL,
            ConfigField::MaxIterations => CT_INVALID_MAX_ITERATIONS,
            ConfigField::AnchorSigma => CT_INVALID_ANCHOR_SIGMA,
            ConfigField::AlongSigma => CT_INVALID_ALONG_SIGMA,
            ConfigField::SigmaMax => CT_INVALID_SIGMA_MAX,
            _ => CT_INVALID_SETTINGS,
        },
        RouteError::NonFiniteObservation | RouteError::NonFinitePrior { .. } => CT_NON_FINITE,
        RouteError::TooFewNodes => CT_BAD_LENGTH,
        RouteError::PriorNotIncreasing { .. } | RouteError::PriorNotEvenlySpaced { .. } => {
            CT_BAD_ROUTE
        }
        RouteError::StorageTooSmall { .. } | RouteError::CapacityExhausted { .. } => {
            CT_STORAGE_TOO_SMALL
        }
        RouteError::ObservationOffRoute | RouteError::TimeReversed | RouteError::Solver(_) => {
            CT_INTERNAL
        }
        _ => CT_INTERNAL,
    }
}

/// The status of a catenary error (the cable parameters, the envelope limits and step).
pub(crate) fn catenary_status(error: cable_catenary::Error) -> ct_status {
    use cable_catenary::Error as E;
    let parameter = match error {
        E::NonFinite(p) | E::NotPositive(p) | E::Negative(p) => p,
        E::LayTensionAtOrAboveMbl => Parameter::LayTension,
        E::SigmaMinAboveMax => Parameter::SigmaMin,
        _ => return CT_INVALID_SETTINGS,
    };
    match parameter {
        Parameter::WetWeight => CT_INVALID_CABLE_WET_WEIGHT,
        Parameter::MuNormal => CT_INVALID_CABLE_MU_NORMAL,
        Parameter::MuAxial => CT_INVALID_CABLE_MU_AXIAL,
        Parameter::LayTension => CT_INVALID_CABLE_LAY_TENSION,
        Parameter::MinimumBreakingLoad => CT_INVALID_CABLE_MBL,
        Parameter::Step => CT_INVALID_ENVELOPE_STEP,
        Parameter::SigmaMin => CT_INVALID_SIGMA_MIN,
        Parameter::SigmaMax => CT_INVALID_SIGMA_MAX,
        _ => CT_INVALID_SETTINGS,
    }
}

/// The status of a cable-frame error (fitting and resampling the prior route).
pub(crate) fn frame_status(error: cable_frame::Error) -> ct_status {
    use cable_frame::Error as E;
    match error {
        E::NonFinite => CT_NON_FINITE,
        E::TooFewPoints | E::TooFewNodes => CT_BAD_LENGTH,
        E::CapacityExceeded { .. } => CT_STORAGE_TOO_SMALL,
        _ => CT_BAD_ROUTE,
    }
}
