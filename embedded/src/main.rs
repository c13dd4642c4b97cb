//! The cable tracker on a bare-metal Cortex-M4F, with no allocator.
//!
//! The program owns a [`Tracker`] for a 100-node route (1.2 m spacing, 118.8 m) in static
//! memory and runs it closed loop on synthetic input: a straight cable along north at east
//! 0, a prior route 7.5 m to the east of it (the paper's trial offset), a vehicle at 1 m/s
//! that steers by the tracker's heading command at 10 Hz, and a 3 x 3 tile classifier that
//! marks the tiles whose centres lie within half a tile of the cable, delivered one image
//! period (0.5 s) after the image was taken. After the first survey it runs the follow-up
//! survey back along the route. It then parks the core; the results are kept observable
//! through `core::hint::black_box`.
//!
//! What it shows: the tracker, the route map, the envelope and every crate below them link
//! and run with no heap (there is no `#[global_allocator]`, and no `alloc` crate: linking
//! anything that allocates fails), no `std`, and the whole state in `.data`/`.bss`. The
//! numbers (flash, RAM, largest stack frames) are in the CI log and the workspace README.
//!
//! With the `defmt` feature it logs every change of mode (the step's report) and each
//! survey's outcome through `defmt` over RTT (`cargo build --release --features defmt`; a
//! probe with `probe-rs run` or `defmt-print` shows them).
//!
//! With the `qemu` feature the same program is linked for QEMU's `mps2-an386` board
//! (memory/qemu-mps2-an386.x) and reports both surveys over semihosting, ending the emulation with a
//! pass or fail exit status (src/qemu.rs):
//!
//! ```text
//! cargo build --release --features qemu --target-dir target/qemu
//! qemu-system-arm -M mps2-an386 -nographic -semihosting-config enable=on,target=native \
//!     -kernel target/qemu/thumbv7em-none-eabihf/release/embedded-tracker
//! ```
#![no_std]
#![no_main]

#[cfg(feature = "qemu")]
mod qemu;

// The defmt logger: RTT, drained by a debug probe; its buffer is guarded by cortex-m's
// single-core critical section (linked only through this use).
#[cfg(feature = "defmt")]
use cortex_m as _;
#[cfg(feature = "defmt")]
use defmt_rtt as _;

use cable_catenary::CableParams;
use cable_detect_tiles::{Camera, SurveyDirection, TileGrid};
use cable_frame::{BodyOffset, CableFrame, CablePoint, Pose2, SurveyInterval};
use cable_graph::RouteBuffers;
use cable_search::{FrameResult, Mode, StepInput, Tracker, TrackerSettings};
use cortex_m_rt::entry;
use nalgebra::Point2;

/// Grid size of the classifier (the paper's 3 x 3 tiles).
const TILES: usize = 3;
/// Route nodes.
const NODES: usize = 100;
/// Observation storage (accepted observations plus the pending run).
const OBS: usize = 256;
/// Envelope table step, m, and capacity: the paper's cable needs about 260 nodes at 0.5 m
/// (1,290 at the paper-trial config's 0.1 m, which is 5x the table and, as the tracker is
/// built by value, about 5x the set-up stack: 64 KB measured).
const ENVELOPE_STEP_M: f64 = 0.5;
const ENVELOPE: usize = 320;
/// Node spacing of the prior, m.
const SPACING_M: f64 = 1.2;
/// Lateral offset of the prior from the true cable, m.
const PRIOR_OFFSET_M: f64 = 7.5;
/// Control period, s.
const DT_S: f64 = 0.1;
/// Control steps per image (images at 2 Hz).
const STEPS_PER_IMAGE: u32 = 5;
/// Vehicle speed, m/s.
const SPEED_MPS: f64 = 1.0;
/// Step limit per survey (a survey of the 118.8 m route takes a few hundred seconds).
const MAX_STEPS: u32 = 6000;

/// A panic cannot be reported without a console: park the core. (With `panic = "abort"` and
/// no unwinding, this is the only panic path, and the tracker's code has none reachable.)
#[panic_handler]
fn panic(_info: &core::panic::PanicInfo<'_>) -> ! {
    #[cfg(feature = "defmt")]
    defmt::error!("panic");
    #[cfg(feature = "qemu")]
    qemu::panicked();
    #[cfg(not(feature = "qemu"))]
    park()
}

fn park() -> ! {
    loop {
        core::hint::spin_loop();
    }
}

/// What a run produced, kept observable so that the optimiser cannot drop the work.
#[derive(Clone, Copy, Debug, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
struct Outcome {
    steps: u32,
    end_time_s: f64,
    accepted: usize,
    lateral_at_middle_m: f64,
    finished: bool,
}

#[entry]
fn main() -> ! {
    // cortex-m-rt turns these into `&'static mut` references, safely: `main` runs once.
    static mut BUFFERS: RouteBuffers<NODES, OBS> = RouteBuffers::new();
    static mut TRACKER: Option<Tracker<'static, TILES, ENVELOPE>> = None;

    let Some(tracker) = setup(BUFFERS, TRACKER) else {
        park()
    };
    let first = survey(tracker, 0.0);
    #[cfg(feature = "defmt")]
    defmt::info!("initial survey: {}", first);
    core::hint::black_box(first);
    // The follow-up goes on in the same time line: the tracker refuses a time that runs back.
    let second = tracker
        .start_follow_up()
        .ok()
        .map(|()| survey(tracker, first.end_time_s + DT_S));
    #[cfg(feature = "defmt")]
    defmt::info!("follow-up survey: {}", second);
    core::hint::black_box(second);
    #[cfg(feature = "qemu")]
    qemu::report(&first, second.as_ref());
    #[cfg(not(feature = "qemu"))]
    park()
}

