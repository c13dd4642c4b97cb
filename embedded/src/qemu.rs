//! The emulator build's report (feature `qemu`): what each survey did, printed over
//! semihosting, and an exit code that says whether the tracker did its job. QEMU's
//! `-semihosting-config enable=on,target=native` turns the exit into its own exit status.
//!
//! A pass means: both surveys reached the end of the route (Done), the route map accepted
//! observations, and its estimate at mid-route lies within 1 m of the true cable, which is
//! at `y_c = 0` while the prior is at 7.5 m.

use cortex_m_semihosting::{debug, hprintln};

use crate::Outcome;

/// Largest accepted distance of the mid-route estimate from the true cable, m.
const TOLERANCE_M: f64 = 1.0;

/// Prints both outcomes and ends the emulation with success or failure.
pub fn report(first: &Outcome, follow_up: Option<&Outcome>) -> ! {
    show("initial survey", first);
    match follow_up {
        Some(o) => show("follow-up survey", o),
        None => hprintln!("follow-up survey: could not start"),
    }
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
