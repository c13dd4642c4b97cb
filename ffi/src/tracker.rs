//! The tracker's entry points: build it in caller storage, step it, read its mode, route and
//! last report, and start the follow-up survey.

use core::ffi::c_void;
use core::mem::size_of;
use core::slice;

use cable_detect_tiles::{SurveyDirection, TileGrid};
use cable_frame::{CableFrame, CablePoint, Pose2};
use cable_graph::route::{BETWEEN_ZERO, UNARY_ZERO};
use cable_graph::{
    FactorSlot, FilterOutcome, NodeScratch, NodeSlot, ObservationSlot, RouteSlices, RouteStorage,
};
use cable_search::{Command, FrameRefusal, FrameResult, Mode, SpeedRequest, StepInput, StepReport};
use nalgebra::{Matrix2, Point2, Vector2};

use crate::settings::{ct_settings, to_library};
use crate::status::{
    CT_BAD_LENGTH, CT_MISALIGNED, CT_NO_REPORT, CT_NON_FINITE, CT_NULL_POINTER, CT_OK, CT_OVERLAP,
    CT_STORAGE_TOO_SMALL, ct_status, frame_status, route_status, tracker_status,
};
use crate::storage::{Handle, Layout};
use crate::types::{
    CT_FILTER_ACCEPTED, CT_FILTER_NEW_RUN, CT_FILTER_NONE, CT_FILTER_PENDING, CT_FRAME_DUPLICATE,
    CT_FRAME_IMAGE_POSE_FAR, CT_FRAME_OUT_OF_ORDER, CT_FRAME_USED, CT_MODE_DONE, CT_MODE_FOLLOW,
    CT_MODE_RETURN, CT_MODE_SEARCH, CT_SPEED_CRUISE, CT_SPEED_HOLD, CT_SPEED_SLOW, ct_command,
    ct_frame, ct_point, ct_pose, ct_report, ct_route_node, ct_step_input,
};
use crate::{check_in, check_out, read};

/// A tracker living in caller storage. Opaque: obtained from `ct_tracker_new`, it is a
/// pointer into that storage, valid as long as the storage is neither freed, moved nor
/// reused. There is nothing to free: the storage is the caller's.
pub struct ct_tracker {
    _opaque: [u8; 0],
}

/// Builds a tracker in `storage` for a survey of the prior route `route` (`n_nodes` points
/// in local metres, in survey order), with room for `n_observations` stored observations.
///
/// The route is fitted with a cable frame (its principal axis, pointing from the first point
/// to the last) and resampled into `n_nodes` nodes evenly spaced along it; the survey covers
/// the whole route from its first point to its last, and the tracker starts in
/// `CT_MODE_SEARCH`. `settings` are checked here, once, and the first bad field is named by
/// the status (`CT_INVALID_*`). On success `*out` is the tracker, which lives in `storage`.
///
/// (Latitude/longitude routes are not taken yet: project them to local metres first.)
///
/// # Safety
/// Every pointer is null (refused) or valid for its type: `storage` for `storage_size`
/// writable bytes that nothing else uses while the tracker lives, `settings` a readable
/// `ct_settings`, `route` `n_nodes` readable `ct_point`s, `out` a writable pointer.
///
/// Returns `CT_NULL_POINTER`, `CT_MISALIGNED` (`storage` must be aligned to
/// `CT_TRACKER_ALIGN`), `CT_BAD_LENGTH` (fewer than two nodes, or sizes that overflow),
/// `CT_STORAGE_TOO_SMALL` (`storage_size` below `ct_tracker_storage_size(n_nodes,
/// n_observations)`), `CT_OVERLAP` (`route` or `out` inside the storage), a `CT_INVALID_*`
/// status for the settings, `CT_NON_FINITE` or `CT_BAD_ROUTE` for the route. On error `*out`
/// is not written and the storage's contents are unspecified.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn ct_tracker_new(
    storage: *mut c_void,
    storage_size: usize,
    settings: *const ct_settings,
    route: *const ct_point,
    n_nodes: usize,
    n_observations: usize,
    out: *mut *mut ct_tracker,
) -> ct_status {
    // SAFETY: the caller's contract, passed on.
    match unsafe {
        new_tracker(
            storage.cast(),
            storage_size,
            settings,
            route,
            n_nodes,
            n_observations,
            out,
        )
    } {
        Ok(()) => CT_OK,
        Err(status) => status,
    }
}

