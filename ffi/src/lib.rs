//! A C ABI for the cable tracker ([`cable_search::Tracker`]): C and C++ firmware builds a
//! tracker in storage it provides, steps it with time, pose and tile results, and reads the
//! command, the mode, the route and the last report. The header is
//! `include/cable_tracking.h`, generated from this crate by cbindgen.
//!
//! # The contract at the boundary
//!
//! * **Caller-provided storage.** `ct_tracker_storage_size(n_nodes, n_observations)` and
//!   `ct_tracker_storage_align()` (and the header constants [`CT_TRACKER_HEADER_SIZE`],
//!   [`CT_TRACKER_NODE_SIZE`], [`CT_TRACKER_OBSERVATION_SIZE`], [`CT_TRACKER_ALIGN`],
//!   [`CT_TRACKER_FIXED_STORAGE_SIZE`]) size a buffer, which may be a `static`: the library
//!   never allocates. The tracker lives in that buffer and points into it, so the buffer must
//!   not be moved or copied while the tracker is in use.
//! * **A status from every call** ([`ct_status`], named by [`ct_status_name`]). Outputs are
//!   written only on [`CT_OK`]. Null and misaligned pointers, bad lengths, outputs inside the
//!   storage, NaN and infinite inputs are refused with a status; a refused step changes
//!   nothing.
//! * **No panics across the boundary.** `catch_unwind` does not exist without `std`, so the
//!   code is built not to panic: no unchecked indexing, no unwrap, checked arithmetic where a
//!   length comes from the caller. The run-time entry points (`ct_tracker_step`, `ct_tracker_step_input`, the reads,
//!   `ct_tracker_start_follow_up`, `ct_status_name`, the size queries) are proven
//!   panic-free at link time (the `no-panic` feature, `tests/no_panic.rs`); the set-up calls
//!   (`ct_tracker_new`, the settings presets) are not proven. On bare metal the crate is
//!   `no_std` with `panic = "abort"` (the target's default), and its panic handler parks the
//!   core; on a host a panic in an `extern "C"` function aborts the process rather than
//!   unwinding into C.
//! * **Plain data.** Every input and output is `#[repr(C)]`; flags are bytes (0 off, other
//!   values on) and enumerations `uint32_t` constants, so no value C can write is invalid.
//!   Optional inputs (a frame's image time and navigation covariance, the step's navigation
//!   reset) are off at zero: a caller that zero-initialises its structs and sets only what
//!   it has gets the defaults (the configured observation sigma, no reset, no frame time).
//!
//! The tile grid is the paper's 3 x 3 ([`CT_TILE_GRID_SIZE`]); the Rust tracker's other grid
//! sizes are not offered. Routes are given in local metres (north, east); latitude and
//! longitude input is not offered yet.
#![cfg_attr(target_os = "none", no_std)]
#![allow(non_camel_case_types)]

mod settings;
mod status;
mod storage;
mod tracker;
mod types;

pub use settings::{
    CT_ANCHOR_CATENARY_LENGTH, CT_ANCHOR_INDEPENDENT, CT_IMPROVEMENT_ACQUISITION_SWEEP,
    CT_IMPROVEMENT_BEARING_FUSION, CT_IMPROVEMENT_CONFIRMED_SPAN, CT_IMPROVEMENT_FREE_HEADING,
    CT_IMPROVEMENT_INTEGRAL_LOS, CT_IMPROVEMENT_KEPT_EVIDENCE, CT_IMPROVEMENT_LATERAL_RUNS,
    CT_IMPROVEMENT_LINE_CHECKS, CT_IMPROVEMENT_LOCAL_SEARCH, CT_IMPROVEMENT_MISS_BUDGET,
    CT_IMPROVEMENT_ROBUST_KERNEL, CT_IMPROVEMENT_ROUTE_ANCHOR, CT_IMPROVEMENT_RUN_SPAN,
    CT_IMPROVEMENT_ZIGZAG_AT_ONCE, CT_KERNEL_CAUCHY, CT_KERNEL_HUBER, CT_KERNEL_QUADRATIC,
    ct_camera, ct_settings, ct_settings_paper_method, ct_settings_paper_trial,
};
pub use status::*;
pub use storage::{
    CT_ENVELOPE_CAPACITY, CT_TRACKER_ALIGN, CT_TRACKER_FIXED_NODES, CT_TRACKER_FIXED_OBSERVATIONS,
    CT_TRACKER_FIXED_STORAGE_SIZE, CT_TRACKER_HEADER_SIZE, CT_TRACKER_NODE_SIZE,
    CT_TRACKER_OBSERVATION_SIZE, ct_tracker_storage_align, ct_tracker_storage_size,
};
pub use tracker::{
    ct_tracker, ct_tracker_last_report, ct_tracker_mode, ct_tracker_new, ct_tracker_route,
    ct_tracker_route_len, ct_tracker_start_follow_up, ct_tracker_step, ct_tracker_step_input,
};
pub use types::{
    CT_FILTER_ACCEPTED, CT_FILTER_NEW_RUN, CT_FILTER_NONE, CT_FILTER_PENDING, CT_FRAME_DUPLICATE,
    CT_FRAME_IMAGE_POSE_FAR, CT_FRAME_OUT_OF_ORDER, CT_FRAME_USED, CT_MODE_DONE, CT_MODE_FOLLOW,
    CT_MODE_RETURN, CT_MODE_SEARCH, CT_SPEED_CRUISE, CT_SPEED_HOLD, CT_SPEED_SLOW,
    CT_TILE_GRID_SIZE, ct_command, ct_frame, ct_point, ct_pose, ct_report, ct_route_node,
    ct_step_input,
};

/// Checks an input pointer: not null, aligned.
fn check_in<T>(p: *const T) -> Result<(), ct_status> {
    if p.is_null() {
        Err(CT_NULL_POINTER)
    } else if !p.is_aligned() {
        Err(CT_MISALIGNED)
    } else {
        Ok(())
    }
}

/// Checks an output pointer: not null, aligned.
fn check_out<T>(p: *mut T) -> Result<(), ct_status> {
    check_in(p.cast_const())
}

/// Reads an input value, checked non-null and aligned.
///
/// # Safety
/// `p` is null or points to a readable, initialised `T`.
unsafe fn read<T: Copy>(p: *const T) -> Result<T, ct_status> {
    check_in(p)?;
    // SAFETY: checked non-null and aligned; the caller makes it readable.
    Ok(unsafe { p.read() })
}

/// Bare metal has no unwinding and no console: park the core. Nothing reaches it (module
/// docs); firmware that links its own Rust code with its own handler builds this crate as an
/// rlib instead.
#[cfg(all(target_os = "none", not(test)))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo<'_>) -> ! {
    loop {
        core::hint::spin_loop();
    }
}