/// Builds the tracker into its static slot. Not inlined, so that its stack frame (the
/// tracker is built by value, then moved into the slot) is reported on its own.
#[inline(never)]
fn setup(
    buffers: &'static mut RouteBuffers<NODES, OBS>,
    slot: &'static mut Option<Tracker<'static, TILES, ENVELOPE>>,
) -> Option<&'static mut Tracker<'static, TILES, ENVELOPE>> {
    let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).ok()?;
    let mut settings = TrackerSettings::paper_trial(camera);
    settings.cable = CableParams::PAPER_TRIAL;
    settings.envelope_step_m = ENVELOPE_STEP_M;
    let config = settings.build().ok()?;
    let frame = CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), 0.0).ok()?;
    let mut prior = [CablePoint::default(); NODES];
    for (i, p) in prior.iter_mut().enumerate() {
        *p = CablePoint::new(SPACING_M * i as f64, PRIOR_OFFSET_M);
    }
    let interval = SurveyInterval::try_new(0.0, SPACING_M * (NODES - 1) as f64).ok()?;
    let tracker = Tracker::try_new(
        config,
        frame,
        interval,
        SurveyDirection::Increasing,
        &prior,
        buffers.storage(),
    )
    .ok()?;
    Some(slot.insert(tracker))
}

/// Runs one survey closed loop, from `start_time_s`, until the tracker is done (or the step
/// limit).
#[inline(never)]
fn survey(tracker: &mut Tracker<'static, TILES, ENVELOPE>, start_time_s: f64) -> Outcome {
    let interval = tracker.interval();
    let start_along_m = match tracker.direction() {
        SurveyDirection::Increasing => interval.start_m() - 2.0,
        SurveyDirection::Decreasing => interval.end_m() + 2.0,
    };
    let start = tracker
        .frame()
        .cable_to_world(&CablePoint::new(start_along_m, PRIOR_OFFSET_M));
    let heading = tracker
        .frame()
        .heading_to_world_rad(tracker.direction().angle_rad());
    let Ok(mut pose) = Pose2::try_new(start.x, start.y, heading) else {
        return Outcome::default();
    };
    let camera = tracker.config().camera();
    let mut pending: Option<FrameResult<TILES>> = None;
    let mut outcome = Outcome::default();
    #[cfg(feature = "defmt")]
    let mut last_mode = tracker.mode();
    for step in 0..MAX_STEPS {
        let time_s = start_time_s + f64::from(step) * DT_S;
        // An image is taken every STEPS_PER_IMAGE steps; its tiles arrive one image later.
        let frame = if step % STEPS_PER_IMAGE == 0 {
            let arrived = pending.take();
            pending = Some(FrameResult {
                image_time_s: None,
                pose_at_image: pose,
                tiles: classify(&camera, &pose),
            });
            arrived
        } else {
            None
        };
        // The first step puts the vehicle at the survey's start: a navigation reset.
        let Ok(report) = tracker.step(&StepInput {
            nav_reset: step == 0,
            time_s,
            pose,
            frame,
        }) else {
            break;
        };
        #[cfg(feature = "defmt")]
        if step == 0 || report.command.mode != last_mode {
            defmt::info!("t = {} s: {}", time_s, report);
        }
        #[cfg(feature = "defmt")]
        {
            last_mode = report.command.mode;
        }
        outcome.steps = step + 1;
        outcome.end_time_s = time_s;
        if report.command.mode == Mode::Done {
            outcome.finished = true;
            break;
        }
        // Heading follows the command at once; the vehicle moves at constant speed.
        let h = report.command.heading_rad;
        let (sin, cos) = libm::sincos(h);
        let Ok(next) = Pose2::try_new(
            pose.x_m() + SPEED_MPS * DT_S * cos,
            pose.y_m() + SPEED_MPS * DT_S * sin,
            h,
        ) else {
            break;
        };
        pose = next;
    }
    outcome.accepted = tracker.route().accepted_count();
    outcome.lateral_at_middle_m = tracker
        .route()
        .lateral_m(0.5 * (interval.start_m() + interval.end_m()))
        .unwrap_or(f64::NAN);
    outcome
}

/// The synthetic classifier: a tile shows cable when its centre lies within half a tile
/// width of the true cable (the line east = 0).
fn classify(camera: &Camera, pose: &Pose2) -> TileGrid<TILES> {
    let (_, tile_width_m) = camera.tile_size_m::<TILES>();
    let half = 0.5 * f64::from(tile_width_m);
    let mut grid = TileGrid::empty();
    for row in 0..TILES {
        for col in 0..TILES {
            let Ok(centre) = camera.tile_centre::<TILES>(row, col) else {
                continue;
            };
            let Ok(offset) =
                BodyOffset::try_new(f64::from(centre.forward_m), f64::from(centre.starboard_m))
            else {
                continue;
            };
            let world = pose.body_to_world(&offset);
            if libm::fabs(world.y) < half {
                // In range by construction; an error would only leave the tile unmarked.
                let _ = grid.set(row, col, true);
            }
        }
    }
    grid
}