/// # Safety
/// As [`ct_tracker_new`].
unsafe fn new_tracker(
    storage: *mut u8,
    storage_size: usize,
    settings: *const ct_settings,
    route: *const ct_point,
    n: usize,
    m: usize,
    out: *mut *mut ct_tracker,
) -> Result<(), ct_status> {
    if storage.is_null() {
        return Err(CT_NULL_POINTER);
    }
    check_in(route)?;
    check_out(out)?;
    if !storage.cast::<Handle>().is_aligned() {
        return Err(CT_MISALIGNED);
    }
    // SAFETY: the caller's contract: null or a readable `ct_settings`.
    let settings = unsafe { read(settings) }?;
    let layout = Layout::new(n, m).ok_or(CT_BAD_LENGTH)?;
    if storage_size < layout.total {
        return Err(CT_STORAGE_TOO_SMALL);
    }
    let start = storage as usize;
    // `n` points fit in memory: `n` nodes of the storage, which take more, do.
    let route_bytes = n * size_of::<ct_point>();
    if overlaps(start, layout.total, route as usize, route_bytes)
        || overlaps(
            start,
            layout.total,
            out as usize,
            size_of::<*mut ct_tracker>(),
        )
    {
        return Err(CT_OVERLAP);
    }
    let config = to_library(&settings)?.build().map_err(tracker_status)?;

    // SAFETY: the caller's contract: `n` readable points, outside the storage (checked).
    let route = unsafe { slice::from_raw_parts(route, n) };
    // The regions below are sound because `Layout` places each inside the first
    // `layout.total <= storage_size` bytes of the storage, after the header and disjoint
    // from every other region; `storage` is aligned to `CT_TRACKER_ALIGN`, and every offset
    // and entry size is a multiple of it (checked at compile time in `storage`); and the
    // caller gives the storage to the tracker alone.
    // SAFETY: the world points' region, as just said.
    let world = unsafe { region(storage, layout.world, n, Point2::origin()) };
    for (w, p) in world.iter_mut().zip(route) {
        *w = Point2::new(p.north_m, p.east_m);
    }
    let frame = CableFrame::fit(world).map_err(frame_status)?;
    let interval = frame.prior_interval(world).map_err(frame_status)?;
    // SAFETY: the prior's region, as said above.
    let prior_out = unsafe { region(storage, layout.prior, n, CablePoint::default()) };
    let prior = frame
        .resample_into(world, interval, n, prior_out)
        .map_err(frame_status)?;
    // SAFETY: the route map's regions, as said above.
    let slices = unsafe {
        RouteSlices {
            nodes: region(storage, layout.nodes, n, NodeSlot::ZERO),
            estimate: region(storage, layout.estimate, n, Vector2::zeros()),
            covariance: region(storage, layout.covariance, n, Matrix2::zeros()),
            between: region(storage, layout.between, n, BETWEEN_ZERO),
            factors: region(
                storage,
                layout.factors,
                layout.factor_count,
                FactorSlot::ZERO,
            ),
            unary: region(storage, layout.unary, layout.unary_count, UNARY_ZERO),
            workspace: region(storage, layout.workspace, n, NodeScratch::ZERO),
            observations: region(storage, layout.observations, m, ObservationSlot::ZERO),
        }
    };
    let route_storage = RouteStorage::try_new(slices).map_err(route_status)?;
    let tracker = cable_search::Tracker::try_new(
        config,
        frame,
        interval,
        SurveyDirection::Increasing,
        prior,
        route_storage,
    )
    .map_err(tracker_status)?;
    let handle = Handle {
        tracker,
        last: None,
        start,
        len: layout.total,
    };
    // SAFETY: the header lies at the storage's start, aligned (checked) and inside it
    // (`Layout` starts the regions after `CT_TRACKER_HEADER_SIZE`, the size of `Handle`).
    unsafe { storage.cast::<Handle>().write(handle) };
    // SAFETY: `out` was checked non-null and aligned; the caller makes it writable.
    unsafe { out.write(storage.cast()) };
    Ok(())
}

