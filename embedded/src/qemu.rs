//! The emulator build's report (feature `qemu`): what each survey did, printed over
//! semihosting, and an exit code that says whether the tracker did its job. QEMU's
//! `-semihosting-config enable=on,target=native` turns the exit into its own exit status.
//!
//! A pass means: both surveys reached the end of the route (Done), the route map accepted
//! observations, and its estimate at mid-route lies within 1 m of the true cable, which is
//! at `y_c = 0` while the prior is at 7.5 m.
//!
//! # Instructions per step
//!
//! Every step is timed with SysTick, which QEMU's mps2-an386 emulates (DWT's cycle counter
//! it does not: CYCCNT reads 0). SysTick counts down at the core clock, 25 MHz of *virtual*
//! time; with `-icount shift=S` QEMU advances virtual time by exactly `2^S` ns per executed
//! instruction, so a SysTick interval is an instruction count (`40 / 2^S` ticks' worth per
//! instruction: 5 per tick at `shift=3`). The program does not assume the ratio: it
//! measures it first over `cortex_m::asm::delay`, a loop of a known 2 instructions per
//! iteration, and prints it. The figures count instructions, not cycles: a Cortex-M4F takes
//! one cycle for most instructions but more for loads after loads, branches, divisions and
//! the FPU's double-precision work done in software calls; one instruction per cycle is a
//! lower bound on time. The resolution is one tick (5 instructions at `shift=3`); reading
//! the counter costs a few instructions, included in each figure. Without `-icount` the
//! ratio measured is whatever the host's speed gave and the figures mean nothing: the
//! report says so when the calibration is off.

use cortex_m::peripheral::SYST;
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m_semihosting::{debug, hprintln};

use crate::Outcome;
use cable_graph::{FilterOutcome, SolveReport};
use cable_search::{Mode, StepReport};

/// Iterations of the calibration loop (2 instructions each, plus 2).
const CALIBRATION_ITERATIONS: u32 = 500_000;
/// SysTick's counter width.
const SYST_MASK: u32 = 0x00FF_FFFF;

/// The step timer and what it measured, per kind of step.
pub struct Meter {
    syst: SYST,
    /// Instructions per SysTick tick, measured.
    per_tick: f64,
    kinds: [Tally; StepKind::COUNT],
    /// What the windowed re-solves solved: windows and solver iterations.
    resolves: ResolveTally,
}

/// The windowed re-solves' windows (nodes) and solver iterations: count, sums and extremes,
/// and how many solved the whole route (a window the rule let grow to every node).
#[derive(Clone, Copy, Default)]
struct ResolveTally {
    count: u32,
    whole_route: u32,
    window_sum: u64,
    window_min: usize,
    window_max: usize,
    iterations_sum: u64,
    iterations_max: u32,
}

impl ResolveTally {
    fn record(&mut self, report: &SolveReport) {
        let window = report.window_len;
        self.window_min = if self.count == 0 {
            window
        } else {
            self.window_min.min(window)
        };
        self.window_max = self.window_max.max(window);
        self.window_sum += window as u64;
        self.iterations_sum += u64::from(report.solver.iterations);
        self.iterations_max = self.iterations_max.max(report.solver.iterations);
        if window >= crate::NODES {
            self.whole_route += 1;
        }
        self.count += 1;
    }

    fn show(&self) {
        if self.count == 0 {
            return;
        }
        let count = f64::from(self.count);
        hprintln!(
            "  re-solve windows: min {}, mean {:.1}, max {} nodes ({} of {} the whole route); solver iterations: mean {:.2}, max {}",
            self.window_min,
            self.window_sum as f64 / count,
            self.window_max,
            self.whole_route,
            self.count,
            self.iterations_sum as f64 / count,
            self.iterations_max
        );
    }
}

/// Count, sum and extremes of one kind of step, in ticks, and what the slowest one did.
#[derive(Clone, Copy, Default)]
struct Tally {
    count: u32,
    sum: u64,
    min: u32,
    max: u32,
    /// The slowest step's mode, and its re-solve's window in nodes (0 without one).
    slowest: Option<(Mode, usize)>,
}

impl Meter {
    /// Takes SysTick, runs it free at the core clock and calibrates it; `None` if SysTick was
    /// taken already.
    pub fn start() -> Option<Self> {
        let mut syst = cortex_m::Peripherals::take()?.SYST;
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(SYST_MASK);
        syst.clear_current();
        syst.enable_counter();
        let mut meter = Self {
            syst,
            per_tick: 1.0,
            kinds: [Tally::default(); StepKind::COUNT],
            resolves: ResolveTally::default(),
        };
        let started = meter.now();
        cortex_m::asm::delay(CALIBRATION_ITERATIONS - 1);
        let ticks = meter.ticks_since(started);
        meter.per_tick = f64::from(2 * CALIBRATION_ITERATIONS) / f64::from(ticks.max(1));
        Some(meter)
    }

    /// SysTick's counter now.
    pub fn now(&self) -> u32 {
        let _ = &self.syst;
        SYST::get_current()
    }

    fn ticks_since(&self, started: u32) -> u32 {
        // A down-counter: elapsed = start - now, modulo its width (a step is far shorter
        // than the 16.7 M ticks of one wrap).
        started.wrapping_sub(self.now()) & SYST_MASK
    }

