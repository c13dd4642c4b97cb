//! The cable tracker on a bare-metal Cortex-M4F, with no allocator.
//!
//! The program owns an [`OwnedTracker`] for a 100-node route (1.2 m spacing, 118.8 m): the
//! tracker, its envelope table and its route storage are one `static`, built at compile time
//! idle ([`Tracker::idle`](cable_search::Tracker::idle)) and given its route in place
//! ([`Tracker::restart`](cable_search::Tracker::restart)), so no stack frame ever holds it.
//! The prior route is a `static` too (in flash), as a mission's would be. It runs the tracker
//! closed loop on synthetic input: a straight cable along north at east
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
//! numbers (flash, RAM, largest stack frames, instructions per step) are in the CI log and
//! in README.md here.
//!
//! With the `defmt` feature it logs every change of mode (the step's report) and each
//! survey's outcome through `defmt` over RTT (`cargo build --release --features defmt`; a
//! probe with `probe-rs run` or `defmt-print` shows them).
//!
//! With the `qemu` feature the same program is linked for QEMU's `mps2-an386` board
//! (memory/qemu-mps2-an386.x) and reports both surveys over semihosting, ending the emulation with a
//! pass or fail exit status, with the instructions each kind of step took (src/qemu.rs; run
//! QEMU with `-icount shift=3` for them to count instructions):
//!
//! ```text
//! cargo build --release --features qemu --target-dir target/qemu
//! qemu-system-arm -M mps2-an386 -nographic -semihosting-config enable=on,target=native \
//!     -icount shift=3 -kernel target/qemu/thumbv7em-none-eabihf/release/embedded-tracker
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
use cable_search::{
    FrameResult, Mode, OwnedTracker, StepInput, StepReport, TrackerError, TrackerSettings,
};
use cortex_m_rt::entry;
use nalgebra::Point2;

/// Grid size of the classifier (the paper's 3 x 3 tiles).
const TILES: usize = 3;
/// Route nodes: the paper trial's 100, or with the `large-route` feature 448 (536 m), about
/// the largest route whose tracker fits the part's 256 KiB of RAM with 26 kB left for the
/// stack (README.md).
#[cfg(not(feature = "large-route"))]
const NODES: usize = 100;
#[cfg(feature = "large-route")]
const NODES: usize = 448;
/// Observation storage (accepted observations plus the pending run).
#[cfg(not(feature = "large-route"))]
const OBS: usize = 256;
#[cfg(feature = "large-route")]
const OBS: usize = 1024;
/// Envelope table step, m, and capacity: the paper's cable needs about 260 nodes at 0.5 m
/// (1,290 at the paper-trial config's 0.1 m, 5x the table's 2.5 kB of RAM).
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
/// Step limit per survey (a survey of the 118.8 m route takes a few hundred seconds): 60
/// steps per node.
const MAX_STEPS: u32 = 60 * NODES as u32;

/// The tracker of this program: tracker, envelope table and route storage in one value.
type SurveyTracker = OwnedTracker<TILES, ENVELOPE, NODES, OBS>;

// The RAM split that README.md states, checked on this target: the route storage is
// `480 NODES + 32 OBS` bytes (cable-graph's storage docs) and the envelope table `8 ENVELOPE`.
const _: () = {
    assert!(size_of::<RouteBuffers<NODES, OBS>>() == 480 * NODES + 32 * OBS);
    assert!(size_of::<SurveyTracker>() > size_of::<RouteBuffers<NODES, OBS>>() + 8 * ENVELOPE);
};

/// The prior route: `NODES` nodes 1.2 m apart along `x_c`, 7.5 m to the east of the cable.
/// In flash, built at compile time, as a mission's route would be stored.
static PRIOR: [CablePoint; NODES] = {
    let mut prior = [CablePoint::new(0.0, 0.0); NODES];
    let mut i = 0;
    while i < NODES {
        prior[i] = CablePoint::new(SPACING_M * i as f64, PRIOR_OFFSET_M);
        i += 1;
    }
    prior
};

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
    // cortex-m-rt turns this into a `&'static mut` reference, safely: `main` runs once. The
    // tracker and all its storage, idle: the initialiser is evaluated at compile time.
    static mut TRACKER: SurveyTracker = SurveyTracker::idle(RouteBuffers::new());
    let tracker: &'static mut SurveyTracker = TRACKER;

    #[cfg(feature = "qemu")]
    let Some(mut meter) = qemu::Meter::start() else {
        qemu::failed("SysTick is taken")
    };
    if setup(tracker).is_none() {
        #[cfg(feature = "qemu")]
        qemu::failed("the tracker could not be started");
        #[cfg(not(feature = "qemu"))]
        park()
    }
    let first = survey(
        tracker,
        0.0,
        #[cfg(feature = "qemu")]
        &mut meter,
    );
    #[cfg(feature = "defmt")]
    defmt::info!("initial survey: {}", first);
    core::hint::black_box(first);
    // The follow-up goes on in the same time line: the tracker refuses a time that runs back.
    let second = tracker.start_follow_up().ok().map(|()| {
        survey(
            tracker,
            first.end_time_s + DT_S,
            #[cfg(feature = "qemu")]
            &mut meter,
        )
    });
    #[cfg(feature = "defmt")]
    defmt::info!("follow-up survey: {}", second);
    core::hint::black_box(second);
    #[cfg(feature = "qemu")]
    qemu::report(&first, second.as_ref(), &meter);
    #[cfg(not(feature = "qemu"))]
    park()
}

/// Gives the idle tracker its route, in place. Not inlined, so that its stack frame (the
/// settings and configuration, a few hundred bytes: nothing the size of the tracker) is
/// reported on its own.
#[inline(never)]
fn setup(tracker: &mut SurveyTracker) -> Option<()> {
    let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).ok()?;
    let mut settings = TrackerSettings::paper_trial(camera);
    settings.cable = CableParams::PAPER_TRIAL;
    settings.envelope_step_m = ENVELOPE_STEP_M;
    let config = settings.build().ok()?;
    let frame = CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), 0.0).ok()?;
    let interval = SurveyInterval::try_new(0.0, SPACING_M * (NODES - 1) as f64).ok()?;
    tracker
        .restart(config, frame, interval, SurveyDirection::Increasing, &PRIOR)
        .ok()
}

/// Runs one survey closed loop, from `start_time_s`, until the tracker is done (or the step
/// limit).
#[inline(never)]
fn survey(
    tracker: &mut SurveyTracker,
    start_time_s: f64,
    #[cfg(feature = "qemu")] meter: &mut qemu::Meter,
) -> Outcome {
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
                nav_covariance_m2: None,
                image_time_s: None,
                pose_at_image: pose,
                tiles: classify(&camera, &pose),
            });
            arrived
        } else {
            None
        };
        #[cfg(feature = "qemu")]
        let (arrived, started) = (frame.is_some(), meter.now());
        // The first step puts the vehicle at the survey's start: a navigation reset.
        let Ok(report) = step_once(
            tracker,
            &StepInput {
                nav_reset: step == 0,
                time_s,
                pose,
                frame,
            },
        ) else {
            break;
        };
        #[cfg(feature = "qemu")]
        meter.record(started, arrived, &report);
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

/// One step of the tracker. Not inlined, so that the step's locals have a frame of their own
/// instead of adding to `survey`'s (with `opt-level = "z"` the two together exceed 2 KiB).
#[inline(never)]
fn step_once(
    tracker: &mut SurveyTracker,
    input: &StepInput<TILES>,
) -> Result<StepReport, TrackerError> {
    tracker.step(input)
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