/// The region of `count` entries of `T` at byte `offset` of the storage, each set to
/// `value`, as a slice that lives as long as the caller keeps the storage.
///
/// # Safety
/// `offset .. offset + count size_of::<T>()` lies inside the storage, is aligned for `T` and
/// is used by nothing else.
unsafe fn region<T: Copy>(
    storage: *mut u8,
    offset: usize,
    count: usize,
    value: T,
) -> &'static mut [T] {
    // SAFETY: the function's contract: inside the storage and aligned.
    let first = unsafe { storage.add(offset) }.cast::<T>();
    for i in 0..count {
        // SAFETY: entry `i < count` of the region, inside the storage and aligned; writing
        // initialises it (the bytes may have been uninitialised).
        unsafe { first.add(i).write(value) };
    }
    // SAFETY: `count` initialised, aligned entries that only this slice uses.
    unsafe { slice::from_raw_parts_mut(first, count) }
}

/// Whether `[b, b + b_len)` meets `[a, a + a_len)`.
fn overlaps(a: usize, a_len: usize, b: usize, b_len: usize) -> bool {
    b < a.saturating_add(a_len) && a < b.saturating_add(b_len)
}

/// The tracker behind a handle, checked non-null and aligned.
///
/// # Safety
/// `tracker` is null or a handle from `ct_tracker_new` whose storage is still the tracker's,
/// and no other reference to it is live.
unsafe fn handle<'a>(tracker: *mut ct_tracker) -> Result<&'a mut Handle, ct_status> {
    let handle = tracker.cast::<Handle>();
    if handle.is_null() {
        return Err(CT_NULL_POINTER);
    }
    if !handle.is_aligned() {
        return Err(CT_MISALIGNED);
    }
    // SAFETY: the function's contract: a live tracker built by `ct_tracker_new`.
    Ok(unsafe { &mut *handle })
}

/// The tracker behind a handle, for reading.
///
/// # Safety
/// As [`handle`].
unsafe fn handle_ref<'a>(tracker: *const ct_tracker) -> Result<&'a Handle, ct_status> {
    // SAFETY: the function's contract; the reference is only read through.
    unsafe { handle(tracker.cast_mut()) }.map(|h| &*h)
}

/// Checks that an output of `len` bytes at `out` lies outside the tracker's storage.
fn outside(handle: &Handle, out: usize, len: usize) -> Result<(), ct_status> {
    if overlaps(handle.start, handle.len, out, len) {
        Err(CT_OVERLAP)
    } else {
        Ok(())
    }
}

/// One control step: the time now, s (non-decreasing from step to step), the vehicle pose
/// now, and the classifier result that arrived since the last step (`frame`, or null for
/// none). Call it at the control rate. O(1) without a re-solve, O(n) with one. Writes the
/// guidance command to `*out`; the step's full report is then `ct_tracker_last_report`.
/// The same as `ct_tracker_step_input` with `nav_reset` 0.
///
/// # Safety
/// `tracker` is null or a live handle from `ct_tracker_new`; `pose` is null or a readable
/// `ct_pose`; `frame` is null or a readable `ct_frame`; `out` is null or a writable
/// `ct_command`.
///
/// Returns `CT_NULL_POINTER` (`frame` may be null), `CT_MISALIGNED`, `CT_OVERLAP` (`out`
/// inside the storage), `CT_NON_FINITE` for a non-finite time, image time or pose, a pose
/// too far from the route, or an observation that overflows, `CT_TIME_REVERSED` for a time
/// before the previous step's, `CT_NAV_COVARIANCE_*` for a frame whose navigation
/// covariance is not one. On error nothing changes: not the tracker, not `*out`.
#[unsafe(no_mangle)]
#[cfg_attr(feature = "no-panic", no_panic::no_panic)]
pub unsafe extern "C" fn ct_tracker_step(
    tracker: *mut ct_tracker,
    time_s: f64,
    pose: *const ct_pose,
    frame: *const ct_frame,
    out: *mut ct_command,
) -> ct_status {
    // SAFETY: the caller's contract: null or a readable pose.
    let pose = match unsafe { read(pose) } {
        Ok(p) => p,
        Err(status) => return status,
    };
    let input = ct_step_input {
        time_s,
        pose,
        nav_reset: 0,
    };
    // SAFETY: the caller's contract, passed on.
    match unsafe { step(tracker, &input, frame, out) } {
        Ok(()) => CT_OK,
        Err(status) => status,
    }
}