    /// Records the step that began at `started`.
    pub fn record(&mut self, started: u32, frame_arrived: bool, report: &StepReport) {
        let ticks = self.ticks_since(started);
        let kind = StepKind::of(frame_arrived, report);
        if let (StepKind::ReSolve, Some(FilterOutcome::Accepted { report, .. })) =
            (kind, report.filter)
        {
            self.resolves.record(&report);
        }
        if let Some(t) = self.kinds.get_mut(kind as usize) {
            t.min = if t.count == 0 {
                ticks
            } else {
                t.min.min(ticks)
            };
            if t.count == 0 || ticks > t.max {
                t.max = ticks;
                let window = match report.filter {
                    Some(FilterOutcome::Accepted { report, .. }) => report.window_len,
                    _ => 0,
                };
                t.slowest = Some((report.command.mode, window));
            }
            t.sum += u64::from(ticks);
            t.count += 1;
        }
    }

    fn instructions(&self, ticks: f64) -> f64 {
        libm::round(ticks * self.per_tick)
    }

    fn show(&self) {
        hprintln!(
            "instructions per step (SysTick under -icount, {:.3} instructions per tick measured over a {}-instruction loop):",
            self.per_tick,
            2 * CALIBRATION_ITERATIONS
        );
        if libm::fabs(self.per_tick - libm::round(self.per_tick)) > 0.01 {
            hprintln!(
                "  (not a whole number of instructions per tick: was QEMU run with -icount?)"
            );
        }
        for kind in StepKind::ALL {
            let Some(t) = self.kinds.get(kind as usize) else {
                continue;
            };
            if t.count == 0 {
                hprintln!("  {}: none", kind.label());
                continue;
            }
            let mean = t.sum as f64 / f64::from(t.count);
            hprintln!(
                "  {}: {} steps, min {:.0}, mean {:.0}, max {:.0}",
                kind.label(),
                t.count,
                self.instructions(f64::from(t.min)),
                self.instructions(mean),
                self.instructions(f64::from(t.max))
            );
            match t.slowest {
                Some((mode, 0)) => hprintln!("    the slowest in {}", mode.as_str()),
                Some((mode, window)) => hprintln!(
                    "    the slowest in {}, re-solving a window of {} nodes",
                    mode.as_str(),
                    window
                ),
                None => {}
            }
            if let StepKind::ReSolve = kind {
                self.resolves.show();
            }
        }
    }
}

/// What a step did, for its instruction count.
#[derive(Clone, Copy)]
enum StepKind {
    /// No classifier result arrived.
    NoFrame,
    /// A result arrived that showed no line.
    NoLine,
    /// A result arrived that gave an observation, and the route map did not re-solve.
    Observation,
    /// An observation was accepted: the windowed re-solve about it.
    ReSolve,
    /// The end of the survey: the exact solve of the whole route.
    FinalSolve,
}

impl StepKind {
    const COUNT: usize = 5;
    const ALL: [Self; Self::COUNT] = [
        Self::NoFrame,
        Self::NoLine,
        Self::Observation,
        Self::ReSolve,
        Self::FinalSolve,
    ];

    fn of(frame_arrived: bool, report: &StepReport) -> Self {
        if report.command.mode == cable_search::Mode::Done && report.route_updated {
            Self::FinalSolve
        } else if report.filter.is_some_and(|f| f.is_accepted()) {
            Self::ReSolve
        } else if report.observation.is_some() {
            Self::Observation
        } else if frame_arrived {
            Self::NoLine
        } else {
            Self::NoFrame
        }
    }

    fn label(self) -> &'static str {
        match self {
            Self::NoFrame => "step without a frame",
            Self::NoLine => "step with a frame, no line",
            Self::Observation => "step with a frame that yields an observation, no re-solve",
            Self::ReSolve => "step that re-solves (accepted observation, windowed)",
            Self::FinalSolve => "step that ends the survey (exact solve of the whole route)",
        }
    }
}

/// Ends the emulation with a failure before any survey ran.
pub fn failed(why: &str) -> ! {
    hprintln!("embedded tracker: FAIL ({})", why);
    debug::exit(debug::EXIT_FAILURE);
    crate::park()
}

/// Largest accepted distance of the mid-route estimate from the true cable, m.
const TOLERANCE_M: f64 = 1.0;

/// Prints both outcomes and ends the emulation with success or failure.
pub fn report(first: &Outcome, follow_up: Option<&Outcome>, meter: &Meter) -> ! {
    hprintln!(
        "route: {} nodes ({:.1} m), {} observations; the tracker static: {} bytes",
        crate::NODES,
        crate::SPACING_M * (crate::NODES - 1) as f64,
        crate::OBS,
        core::mem::size_of::<crate::SurveyTracker>()
    );
    show("initial survey", first);
    match follow_up {
        Some(o) => show("follow-up survey", o),
        None => hprintln!("follow-up survey: could not start"),
    }
    meter.show();
    let good = |o: &Outcome| {
        o.finished && o.accepted > 0 && libm::fabs(o.lateral_at_middle_m) < TOLERANCE_M
    };
    if good(first) && follow_up.is_some_and(good) {
        hprintln!("embedded tracker: PASS");
        debug::exit(debug::EXIT_SUCCESS);
    } else {
        hprintln!("embedded tracker: FAIL");
        debug::exit(debug::EXIT_FAILURE);
    }
    crate::park()
}

/// Reports a panic (none is reachable; see the panic handler) and fails the emulation.
pub fn panicked() -> ! {
    hprintln!("embedded tracker: PANIC");
    debug::exit(debug::EXIT_FAILURE);
    crate::park()
}

fn show(name: &str, o: &Outcome) {
    hprintln!(
        "{}: {} steps (to {:.1} s), finished {}, {} accepted observations, route at mid-route {:.3} m (true cable 0.000 m, prior 7.500 m)",
        name,
        o.steps,
        o.end_time_s,
        o.finished,
        o.accepted,
        o.lateral_at_middle_m
    );
    if o.accepted >= crate::OBS {
        hprintln!(
            "  (observation storage full: later observations were refused, guidance went on)"
        );
    }
}
