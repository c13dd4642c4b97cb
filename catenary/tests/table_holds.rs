//! [`Envelope::table_holds`] says, without building a table, what a built envelope shows:
//! whether `N` nodes reach `sigma_max` (or the profile's end) before the table runs out.

use cable_catenary::{CableParams, Envelope, ProfileEnd, SigmaLimits};
use proptest::prelude::*;

/// What the built envelope shows: not cut short before `sigma_max`.
fn built_holds<const N: usize>(limits: SigmaLimits, step_m: f64) -> bool {
    let envelope = Envelope::<N>::try_new(CableParams::PAPER_TRIAL, limits, step_m).unwrap();
    !(envelope.end() == ProfileEnd::Truncated
        && envelope.distance_to_reach_m(limits.max_m()).is_none())
}

fn check<const N: usize>(limits: SigmaLimits, step_m: f64) {
    let predicted = Envelope::<N>::table_holds(CableParams::PAPER_TRIAL, limits, step_m).unwrap();
    assert_eq!(
        predicted,
        built_holds::<N>(limits, step_m),
        "N {N}, step {step_m} m"
    );
}

proptest! {
    #[test]
    fn agrees_with_the_built_table(step_cm in 5u32..400, max_dm in 20u32..400) {
        let limits = SigmaLimits::try_new(1.0, f64::from(max_dm) / 10.0).unwrap();
        let step_m = f64::from(step_cm) / 100.0;
        check::<16>(limits, step_m);
        check::<64>(limits, step_m);
        check::<320>(limits, step_m);
    }
}

#[test]
fn a_bad_step_is_an_error_not_an_answer() {
    let limits = SigmaLimits::PAPER_TRIAL;
    for step_m in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(Envelope::<64>::table_holds(CableParams::PAPER_TRIAL, limits, step_m).is_err());
    }
}