/// One control step with the navigation's reset flag: `ct_tracker_step` with the time and
/// pose read from `*input`, and the pose trusted however far it moved if `input->nav_reset`
/// is non-zero (the navigation filter reported a reset at this step). A zero-initialised
/// `ct_step_input` with the time and the pose set steps exactly as `ct_tracker_step` does.
///
/// # Safety
/// `tracker` is null or a live handle from `ct_tracker_new`; `input` is null or a readable
/// `ct_step_input`; `frame` is null or a readable `ct_frame`; `out` is null or a writable
/// `ct_command`.
///
/// Returns what `ct_tracker_step` returns (`CT_NULL_POINTER` also for a null `input`). On
/// error nothing changes: not the tracker, not `*out`.
#[unsafe(no_mangle)]
#[cfg_attr(feature = "no-panic", no_panic::no_panic)]
pub unsafe extern "C" fn ct_tracker_step_input(
    tracker: *mut ct_tracker,
    input: *const ct_step_input,
    frame: *const ct_frame,
    out: *mut ct_command,
) -> ct_status {
    // SAFETY: the caller's contract: null or a readable input.
    let input = match unsafe { read(input) } {
        Ok(i) => i,
        Err(status) => return status,
    };
    // SAFETY: the caller's contract, passed on.
    match unsafe { step(tracker, &input, frame, out) } {
        Ok(()) => CT_OK,
        Err(status) => status,
    }
}

/// # Safety
/// As [`ct_tracker_step_input`], `input` read.
unsafe fn step(
    tracker: *mut ct_tracker,
    input: &ct_step_input,
    frame: *const ct_frame,
    out: *mut ct_command,
) -> Result<(), ct_status> {
    // SAFETY: the caller's contract: null or a live handle.
    let handle = unsafe { handle(tracker) }?;
    let frame = if frame.is_null() {
        None
    } else {
        // SAFETY: the caller's contract: a readable frame (not null here).
        Some(unsafe { read(frame) }?)
    };
    check_out(out)?;
    outside(handle, out as usize, size_of::<ct_command>())?;
    let input = StepInput {
        nav_reset: input.nav_reset != 0,
        time_s: input.time_s,
        pose: pose2(&input.pose)?,
        frame: match frame {
            Some(f) => Some(FrameResult {
                nav_covariance_m2: (f.has_nav_covariance != 0).then_some(f.nav_covariance_m2),
                image_time_s: (f.has_image_time != 0).then_some(f.image_time_s),
                pose_at_image: pose2(&f.pose_at_image)?,
                tiles: TileGrid::from_bools(f.tiles.map(|row| row.map(|t| t != 0))),
            }),
            None => None,
        },
    };
    let report = handle.tracker.step(&input).map_err(tracker_status)?;
    handle.last = Some(report);
    let command = command(handle.tracker.frame(), &report.command);
    // SAFETY: `out` was checked non-null, aligned and outside the storage; the caller makes
    // it writable.
    unsafe { out.write(command) };
    Ok(())
}

fn pose2(pose: &ct_pose) -> Result<Pose2, ct_status> {
    Pose2::try_new(pose.north_m, pose.east_m, pose.heading_rad).map_err(|_| CT_NON_FINITE)
}

fn world(frame: &CableFrame, point: &CablePoint) -> ct_point {
    let p = frame.cable_to_world(point);
    ct_point {
        north_m: p.x,
        east_m: p.y,
    }
}

fn mode_code(mode: Mode) -> u32 {
    match mode {
        Mode::Search => CT_MODE_SEARCH,
        Mode::Follow => CT_MODE_FOLLOW,
        Mode::Return => CT_MODE_RETURN,
        Mode::Done => CT_MODE_DONE,
        // Mode is non-exhaustive: a new mode needs its CT_MODE_ constant here first.
        _ => CT_MODE_SEARCH,
    }
}

fn speed_code(speed: SpeedRequest) -> u32 {
    match speed {
        SpeedRequest::Cruise => CT_SPEED_CRUISE,
        SpeedRequest::Slow => CT_SPEED_SLOW,
        SpeedRequest::Hold => CT_SPEED_HOLD,
        // SpeedRequest is non-exhaustive: a new request needs its CT_SPEED_ constant first.
        _ => CT_SPEED_CRUISE,
    }
}

fn frame_refusal_code(refusal: Option<FrameRefusal>) -> u32 {
    match refusal {
        None => CT_FRAME_USED,
        Some(FrameRefusal::Duplicate) => CT_FRAME_DUPLICATE,
        Some(FrameRefusal::OutOfOrder) => CT_FRAME_OUT_OF_ORDER,
        Some(FrameRefusal::ImagePoseFar) => CT_FRAME_IMAGE_POSE_FAR,
        // FrameRefusal is non-exhaustive: a new reason needs its CT_FRAME_ constant first.
        Some(_) => CT_FRAME_IMAGE_POSE_FAR,
    }
}

fn command(frame: &CableFrame, c: &Command) -> ct_command {
    ct_command {
        mode: mode_code(c.mode),
        heading_rad: c.heading_rad,
        segment_start: world(frame, &c.segment_start),
        target: world(frame, &c.target),
        cross_track_m: c.cross_track_m,
        speed: speed_code(c.speed),
    }
}

fn report(frame: &CableFrame, r: &StepReport) -> ct_report {
    let (filter, run_len) = match r.filter {
        None => (CT_FILTER_NONE, 0),
        Some(FilterOutcome::Pending { run_len }) => (CT_FILTER_PENDING, run_len),
        Some(FilterOutcome::Accepted { run_len, .. }) => (CT_FILTER_ACCEPTED, run_len),
        Some(FilterOutcome::NewRun) => (CT_FILTER_NEW_RUN, 0),
        // FilterOutcome is non-exhaustive: a new outcome needs its CT_FILTER_ constant first.
        Some(_) => (CT_FILTER_NONE, 0),
    };
    ct_report {
        command: command(frame, &r.command),
        has_observation: u8::from(r.observation.is_some()),
        route_updated: u8::from(r.route_updated),
        observation: r
            .observation
            .map_or(ct_point::default(), |o| world(frame, &o.position())),
        filter,
        run_len: u32::try_from(run_len).unwrap_or(u32::MAX),
        route_error: r.route_error.map_or(CT_OK, route_status),
        frame_refused: frame_refusal_code(r.frame_refused),
        pose_held: u8::from(!r.pose.is_trusted()),
    }
}

/// The current mode (`CT_MODE_*`), written to `*out`.
///
/// # Safety
/// `tracker` is null or a live handle from `ct_tracker_new`; `out` is null or a writable
/// `uint32_t`.
#[unsafe(no_mangle)]
#[cfg_attr(feature = "no-panic", no_panic::no_panic)]
pub unsafe extern "C" fn ct_tracker_mode(tracker: *const ct_tracker, out: *mut u32) -> ct_status {
    // SAFETY: the caller's contract: null or a live handle.
    let handle = match unsafe { handle_ref(tracker) } {
        Ok(h) => h,
        Err(status) => return status,
    };
    if let Err(status) =
        check_out(out).and_then(|()| outside(handle, out as usize, size_of::<u32>()))
    {
        return status;
    }
    // SAFETY: `out` was checked non-null, aligned and outside the storage.
    unsafe { out.write(mode_code(handle.tracker.mode())) };
    CT_OK
}

/// Starts a follow-up survey in the opposite direction from the updated route and
/// envelope, in `CT_MODE_SEARCH` from wherever the vehicle is. Only from `CT_MODE_DONE`.
///
/// # Safety
/// `tracker` is null or a live handle from `ct_tracker_new`.
///
/// Returns `CT_NOT_DONE` in any other mode (nothing changes), `CT_INTERNAL` if the route map
/// cannot recompute its marginals (not expected).
#[unsafe(no_mangle)]
#[cfg_attr(feature = "no-panic", no_panic::no_panic)]
pub unsafe extern "C" fn ct_tracker_start_follow_up(tracker: *mut ct_tracker) -> ct_status {
    // SAFETY: the caller's contract: null or a live handle.
    match unsafe { handle(tracker) } {
        Ok(h) => match h.tracker.start_follow_up() {
            Ok(()) => CT_OK,
            Err(e) => tracker_status(e),
        },
        Err(status) => status,
    }
}

/// The number of route nodes, written to `*out`: the length `ct_tracker_route` needs.
///
/// # Safety
/// `tracker` is null or a live handle from `ct_tracker_new`; `out` is null or a writable
/// `size_t`.
#[unsafe(no_mangle)]
#[cfg_attr(feature = "no-panic", no_panic::no_panic)]
pub unsafe extern "C" fn ct_tracker_route_len(
    tracker: *const ct_tracker,
    out: *mut usize,
) -> ct_status {
    // SAFETY: the caller's contract: null or a live handle.
    let handle = match unsafe { handle_ref(tracker) } {
        Ok(h) => h,
        Err(status) => return status,
    };
    if let Err(status) =
        check_out(out).and_then(|()| outside(handle, out as usize, size_of::<usize>()))
    {
        return status;
    }
    // SAFETY: `out` was checked non-null, aligned and outside the storage.
    unsafe { out.write(handle.tracker.route().len()) };
    CT_OK
}

/// The route map's nodes, in survey order of the initial survey (increasing along the
/// route): prior, estimate and envelope half-width, written to `out[0 .. n]` with `n` the
/// number of nodes (`ct_tracker_route_len`) written to `*out_len`.
///
/// # Safety
/// `tracker` is null or a live handle from `ct_tracker_new`; `out` is null or `capacity`
/// writable `ct_route_node`s; `out_len` is null or a writable `size_t`.
///
/// Returns `CT_BAD_LENGTH` if `capacity` is below the number of nodes, `CT_OVERLAP` if an
/// output lies inside the storage; nothing is written on error.
#[unsafe(no_mangle)]
#[cfg_attr(feature = "no-panic", no_panic::no_panic)]
pub unsafe extern "C" fn ct_tracker_route(
    tracker: *const ct_tracker,
    out: *mut ct_route_node,
    capacity: usize,
    out_len: *mut usize,
) -> ct_status {
    // SAFETY: the caller's contract, passed on.
    match unsafe { route(tracker, out, capacity, out_len) } {
        Ok(()) => CT_OK,
        Err(status) => status,
    }
}

/// # Safety
/// As [`ct_tracker_route`].
unsafe fn route(
    tracker: *const ct_tracker,
    out: *mut ct_route_node,
    capacity: usize,
    out_len: *mut usize,
) -> Result<(), ct_status> {
    // SAFETY: the caller's contract: null or a live handle.
    let handle = unsafe { handle_ref(tracker) }?;
    check_out(out)?;
    check_out(out_len)?;
    let map = handle.tracker.route();
    let n = map.len();
    if capacity < n {
        return Err(CT_BAD_LENGTH);
    }
    // `n` nodes fit in memory: the storage holds more per node.
    outside(handle, out as usize, n * size_of::<ct_route_node>())?;
    outside(handle, out_len as usize, size_of::<usize>())?;
    let frame = handle.tracker.frame();
    for (i, node) in map.nodes().enumerate().take(n) {
        let value = ct_route_node {
            along_m: node.prior.along_m,
            prior: world(frame, &node.prior),
            estimate: world(frame, &node.estimate),
            sigma_m: node.sigma_m,
            marginal_std_m: node.marginal_std_m,
        };
        // SAFETY: `i < n <= capacity` entries of `out`, checked aligned and outside the
        // storage; the caller makes them writable.
        unsafe { out.add(i).write(value) };
    }
    // SAFETY: `out_len` was checked non-null, aligned and outside the storage.
    unsafe { out_len.write(n) };
    Ok(())
}

/// The last step's full report (command, observation, filter outcome, route update and any
/// absorbed route map refusal), written to `*out`.
///
/// # Safety
/// `tracker` is null or a live handle from `ct_tracker_new`; `out` is null or a writable
/// `ct_report`.
///
/// Returns `CT_NO_REPORT` before the first successful step.
#[unsafe(no_mangle)]
#[cfg_attr(feature = "no-panic", no_panic::no_panic)]
pub unsafe extern "C" fn ct_tracker_last_report(
    tracker: *const ct_tracker,
    out: *mut ct_report,
) -> ct_status {
    // SAFETY: the caller's contract: null or a live handle.
    let handle = match unsafe { handle_ref(tracker) } {
        Ok(h) => h,
        Err(status) => return status,
    };
    if let Err(status) =
        check_out(out).and_then(|()| outside(handle, out as usize, size_of::<ct_report>()))
    {
        return status;
    }
    let Some(last) = handle.last else {
        return CT_NO_REPORT;
    };
    // SAFETY: `out` was checked non-null, aligned and outside the storage.
    unsafe { out.write(report(handle.tracker.frame(), &last)) };
    CT_OK
}
